#pragma once
/// Internal interface of the plan stage: candidate poses, the exact collision
/// tests and the pure criterion functions, exposed for tests and benchmarks.
/// All functions are pure (no I/O, no state). Units SI; frames as in
/// geometry/geometry.hpp (X_WG: gripper G in world W).
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "plan/plan.hpp"

namespace graspcell::plan_detail {

// ---------------------------------------------------------------- collision

/// Tolerance (m) under which overlaps count as touching, not colliding.
inline constexpr double kTouchTolerance = 1e-9;

/// True if the oriented box and the extrusion (a prism, possibly non-convex
/// polygon) overlap by more than kTouchTolerance. Exact: z-range overlap,
/// then the box's cross-section over that z-range projected to xy (a convex
/// polygon) against the extrusion polygon (edge crossing or containment).
bool box_extrusion_overlap(const OrientedBox& box, const Extrusion& extrusion);

/// True if the volume the box sweeps when translated by `sweep` (m, world)
/// -- the convex hull of the box and the box translated by `sweep` -- and the
/// extrusion overlap by more than kTouchTolerance. Exact, as
/// box_extrusion_overlap (which is this with a zero sweep): the hull's
/// cross-section over the extrusion's z-range projected to xy is a convex
/// polygon.
bool swept_box_extrusion_overlap(const OrientedBox& box, const Eigen::Vector3d& sweep, const Extrusion& extrusion);

/// True if two oriented boxes overlap (separating-axis test, 15 axes).
bool box_box_overlap(const OrientedBox& a, const OrientedBox& b);

/// True if box `a` swept by `sweep` (m, world; the hull as in
/// swept_box_extrusion_overlap) and box `b` overlap by more than
/// kTouchTolerance: separating-axis test over the face normals and edge
/// cross products of both (A's and B's axes, the sweep). A zero sweep is
/// box_box_overlap.
bool swept_box_box_overlap(const OrientedBox& a, const Eigen::Vector3d& sweep, const OrientedBox& b);

/// True if the box overlaps the obstacle. Box obstacles are exact; an upright
/// cylinder (axis within 1e-9 of z_W) is exact (cross-section polygon vs
/// circle); a tilted cylinder or a mesh is replaced by its bounding box in O
/// (conservative).
bool box_obstacle_overlap(const OrientedBox& box, const ObstacleSpec& obstacle);

/// The same for the box swept by `sweep` (m, world), with the same exactness
/// (a zero sweep is box_obstacle_overlap).
bool swept_box_obstacle_overlap(const OrientedBox& box, const Eigen::Vector3d& sweep, const ObstacleSpec& obstacle);

/// True if any corner of the box lies below the platform top (z < -kTouchTolerance).
bool box_below_platform(const OrientedBox& box);

/// The gripper's boxes at `opening` (m), placed in world by X_WG.
std::vector<GripperBox> gripper_boxes_W(const GripperSpec& gripper, const Eigen::Isometry3d& X_WG,
                                        double opening);

/// World axis-aligned bounds of every object and extrusion of a model: the
/// exact pre-test of collision (a box can only overlap an extrusion whose
/// bounds it overlaps). Built once per plan().
struct ModelBounds {
  std::vector<Eigen::AlignedBox3d> objects;                  ///< per ModelObject, all its extrusions
  std::vector<std::vector<Eigen::AlignedBox3d>> extrusions;  ///< per object, per extrusion
};

/// The bounds of `model` (empty boxes for objects without extrusions).
ModelBounds model_bounds(const SurfaceModel& model);

/// Criterion 1: true if any gripper box at `opening` overlaps any extrusion of
/// any model object (the grasped one included), any obstacle, or the platform.
bool collision(const SurfaceModel& model, const std::vector<ObstacleSpec>& obstacles,
               const GripperSpec& gripper, const Eigen::Isometry3d& X_WG, double opening);

/// The same with the model's bounds precomputed (`bounds` = model_bounds(model)):
/// identical results, extrusions whose bounds the box misses are skipped.
bool collision(const SurfaceModel& model, const ModelBounds& bounds, const std::vector<ObstacleSpec>& obstacles,
               const GripperSpec& gripper, const Eigen::Isometry3d& X_WG, double opening);

/// True if any of `boxes_W` (gripper boxes in world), each swept by `sweep`
/// (m, world), lies below the platform top, overlaps an obstacle or overlaps
/// an extrusion of a model object o not skipped (skip[o] != 0; objects past
/// the end of `skip` are not skipped); `bounds` = model_bounds(model). With a
/// zero sweep and no skip, this is collision() at the boxes' pose.
bool swept_gripper_collision(const SurfaceModel& model, const ModelBounds& bounds,
                             const std::vector<ObstacleSpec>& obstacles, const std::vector<GripperBox>& boxes_W,
                             const Eigen::Vector3d& sweep, const std::vector<char>& skip);

/// True if any of `boxes_W` (gripper boxes in world), each swept by `sweep`
/// (m, world), reaches into `unseen`: an unseen column (at its cell's centre,
/// from floor to top) runs through the swept box's hull (the box at every
/// point of the sweep) deeper than kTouchTolerance. False for empty `unseen`.
bool swept_gripper_unseen(const UnseenSpace& unseen, const std::vector<GripperBox>& boxes_W,
                          const Eigen::Vector3d& sweep);

/// Where along the lift trial's path (docs/criteria.md, Collision along the
/// path) criterion 1 first finds an overlap.
enum class CollisionPhase {
  None,      ///< no overlap anywhere on the path
  Grasp,     ///< at the grasp pose (collision())
  Approach,  ///< on the approach from the pre-grasp pose, fingers at the planned opening
  UnseenApproach,  ///< the same approach (or the grasp pose) reaches into the model's unseen space
  Lift,      ///< on the lift, fingers at the closed opening, against the other objects and obstacles
};

/// The elimination a collision at `phase` gives (Collision, ApproachCollision,
/// LiftCollision); phase must not be None.
Elimination collision_elimination(CollisionPhase phase);

/// True if the gripper at `opening` (m) sweeps into the model (any object, the
/// grasped one included), an obstacle or the platform on the straight
/// approach from pregrasp_pose(X_WG, path.pregrasp_offset) (core/grasp.hpp)
/// to X_WG: each box's hull of both ends. Includes the grasp pose itself.
bool approach_collision(const SurfaceModel& model, const ModelBounds& bounds,
                        const std::vector<ObstacleSpec>& obstacles, const GripperSpec& gripper,
                        const Eigen::Isometry3d& X_WG, double opening, const ApproachPath& path);

/// True if the gripper with its fingers at `closed_opening` (m), swept from
/// X_WG up by path.lift_height along +z_W, overlaps an obstacle, the platform
/// or a model object that does not rise with the gripper: neither `object`
/// (the grasped one, an element of model.objects) nor one reaching between
/// the pads open at `opening` (reachable_extrusions > 0: the fingers close on
/// it too; the model often splits one object in two).
bool lift_collision(const SurfaceModel& model, const ModelBounds& bounds, const ModelObject& object,
                    const std::vector<ObstacleSpec>& obstacles, const GripperSpec& gripper,
                    const Eigen::Isometry3d& X_WG, double opening, double closed_opening, const ApproachPath& path);

/// Criterion 1 without the lift: Grasp if collision(), else Approach if
/// approach_collision(), else UnseenApproach if the same approach (the grasp
/// pose with a zero pregrasp_offset) reaches into model.unseen
/// (swept_gripper_unseen), else None.
CollisionPhase approach_phase(const SurfaceModel& model, const ModelBounds& bounds,
                              const std::vector<ObstacleSpec>& obstacles, const GripperSpec& gripper,
                              const Eigen::Isometry3d& X_WG, double opening, const ApproachPath& path);

/// Convex hull (CCW, no collinear points) of 2D points; Andrew's monotone chain.
Polygon2 convex_hull(std::vector<Eigen::Vector2d> points);

// --------------------------------------------------------------- pad rays

/// First hit of a ray with an object's extrusions.
struct RayHit {
  double gap = 0.0;                      ///< m, ray parameter (|d| = 1) of the hit
  int extrusion = -1;                    ///< index in the object's extrusions
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero(); ///< outward unit normal of the hit face
  bool wall = true;                      ///< side wall (true) or top/bottom cap (false)
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();  ///< m, the hit point p_W + gap d_W (world)
};

/// First hit of the ray p_W + t d_W (d unit, t in [0, t_max]) with any of the
/// object's extrusions (ties: lowest extrusion index), or nullopt. A ray that
/// starts inside an extrusion hits it at t = 0 with normal -d.
std::optional<RayHit> cast_ray(const ModelObject& object, const Eigen::Vector3d& p_W,
                               const Eigen::Vector3d& d_W, double t_max);

/// The rays of one finger pad face: one slot per sample point.
struct FaceProbe {
  int side = 0;                          ///< 0: the single finger (-y_G), 1: the paired fingers (+y_G)
  Eigen::Vector3d direction_W = Eigen::Vector3d::Zero(); ///< closing direction of the face (unit)
  std::vector<std::optional<RayHit>> rays;
};

/// Which of a pad's sample points a probe casts.
enum class PadSamples {
  All,     ///< the whole pad_rays_across x pad_rays_along grid
  Coarse,  ///< its corners, edge midpoints and centre: indices {0, (n-1)/2, n-1} each way (3 x 3 by default)
};

/// True if grid index i of n belongs to the coarse samples.
inline bool coarse_sample(int i, int n) { return i == 0 || i == n - 1 || i == (n - 1) / 2; }

/// Rays from the three pad faces of the open gripper toward the opposite
/// face, over a grid of pad_rays_across x pad_rays_along points including the
/// pad edges (or its coarse subset); each ray is as long as the opening.
/// Faces: single, pair at -x_G, pair at +x_G; rays in grid order (across
/// outer, along inner). A coarse probe's rays are bit-identical to the same
/// samples of the full probe.
std::vector<FaceProbe> probe_pads(const ModelObject& object, const GripperSpec& gripper,
                                  const Eigen::Isometry3d& X_WG, double opening,
                                  const PlanParams& params, PadSamples samples = PadSamples::All);

/// The full probe, reusing the rays of `coarse` (a PadSamples::Coarse probe of
/// the same grasp): identical to probe_pads(..., PadSamples::All).
std::vector<FaceProbe> complete_probe(const ModelObject& object, const GripperSpec& gripper,
                                      const Eigen::Isometry3d& X_WG, double opening, const PlanParams& params,
                                      const std::vector<FaceProbe>& coarse);

/// True if the single finger's face and at least one paired finger's face
/// each have a ray that meets the object.
bool has_contact(const std::vector<FaceProbe>& faces);

/// Predicted opening (m) once the fingers have closed on the object: the
/// fingers close symmetrically about G (midpoint coupling), so the first pad
/// to touch pushes the object until the other side touches too; the opening
/// less the smallest gap of the single side and of the paired side, clamped
/// to [gripper.opening_min, opening]; gripper.opening_min if a side has no hit.
double closed_opening(const std::vector<FaceProbe>& faces, const GripperSpec& gripper, double opening);

/// Criterion 2 (m): smallest ray gap over all faces; +inf if no ray hits.
double clearance(const std::vector<FaceProbe>& faces);

/// Criterion 3 (m): |p_WGo - centroid_W|.
double centroid_distance(const ModelObject& object, const Eigen::Isometry3d& X_WG);

/// Criterion 4 (m): z of G's origin above the platform top (z = 0).
double grasp_height(const Eigen::Isometry3d& X_WG);

/// Signed angle (rad, (-pi, pi]) between a hit face and the finger face plane:
/// for a side wall, the rotation about z_W from the closing direction d to
/// the wall's inward normal; for a cap, the unsigned angle between them.
double contact_angle(const RayHit& hit, const Eigen::Vector3d& direction_W);

/// Criterion 5 (rad): population stddev of contact_angle over every ray hit
/// of every face; 0 with fewer than two hits.
double angle_stddev(const std::vector<FaceProbe>& faces);

/// Criterion 6 (m): max over faces with hits of (max - min gap of that face).
double clearance_deviation(const std::vector<FaceProbe>& faces);

/// Criterion 7 (count): distinct extrusions hit by a ray whose gap is within
/// `tolerance` (m) of the smallest gap of its side (single or pair), i.e.
/// touched when the fingers close until their first contact.
int surface_contact(const std::vector<FaceProbe>& faces, double tolerance);

/// Criterion 8 (dimensionless, >= 0): friction-cone alignment. Over the
/// contact hits (those surface_contact counts: gap within `tolerance` (m) of
/// the smallest gap of their side), the largest |contact_angle| between the
/// closing direction and the touched face's inward normal, divided by the
/// friction-cone half-angle atan(`friction`): 0 pushes along the normal, 1 at
/// the cone's edge, > 1 the contact slips. 0 without hits; +inf if
/// friction = 0 and the worst angle is > 0.
double friction_alignment(const std::vector<FaceProbe>& faces, double friction, double tolerance);

/// Criterion 9 (m, >= 0): gravity lever arm about the closing axis,
/// |((centroid_W - p_WGo) x (-z_W)) . y_G|: the torque of the object's weight
/// about the grasp axis divided by m g (the planner does not know the mass).
double gravity_torque(const ModelObject& object, const Eigen::Isometry3d& X_WG);

/// Criterion 11 (m², >= 0): predicted pad contact area. Each ray of a full
/// probe stands for a cell of its pad, finger_width x finger_length /
/// (pad_rays_across x pad_rays_along); a side's area is its touched rays
/// (gap within `tolerance` (m) of the side's smallest gap, as in
/// surface_contact) times the cell area, summed over the side's faces; the
/// smaller of the two sides (0 if a side touches nothing).
double contact_area(const std::vector<FaceProbe>& faces, const GripperSpec& gripper, const PlanParams& params,
                    double tolerance);

/// Criterion 12 (m, [0, finger_length]): grasp depth, the extent along the
/// approach axis z_G of the object's part between the pads: over the rows of
/// the pad grid (pad_rays_along rows along z_G, each finger_length /
/// pad_rays_along long) that have a ray hit on any face, (last row - first
/// row + 1) x row length; 0 without hits. `faces` is a full probe.
double grasp_depth(const std::vector<FaceProbe>& faces, const GripperSpec& gripper, const PlanParams& params);

/// The criteria that need only the pose (height, centroid_distance,
/// gravity_torque); the others keep their defaults.
CriteriaValues pose_criteria(const ModelObject& object, const Eigen::Isometry3d& X_WG);

/// True if a box of the gripper at `opening` lies below the platform top
/// (the cheap, exact part of criterion 1).
bool below_platform(const GripperSpec& gripper, const Eigen::Isometry3d& X_WG, double opening);

/// Margin (m) by which reachable_extrusions grows the pads' closing volume,
/// so that a ray touching an extrusion exactly at the volume's boundary counts.
inline constexpr double kReachMargin = 1e-6;

/// Extrusions of the object that overlap the closing volume of the open
/// gripper (in G: |x| <= spacing/2 + width/2, |y| <= opening/2,
/// |z| <= length/2, grown by kReachMargin): every pad ray lies in it, so
/// this bounds surface_contact from above without casting a ray.
int reachable_extrusions(const ModelObject& object, const GripperSpec& gripper, const Eigen::Isometry3d& X_WG,
                         double opening);

/// Optimistic raw values: each on the side of the true value that scores at
/// least as well (exact pose-only values, clearance at most clearance_max,
/// lower bounds of angle_stddev, clearance_deviation, friction_alignment, an
/// upper bound of surface_contact). Their weighted score is an upper bound of
/// the true score: normalise() is monotone in each (clearance up to
/// clearance_max) and the score uses the same arithmetic, IEEE rounding being
/// monotone.
double bound_score(const CriteriaValues& optimistic, const CriteriaWeights& weights, FingerInterface interface);

/// The cheap stage's optimistic values: `pose_values`' pose-only criteria,
/// clearance at its peak clearance_max, angle_stddev, clearance_deviation and
/// friction_alignment 0, surface_contact = `extrusion_count`
/// (reachable_extrusions).
CriteriaValues cheap_optimistic(const CriteriaValues& pose_values, int extrusion_count,
                                const CriteriaWeights& weights);

/// bound_score(cheap_optimistic(pose_values, extrusion_count, weights), weights, interface).
double score_upper_bound(const CriteriaValues& pose_values, int extrusion_count, const CriteriaWeights& weights,
                         FingerInterface interface);

/// Lower bound (rad) of angle_stddev of any probe containing the hits of
/// `coarse` among at most `max_hits` hits: the population variance of n
/// values is at least k/n times that of any k of them (the sum of squared
/// deviations from the full mean exceeds that of the k from their own mean),
/// so stddev >= sqrt(k var_k / max_hits); shrunk by 1e-9 relative and 1e-12
/// rad absolute for rounding. 0 with fewer than two coarse hits.
double angle_stddev_lower_bound(const std::vector<FaceProbe>& coarse, int max_hits);

/// Upper bound of surface_contact of any probe extending `coarse` (its rays
/// among the full probe's): a touched extrusion is met by a ray whose gap is
/// at most its side's smallest gap + `tolerance`, and the full probe's
/// smallest gap of a side is at most the coarse one, g. So the hit lies in
/// the face's rectangle swept g + tolerance toward the other side (single:
/// |x_G| <= width/2; pair: |x_G| <= spacing/2 + width/2; the whole opening for
/// a side without coarse hits), grown by kReachMargin: the count of the
/// object's extrusions overlapping either swept box.
int surface_contact_upper_bound(const ModelObject& object, const GripperSpec& gripper,
                                const Eigen::Isometry3d& X_WG, double opening,
                                const std::vector<FaceProbe>& coarse, double tolerance);

/// The coarse stage of a candidate: the exact collision test, the coarse pad
/// rays and what they bound.
struct CoarseStage {
  CollisionPhase collision = CollisionPhase::None; ///< criterion 1 without the lift (approach_phase), exact
  std::vector<FaceProbe> faces; ///< the PadSamples::Coarse probe
  bool contact = false;         ///< both sides hit among the coarse rays (then has_contact of the full probe too)
  double clearance_upper = 0.0; ///< m: clearance of the coarse rays, >= the full clearance (+inf without hits)
  CriteriaValues optimistic;    ///< optimistic raw values (see bound_score)
};

/// The coarse stage of a grasp of `object`; `optimistic` tightens
/// `cheap` (the cheap stage's optimistic values) with the coarse rays:
/// clearance <= clearance_upper, clearance_deviation >= that of the coarse
/// rays (the same gaps, fewer of them), angle_stddev_lower_bound,
/// surface_contact_upper_bound. `path`: the lift trial's (approach_phase).
CoarseStage coarse_stage(const SurfaceModel& model, const ModelBounds& bounds, const ModelObject& object,
                         const std::vector<ObstacleSpec>& obstacles, const GripperSpec& gripper,
                         const Eigen::Isometry3d& X_WG, double opening, const PlanParams& params,
                         double contact_tolerance, const CriteriaValues& cheap, const ApproachPath& path);

/// The raw criteria of a grasp and whether both sides meet the object.
/// values.wrench_quality is left NaN (not computed): it costs a 6-D hull,
/// and plan() computes it from `faces` only where it is needed.
struct Evaluation {
  CriteriaValues values;
  bool contact = false;  ///< has_contact() of the pad rays
  CollisionPhase collision = CollisionPhase::None;  ///< where criterion 1 applies (values.collision: not None)
  std::vector<FaceProbe> faces;  ///< the full probe the values were read from
};

/// All raw criteria of a grasp of `object` (an element of model.objects)
/// at `opening` (m); `contact_tolerance` (m) as in surface_contact and
/// friction_alignment (with the gripper's friction); criterion 1 along
/// `path` (approach_phase, then lift_collision at the closed_opening of the
/// pad rays).
Evaluation evaluate_criteria(const SurfaceModel& model, const ModelObject& object,
                             const std::vector<ObstacleSpec>& obstacles, const GripperSpec& gripper,
                             const Eigen::Isometry3d& X_WG, double opening, const PlanParams& params,
                             double contact_tolerance, const ApproachPath& path);

/// The same, identical results, with the model's bounds precomputed and, if
/// `coarse` is given, its collision and rays reused.
Evaluation evaluate_criteria(const SurfaceModel& model, const ModelBounds& bounds, const ModelObject& object,
                             const std::vector<ObstacleSpec>& obstacles, const GripperSpec& gripper,
                             const Eigen::Isometry3d& X_WG, double opening, const PlanParams& params,
                             double contact_tolerance, const CoarseStage* coarse, const ApproachPath& path);

// ------------------------------------------------------------ wrench space

/// 6-D wrench [f (N); tau / rho (N)] on the object, tau about its model centroid.
using Wrench = Eigen::Matrix<double, 6, 1>;

/// Edges m of each contact's linearised friction cone: a pyramid inscribed
/// in the cone (conservative). GraspIt!'s default is 8; 4 costs a fifth of
/// it (bench_plan BM_Real_WrenchQuality) and keeps what epsilon predicts.
inline constexpr int kFrictionConeEdges = 4;

/// A predicted point contact of a finger pad on the object.
struct PadContact {
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();   ///< m, on the model surface (world)
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ(); ///< unit inward normal of the touched face (world): the pad pushes along it
};

/// The predicted contacts of a probe: its touched hits (gap within
/// `tolerance` (m) of their side's smallest gap, as in surface_contact),
/// grouped by side, extrusion, normal and plane (|n . (p - p0)| <= 1e-9 m);
/// of each group only the corners of its hit points' convex hull in the
/// plane. Exact for the wrench hull: a wrench is affine in the contact point
/// for a fixed force, so points inside the hull of a group add nothing.
std::vector<PadContact> pad_contacts(const std::vector<FaceProbe>& faces, double tolerance);

/// Torque scale rho (m, > 0): the largest distance from the object's
/// centroid_W to a vertex (bottom or top) of its extrusions, as GraspIt!'s
/// maximum radius; 1 m for an object without vertices.
double torque_scale(const ModelObject& object);

/// The primitive wrenches of `contacts`: per contact, for k = 0..edges-1, the
/// cone edge f = n + mu (cos(2 pi k / edges) t1 + sin(2 pi k / edges) t2)
/// (unit normal force; t1 = unit(n x z_W), or n x x_W when n is vertical,
/// t2 = n x t1) and [f; ((p - centre_W) x f) / rho]. mu = max(friction, 0);
/// with mu = 0 one wrench per contact (the normal force).
std::vector<Wrench> contact_wrenches(const std::vector<PadContact>& contacts, const Eigen::Vector3d& centre_W,
                                     double friction, double rho, int edges = kFrictionConeEdges);

/// Ferrari-Canny epsilon of a wrench set (dimensionless, N per unit summed
/// normal force): the radius of the largest origin-centred ball inside the
/// convex hull of `wrenches`, the smallest distance from the origin to a
/// facet of the hull (Qhull, as GraspIt! computes it); 0 if the wrenches do
/// not span 6-D (fewer than 7, or a singular value below 1e-9 of the
/// largest) or the origin is not inside the hull.
double wrench_hull_radius(const std::vector<Wrench>& wrenches);

/// Criterion 10 (dimensionless, >= 0): wrench-space quality epsilon of a
/// grasp of `object` from its full probe `faces`: wrench_hull_radius of
/// contact_wrenches(pad_contacts(faces, tolerance), centroid_W, friction,
/// torque_scale(object), edges).
double wrench_quality(const ModelObject& object, const std::vector<FaceProbe>& faces, double friction,
                      double tolerance, int edges = kFrictionConeEdges);

// ------------------------------------------------------------- candidates

/// Midpoint (xy, m) of the chord of the object's footprint (union of its
/// extrusion polygons) along the ray from `start` in direction `inward`
/// (unit): entry is `start`, exit the first point where the ray leaves the
/// footprint. Returns `start` if the ray never runs inside.
Eigen::Vector2d chord_midpoint(const ModelObject& object, const Eigen::Vector2d& start,
                               const Eigen::Vector2d& inward);

/// Pose of a candidate on segment `segment` of `extrusion` of `object`
/// (see docs/criteria.md for the construction), or nullopt for a
/// zero-length segment.
std::optional<Eigen::Isometry3d> candidate_pose(const ModelObject& object, int extrusion, int segment,
                                                GraspKind kind, const GripperSpec& gripper,
                                                const PlanParams& params);

/// All candidates, ordered by object, extrusion, segment, gripper, kind (Top
/// first); ids are their indices. Criteria are not evaluated; a zero-length
/// segment's candidates are eliminated as Elimination::DegenerateSegment.
std::vector<Candidate> generate_candidates(const SurfaceModel& model,
                                           const std::vector<GripperSpec>& grippers,
                                           const PlanParams& params);

}  // namespace graspcell::plan_detail
