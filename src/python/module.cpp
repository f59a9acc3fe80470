/// graspcell's Python module (docs/python.md): load a scene, run the loop on
/// it, read the images, depth, disparity and cloud as numpy arrays, and the
/// model, plan, best grasp and lift trials as plain Python objects. A front
/// end over the loop (src/loop/loop.hpp), as the command line is.
#include <pybind11/pybind11.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstddef>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/data_dir.hpp"
#include "core/errors.hpp"
#include "core/version.hpp"
#include "loop/loop.hpp"
#include "parsing/load.hpp"
#include "physics/lift_failure.hpp"
#include "records/grasps.hpp"
#include "records/json.hpp"

namespace py = pybind11;

namespace graspcell {
namespace {

namespace fs = std::filesystem;

/// graspcell.InputError (a ValueError): made once at import, lives as long as the interpreter.
PyObject* input_error_type = nullptr;

/// Raises graspcell.InputError with the file, line and key of `e` as attributes.
void raise_input_error(const InputError& e) {
  py::object error = py::reinterpret_borrow<py::object>(input_error_type)(e.what());
  error.attr("file") = e.file().string();
  error.attr("line") = e.line();
  error.attr("key") = e.key();
  error.attr("message") = e.message();
  PyErr_SetObject(input_error_type, error.ptr());
}

/// A copy of an 8-bit 3-channel BGR image as an H x W x 3 uint8 RGB array.
py::array_t<std::uint8_t> rgb_array(const cv::Mat& bgr) {
  py::array_t<std::uint8_t> out({bgr.rows, bgr.cols, 3});
  auto a = out.mutable_unchecked<3>();
  for (int r = 0; r < bgr.rows; ++r)
    for (int c = 0; c < bgr.cols; ++c) {
      const cv::Vec3b& p = bgr.at<cv::Vec3b>(r, c);
      for (int k = 0; k < 3; ++k) a(r, c, k) = p[2 - k];
    }
  return out;
}

/// A copy of a CV_32F image as an H x W float32 array; None when it is empty.
py::object float_array(const cv::Mat& image) {
  if (image.empty()) return py::none();
  CV_Assert(image.type() == CV_32F);
  py::array_t<float> out({image.rows, image.cols});
  for (int r = 0; r < image.rows; ++r)
    std::memcpy(out.mutable_data(r, 0), image.ptr<float>(r), sizeof(float) * static_cast<std::size_t>(image.cols));
  return std::move(out);
}

/// A copy of the cloud's points as an N x 3 float32 array (world frame, m).
py::array_t<float> points_array(const PointCloud& cloud) {
  const auto n = static_cast<py::ssize_t>(cloud.points_W.size());
  py::array_t<float> out({n, py::ssize_t{3}});
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "points_W is n x 3 contiguous floats");
  std::memcpy(out.mutable_data(), cloud.points_W.data(), sizeof(float) * 3 * cloud.points_W.size());
  return out;
}

/// A copy of the cloud's colours as an N x 3 uint8 RGB array; None when it has none.
py::object colours_array(const PointCloud& cloud) {
  if (cloud.rgb.size() != cloud.points_W.size() || cloud.rgb.empty()) return py::none();
  py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(cloud.rgb.size()), py::ssize_t{3}});
  static_assert(sizeof(cloud.rgb[0]) == 3, "rgb is n x 3 contiguous bytes");
  std::memcpy(out.mutable_data(), cloud.rgb.data(), 3 * cloud.rgb.size());
  return std::move(out);
}

/// X_WG as a 4 x 4 float64 array (m).
py::array_t<double> pose_array(const Eigen::Isometry3d& X) {
  py::array_t<double> out({4, 4});
  auto a = out.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a(r, c) = X.matrix()(r, c);
  return out;
}

/// A JSON record as the Python objects json.loads makes of it (dicts, lists, numbers, strings, None).
py::object from_json(const nlohmann::json& record) {
  return py::module_::import("json").attr("loads")(record.dump());
}

/// The plan's best candidate as a dict; None when no candidate was accepted.
py::object best_grasp(const PlanResult& plan) {
  if (!plan.best) return py::none();
  const Candidate& best = plan.candidates[static_cast<std::size_t>(*plan.best)];
  py::dict d;
  d["id"] = best.id;
  d["gripper"] = best.grasp.gripper;
  d["X_WG"] = pose_array(best.grasp.X_WG);
  d["opening"] = best.grasp.opening;
  d["score"] = best.score;
  return std::move(d);
}

/// A lift trial's outcome as a dict (docs/physics.md).
py::dict trial_dict(const TrialResult& trial) {
  const LiftOutcome& o = trial.outcome;
  py::dict d;
  d["selection"] = trial.request.selection;
  d["success"] = o.success;
  d["failure"] = o.failure ? py::object(py::str(name(*o.failure))) : py::object(py::none());
  d["lift_height"] = o.lift_height;
  d["slip_mm"] = o.slip_mm;
  d["tilt_deg"] = o.tilt_deg;
  d["score"] = o.score;
  if (trial.verdict) d["p_success"] = trial.verdict->p_success;
  return d;
}

/// What run() returns: every stage's output that was reached, copied out of the LoopResult.
struct Result {
  py::object left = py::none(), right = py::none();  ///< H x W x 3 uint8 RGB
  py::object depth = py::none();                     ///< H x W float32, ground truth, m along the optical axis
  py::object disparity = py::none();                 ///< H x W float32, px
  py::object points = py::none();                    ///< N x 3 float32, world frame, m
  py::object colours = py::none();                   ///< N x 3 uint8 RGB, or None
  py::object model = py::none();                     ///< model.json's record
  py::object plan = py::none();                      ///< grasps.json's record: every candidate and its criteria
  py::object best = py::none();                      ///< dict, or None
  py::list trials;                                   ///< dicts, in request order
};

