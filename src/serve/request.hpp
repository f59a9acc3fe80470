#pragma once
/// The requests of `graspcell serve` decoded into plain structs (docs/serve.md).
/// Decoding is pure (no files, no image decoding, no clock), so that the
/// fuzzer can drive it with any bytes (tests/fuzz/fuzz_plan_request.cpp): it
/// checks a request's shape and sizes; the files a request carries are read
/// later by the same loaders the command line uses.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/errors.hpp"

namespace graspcell {

/// One part of a multipart/form-data body, as the HTTP layer received it.
struct FormPart {
  std::string name;      ///< the form field (`left`, `right`, `camera`, ...)
  std::string filename;  ///< the uploaded file's name, if any (messages name it)
  std::string content;   ///< its bytes
};

/// The boundary of a `multipart/form-data; boundary=B` Content-Type (B
/// quoted or not, 1-70 characters, RFC 2046); nullopt if `content_type` is
/// not multipart/form-data or names no valid boundary. Case-insensitive.
std::optional<std::string> form_data_boundary(const std::string& content_type);

/// Cuts a multipart/form-data body (RFC 7578) at `boundary` into its parts:
/// each part's name and filename from its Content-Disposition header, its
/// bytes copied out. A preamble before the first boundary and an epilogue
/// after the closing one are ignored. A missing first or closing boundary, a
/// part without `Content-Disposition: form-data; name=...`, malformed
/// header lines and more than `max_parts` parts throw InputError (key
/// "body"). Pure.
std::vector<FormPart> parse_form_data(const std::string& body, const std::string& boundary, int max_parts = 64);

/// Bounds a request is checked against before any of its work starts.
struct RequestLimits {
  long max_image_pixels = 2048L * 2048;  ///< width x height of each image, at most Limits::max_image_pixels
  int max_top_k = 1000;                  ///< largest `top_k` a request may ask for, >= 1
};

/// A request too large to take (HTTP 413): an InputError naming the field.
class RequestTooLarge : public InputError {
 public:
  using InputError::InputError;
};

/// A file a request carries.
struct RequestFile {
  std::string content;  ///< its bytes
  std::string name;     ///< what messages call it: its part's file name, else the field's name
};

/// A rectified stereo pair and its rig.
struct StereoPairFiles {
  std::string left_png;  ///< the left (reference) image, PNG bytes
  std::string right_png; ///< the right image, PNG bytes, the left's size
  RequestFile camera;    ///< OpenCV FileStorage camera file, as `graspcell render` writes camera.yaml
  int width = 0, height = 0;  ///< px, the images' size (from the PNG headers)
};

/// POST /v1/plan, decoded: what to sense (a stereo pair, or a point cloud)
/// and what to plan with.
struct PlanRequest {
  std::optional<StereoPairFiles> pair;  ///< exactly one of pair and cloud is set
  std::optional<RequestFile> cloud;     ///< a point cloud in the world frame (z up, platform top at z = 0)
  bool cloud_is_ply = false;            ///< the cloud is PLY (its name ends .ply), else PCD (.pcd)
  std::optional<RequestFile> weights;   ///< a criteria weights file (default: the server's)
  std::vector<std::string> grippers;    ///< gripper names, unique (empty: every gripper the server loaded)
  int top_k = 5;                        ///< ranked grasps to return, in [1, RequestLimits::max_top_k]
};

/// A scene of an experiment file the server ships, by its id.
struct ExperimentScene {
  std::string experiment;  ///< the file, relative to the server's scenes/experiments/ (no `..`), e.g. "smoke.yaml"
  std::string scene;       ///< its scene id ("demo", "gen-000001") or its 0-based index in experiment order
};

/// POST /v1/execute, decoded: a scene to settle and the grasps to lift in it.
struct ExecuteRequest {
  RequestFile scene;          ///< a scene file (docs/formats.md); its grippers are the server's (unset with experiment)
  std::optional<ExperimentScene> experiment;  ///< instead of a scene file: that experiment's scene
  RequestFile grasps;         ///< grasps.json or another planner's CSV (docs/physics.md, "Batch execution")
  bool grasps_are_json = false;  ///< the grasps part is named *.json, else *.csv
  std::optional<int> top;     ///< only the first K grasps, in [1, RequestLimits::max_top_k]
};

/// The size of a PNG from its header (signature and IHDR chunk), without
/// decoding it. Throws InputError(field, 0, field, ...) if `bytes` do not
/// start as a PNG does.
struct PngSize {
  int width = 0;   ///< px, >= 1
  int height = 0;  ///< px, >= 1
};
PngSize png_size(const std::string& bytes, const std::string& field);

/// Decodes the parts of a POST /v1/plan body: either `left` and `right`
/// (PNG, the same size, each at most limits.max_image_pixels, else
/// RequestTooLarge) with `camera`, or `cloud` (a file named *.ply or *.pcd);
/// optional `weights`, `grippers` (comma-separated names) and `top_k` (a
/// decimal integer). A part named otherwise, a part given twice, a missing
/// or empty part, a pair and a cloud together, and a malformed value throw
/// InputError whose key is the part's name. Pure; the parts' bytes are
/// moved into the result, not copied.
PlanRequest decode_plan_request(std::vector<FormPart> parts, const RequestLimits& limits);

/// Decodes the parts of a POST /v1/execute body: `scene` and `grasps` (a
/// file named *.json or *.csv), optional `top` (a decimal integer). With
/// `experiment` (a relative path ending .yaml, no `..`), `scene` is a scene
/// id or index of that experiment instead of a file. Unknown, repeated,
/// missing or empty parts and malformed values throw InputError whose key is
/// the part's name. Pure; the parts' bytes are moved, not copied.
ExecuteRequest decode_execute_request(std::vector<FormPart> parts, const RequestLimits& limits);

}  // namespace graspcell