Result to_python(const LoopResult& r, const std::vector<GripperSpec>& grippers) {
  Result out;
  if (r.frame) {
    out.left = rgb_array(r.frame->left);
    if (!r.frame->right.empty()) out.right = rgb_array(r.frame->right);
    out.depth = float_array(r.frame->depth);
  }
  out.disparity = float_array(r.disparity);
  if (r.cloud) {
    out.points = points_array(*r.cloud);
    out.colours = colours_array(*r.cloud);
  }
  if (r.model) out.model = from_json(model_to_json(*r.model));
  if (r.plan) {
    out.plan = from_json(to_json(grasps_record(*r.plan, grippers)));
    out.best = best_grasp(*r.plan);
  }
  for (const TrialResult& t : r.trials) out.trials.append(trial_dict(t));
  return out;
}

Stage stage_named(const std::string& stage) {
  for (int s = 0; s <= static_cast<int>(Stage::Execute); ++s)
    if (stage == stage_name(static_cast<Stage>(s))) return static_cast<Stage>(s);
  throw py::value_error("no stage '" + stage + "' (settle, render, stereo, model, plan, execute)");
}

/// The loop on a loaded scene, up to `last`, with the GIL released while it runs.
Result run(const Scene& scene, const std::string& last, const std::vector<fs::path>& grippers,
           const std::optional<fs::path>& weights, const std::optional<fs::path>& protocol) {
  LoopRequest request;
  request.last = stage_named(last);
  LoopResult result;
  std::vector<GripperSpec> specs;
  {
    py::gil_scoped_release unlocked;
    const fs::path data = data_dir();
    const fs::path weights_file = weights.value_or(data / "scenes/config/weights.yaml");
    const fs::path protocol_file = protocol.value_or(data / "scenes/config/lift_protocol.yaml");
    const LoopInputs inputs{scene,
                            load_grippers(gripper_files(scene, grippers)),
                            load_weights(weights_file),
                            load_plan_params(weights_file),
                            load_protocol(protocol_file),
                            load_settle(protocol_file),
                            std::nullopt};
    result = Loop().run(inputs, request);
    specs = inputs.grippers;
  }
  return to_python(result, specs);
}

}  // namespace
}  // namespace graspcell

PYBIND11_MODULE(graspcell, m) {
  using namespace graspcell;
  m.doc() = "graspcell: settle, render, sense, plan and lift-test grasps in a simulated workcell";
  m.attr("__version__") = version();
  m.attr("__git_revision__") = git_revision();

  input_error_type = PyErr_NewExceptionWithDoc(
      "graspcell.InputError", "Bad input: .file, .line (0: the whole file) and .key name where; .message says what.",
      PyExc_ValueError, nullptr);
  m.attr("InputError") = py::handle(input_error_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      raise_input_error(e);
    }
  });

  py::class_<Scene>(m, "Scene", "A loaded scene file (read-only)")
      .def_readonly("name", &Scene::name)
      .def_readonly("source", &Scene::source, "the file it was loaded from")
      .def_readonly("seed", &Scene::seed)
      .def_readonly("grippers", &Scene::grippers, "gripper files (absolute); empty: the default gripper")
      .def_property_readonly("objects",
                             [](const Scene& s) {
                               std::vector<std::string> names;
                               for (const ObjectSpec& o : s.objects) names.push_back(o.name);
                               return names;
                             },
                             "object names, in scene order")
      .def("__repr__",
           [](const Scene& s) { return "<graspcell.Scene '" + s.name + "' from " + s.source.string() + ">"; });

  m.def("load_scene", [](const std::filesystem::path& path) { return load_scene(path); }, py::arg("path"),
        "Loads and validates a scene file (docs/formats.md); raises InputError on bad input.");

  py::class_<Result>(m, "Result", "What run() produced; None where a stage was not reached")
      .def_readonly("left", &Result::left, "left image, H x W x 3 uint8 RGB")
      .def_readonly("right", &Result::right, "right image, H x W x 3 uint8 RGB")
      .def_readonly("depth", &Result::depth,
                    "ground-truth depth, H x W float32, m along the optical axis (inf: nothing drawn)")
      .def_readonly("disparity", &Result::disparity, "stereo disparity, H x W float32, px")
      .def_readonly("points", &Result::points, "the point cloud, N x 3 float32, world frame, m")
      .def_readonly("colours", &Result::colours, "the cloud's colours, N x 3 uint8 RGB")
      .def_readonly("model", &Result::model, "the surface model: model.json's record (docs/outputs.md)")
      .def_readonly("plan", &Result::plan,
                    "the plan: grasps.json's record, every candidate with its criteria (docs/outputs.md)")
      .def_readonly("best", &Result::best, "the best grasp: dict of id, gripper, X_WG (4 x 4, m), opening (m), score")
      .def_readonly("trials", &Result::trials, "the lift trials: dicts of success, failure, lift_height (m), ...");

  m.def("run", &graspcell::run, py::arg("scene"), py::arg("last") = "execute",
        py::arg("grippers") = std::vector<std::filesystem::path>{}, py::arg("weights") = py::none(),
        py::arg("protocol") = py::none(),
        "Runs the loop on `scene` up to stage `last` (settle, render, stereo, model, plan, execute), as "
        "`graspcell run` does; grippers, weights and protocol default to the scene's and the shipped ones. The GIL "
        "is released while it runs. Raises InputError on bad input.");
}
