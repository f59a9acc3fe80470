/// graspcell's Python module (docs/python.md): load a scene, run the loop on
/// it, read the images, depth, disparity and cloud as numpy arrays, and the
/// model, plan, best grasp and lift trials as plain Python objects. A front
/// end over the loop (src/loop/loop.hpp), as the command line is.
#include <pybind11/pybind11.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <opencv2/core.hpp>

#include "core/data_dir.hpp"
#include "core/errors.hpp"
#include "core/version.hpp"
#include "loop/loop.hpp"
#include "rank/success_model.hpp"
#include "parsing/load.hpp"
#include "physics/lift_failure.hpp"
#include "python/module.hpp"
#include "python/views.hpp"
#include "records/grasps.hpp"
#include "records/json.hpp"

namespace py = pybind11;

namespace graspcell {

namespace fs = std::filesystem;

py::object from_json(const nlohmann::json& record) {
  using Type = nlohmann::json::value_t;
  switch (record.type()) {
    case Type::boolean: return py::bool_(record.get<bool>());
    case Type::number_integer: return py::int_(record.get<std::int64_t>());
    case Type::number_unsigned: return py::int_(record.get<std::uint64_t>());
    case Type::number_float: {
      // As the record's file has it: a non-finite number is written as null.
      const double x = record.get<double>();
      return std::isfinite(x) ? py::object(py::float_(x)) : py::object(py::none());
    }
    case Type::string: return py::str(record.get_ref<const std::string&>());
    case Type::array: {
      py::list list(record.size());
      for (std::size_t i = 0; i < record.size(); ++i) list[i] = from_json(record[i]);
      return std::move(list);
    }
    case Type::object: {
      py::dict dict;
      for (auto it = record.begin(); it != record.end(); ++it) dict[py::str(it.key())] = from_json(it.value());
      return std::move(dict);
    }
    default: return py::none();  // null, binary, discarded
  }
}

LoopInputs loop_inputs(const Scene& scene, const std::vector<GripperArg>& grippers,
                       const std::optional<WeightsArg>& weights, const std::optional<ProtocolArg>& protocol) {
  const WeightsView w = weights ? as_view(*weights) : weights_view(data_dir() / "scenes/config/weights.yaml");
  const ProtocolView p = protocol ? as_view(*protocol) : protocol_view(data_dir() / "scenes/config/lift_protocol.yaml");
  return LoopInputs{scene, run_grippers(scene, grippers), w, w.plan, p, p.settle, std::nullopt};
}

namespace {

/// Where a SIGINT during run_interruptibly goes (lock-free atomics: set from the handler).
std::atomic<bool> sigint_came{false};
std::atomic<CancelToken*> sigint_cancel{nullptr};
std::atomic<std::atomic<int>*> sigint_stop_signal{nullptr};

extern "C" void stop_on_sigint(int) {
  sigint_came.store(true);
  if (CancelToken* cancel = sigint_cancel.load()) cancel->cancel();
  if (std::atomic<int>* stop = sigint_stop_signal.load()) stop->store(SIGINT);
}

/// True on the interpreter's main thread, the only one Python runs signal handlers on.
bool on_python_main_thread() {
  const py::module_ threading = py::module_::import("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

}  // namespace

void run_interruptibly(const std::function<void()>& work, CancelToken* cancel, std::atomic<int>* stop_signal) {
  struct sigaction previous {};
  const bool take_sigint = on_python_main_thread() && sigaction(SIGINT, nullptr, &previous) == 0 &&
                           previous.sa_handler != SIG_DFL && previous.sa_handler != SIG_IGN;
  if (take_sigint) {
    sigint_came = false;
    sigint_cancel = cancel;
    sigint_stop_signal = stop_signal;
    struct sigaction stop {};
    stop.sa_handler = stop_on_sigint;
    sigemptyset(&stop.sa_mask);
    sigaction(SIGINT, &stop, nullptr);
  }
  std::exception_ptr failed;
  {
    py::gil_scoped_release unlocked;
    try {
      work();
    } catch (...) {
      failed = std::current_exception();
    }
  }
  if (take_sigint) {
    sigaction(SIGINT, &previous, nullptr);
    sigint_cancel = nullptr;
    sigint_stop_signal = nullptr;
    // Python's handler (KeyboardInterrupt by default) runs now, as if the signal came now.
    if (sigint_came && PyErr_SetInterruptEx(SIGINT) == 0 && PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  if (failed) std::rethrow_exception(failed);
}

void run_loop_interruptibly(LoopRequest& request, const std::function<void()>& work) {
  const auto cancel = std::make_shared<CancelToken>();
  request.cancel = cancel;
  run_interruptibly(work, cancel.get(), nullptr);
}

namespace {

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

/// A copy of the cloud's left-image pixel indices as an N int32 array; None when it has none.
py::object pixels_array(const PointCloud& cloud) {
  if (cloud.pixel.size() != cloud.points_W.size() || cloud.pixel.empty()) return py::none();
  py::array_t<std::int32_t> out(static_cast<py::ssize_t>(cloud.pixel.size()));
  std::memcpy(out.mutable_data(), cloud.pixel.data(), sizeof(std::int32_t) * cloud.pixel.size());
  return std::move(out);
}

/// An H x W x 3 uint8 RGB array as an 8-bit 3-channel BGR image (a copy).
cv::Mat bgr_image(const py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>& rgb) {
  if (rgb.ndim() != 3 || rgb.shape(2) != 3) throw InputError("plan_cloud", 0, "left", "expected an H x W x 3 array");
  cv::Mat bgr(static_cast<int>(rgb.shape(0)), static_cast<int>(rgb.shape(1)), CV_8UC3);
  auto a = rgb.unchecked<3>();
  for (int r = 0; r < bgr.rows; ++r)
    for (int c = 0; c < bgr.cols; ++c)
      for (int k = 0; k < 3; ++k) bgr.at<cv::Vec3b>(r, c)[k] = a(r, c, 2 - k);
  return bgr;
}

/// X_WG as a 4 x 4 float64 array (m).
py::array_t<double> pose_array(const Eigen::Isometry3d& X) {
  py::array_t<double> out({4, 4});
  auto a = out.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a(r, c) = X.matrix()(r, c);
  return out;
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

/// What run() returns: every stage's output that was reached, copied out of
/// the LoopResult; the model and plan records are made on first access.
class Result {
 public:
  py::object left = py::none(), right = py::none();  ///< H x W x 3 uint8 RGB
  py::object depth = py::none();                     ///< H x W float32, ground truth, m along the optical axis
  py::object disparity = py::none();                 ///< H x W float32, px
  py::object points = py::none();                    ///< N x 3 float32, world frame, m
  py::object colours = py::none();                   ///< N x 3 uint8 RGB, or None
  py::object pixels = py::none();                    ///< N int32: left-image index v * W + u of each point, or None
  py::object best = py::none();                      ///< dict, or None
  py::list trials;                                   ///< dicts, in request order

  /// `cloud`: copy the cloud out too (false: it was given, the caller has it).
  Result(LoopResult&& r, std::vector<GripperSpec> grippers, bool cloud) : grippers_(std::move(grippers)) {
    if (r.frame) {
      left = rgb_array(r.frame->left);
      if (!r.frame->right.empty()) right = rgb_array(r.frame->right);
      depth = float_array(r.frame->depth);
    }
    disparity = float_array(r.disparity);
    if (r.cloud && cloud) {
      points = points_array(*r.cloud);
      colours = colours_array(*r.cloud);
      pixels = pixels_array(*r.cloud);
    }
    if (r.plan) best = best_grasp(*r.plan);
    for (const TrialResult& t : r.trials) trials.append(trial_dict(t));
    model_source_ = std::move(r.model);
    plan_source_ = std::move(r.plan);
  }

  /// model.json's record, or None.
  py::object model() {
    if (model_source_) {
      model_ = from_json(model_to_json(*model_source_));
      model_source_.reset();
    }
    return model_;
  }

  /// grasps.json's record (every candidate and its criteria), or None.
  py::object plan() {
    if (plan_source_) {
      plan_ = from_json(to_json(grasps_record(*plan_source_, grippers_)));
      plan_source_.reset();
    }
    return plan_;
  }

 private:
  std::vector<GripperSpec> grippers_;
  std::optional<SurfaceModel> model_source_;
  std::optional<PlanResult> plan_source_;
  py::object model_ = py::none(), plan_ = py::none();
};

Stage stage_named(const std::string& stage) {
  for (int s = 0; s <= static_cast<int>(Stage::Execute); ++s)
    if (stage == stage_name(static_cast<Stage>(s))) return static_cast<Stage>(s);
  throw py::value_error("no stage '" + stage + "' (settle, render, stereo, model, plan, execute)");
}

/// The loop on a loaded scene, up to `last`, with the GIL released while it runs.
Result run(const Scene& scene, const std::string& last, const std::vector<GripperArg>& grippers,
           const std::optional<WeightsArg>& weights, const std::optional<ProtocolArg>& protocol,
           const std::optional<fs::path>& ranker) {
  LoopRequest request;
  request.last = stage_named(last);
  LoopResult result;
  std::vector<GripperSpec> specs;
  run_loop_interruptibly(request, [&] {
    LoopInputs inputs = loop_inputs(scene, grippers, weights, protocol);
    if (ranker) inputs.ranker = SuccessModel::load(*ranker);
    result = Loop().run(inputs, request);
    specs = inputs.grippers;
  });
  return Result(std::move(result), std::move(specs), true);
}

/// N x `columns` rows of `array` (InputError naming `key` otherwise); n < 0: any N.
void check_rows(const py::array& array, py::ssize_t n, py::ssize_t columns, const char* key) {
  const bool ok = columns > 0 ? array.ndim() == 2 && array.shape(1) == columns : array.ndim() == 1;
  if (!ok || (n >= 0 && array.shape(0) != n))
    throw InputError("plan_cloud", 0, key,
                     std::string("expected an N") + (columns > 0 ? " x " + std::to_string(columns) : "") + " array" +
                         (n >= 0 ? " of N = " + std::to_string(n) + " rows" : ""));
}

template <typename T>
using InArray = py::array_t<T, py::array::c_style | py::array::forcecast>;

/// A given cloud and what goes with it, checked with the GIL held (a C-contiguous
/// array of the right dtype is taken as it is; any other is converted once).
struct GivenCloud {
  InArray<float> points;
  std::optional<InArray<std::uint8_t>> colours;
  std::optional<InArray<std::int32_t>> pixels;
  cv::Mat left;  ///< BGR, or empty
};

/// The loop's given cloud (and left image): the arrays' buffers read in
/// place, no copy (`in` keeps them alive for the run). Needs no GIL.
LoopGiven loop_given(const GivenCloud& in) {
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "points_W is n x 3 contiguous floats");
  static_assert(sizeof(Eigen::Matrix<std::uint8_t, 3, 1>) == 3, "rgb is n x 3 contiguous bytes");
  LoopGiven given;
  PointCloudView& cloud = given.borrowed_cloud.emplace();
  const auto n = static_cast<std::size_t>(in.points.shape(0));
  cloud.points_W = {reinterpret_cast<const Eigen::Vector3f*>(in.points.data()), n};
  if (in.colours) cloud.rgb = {reinterpret_cast<const Eigen::Matrix<std::uint8_t, 3, 1>*>(in.colours->data()), n};
  if (in.pixels) cloud.pixel = {in.pixels->data(), n};
  if (!in.left.empty()) given.frame = StereoFrame{in.left, cv::Mat(), cv::Mat(), cv::Mat()};
  return given;
}

/// The loop from a given world-frame cloud up to the plan (model, plan), as
/// `graspcell plan SCENE --cloud FILE` (with `left` and `pixels`: as run()
/// does after stereo); the GIL is released for the loop, which reads the
/// arrays in place.
Result plan_cloud(const InArray<float>& points, const std::optional<InArray<std::uint8_t>>& colours,
                  const std::optional<InArray<std::int32_t>>& pixels,
                  const std::optional<InArray<std::uint8_t>>& left, const std::variant<Scene, fs::path>& platform,
                  const std::vector<GripperArg>& grippers, const std::optional<WeightsArg>& weights,
                  const std::optional<ProtocolArg>& protocol, const std::optional<fs::path>& ranker) {
  check_rows(points, -1, 3, "points");
  if (colours) check_rows(*colours, points.shape(0), 3, "colours");
  if (pixels) check_rows(*pixels, points.shape(0), 0, "pixels");
  if (left && !pixels) throw InputError("plan_cloud", 0, "pixels", "a left image needs each point's pixel");
  const GivenCloud cloud{points, colours, pixels, left ? bgr_image(*left) : cv::Mat()};
  LoopRequest request;
  request.last = Stage::Plan;
  LoopResult result;
  std::vector<GripperSpec> specs;
  run_loop_interruptibly(request, [&] {
    const auto* scene = std::get_if<Scene>(&platform);
    LoopInputs inputs = loop_inputs(scene ? *scene : load_scene(std::get<fs::path>(platform)), grippers,
                                    weights, protocol);
    if (ranker) inputs.ranker = SuccessModel::load(*ranker);
    result = Loop().run(inputs, request, loop_given(cloud));
    specs = inputs.grippers;
  });
  return Result(std::move(result), std::move(specs), false);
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
      .def_readonly("pixels", &Result::pixels, "the cloud's left-image pixel per point, N int32 (v * W + u)")
      .def_property_readonly("model", &Result::model,
                             "the surface model: model.json's record (docs/outputs.md), made on first access")
      .def_property_readonly("plan", &Result::plan,
                             "the plan: grasps.json's record, every candidate with its criteria (docs/outputs.md), "
                             "made on first access")
      .def_readonly("best", &Result::best, "the best grasp: dict of id, gripper, X_WG (4 x 4, m), opening (m), score")
      .def_readonly("trials", &Result::trials, "the lift trials: dicts of success, failure, lift_height (m), ...");

  bind_views(m);

  m.def("run", &graspcell::run, py::arg("scene"), py::arg("last") = "execute",
        py::arg("grippers") = std::vector<GripperArg>{}, py::arg("weights") = py::none(),
        py::arg("protocol") = py::none(), py::arg("ranker") = py::none(),
        "Runs the loop on `scene` up to stage `last` (settle, render, stereo, model, plan, execute), as "
        "`graspcell run` does; grippers (Gripper views or files), weights (a Weights view or file) and protocol (a "
        "Protocol view or file) default to the scene's and the shipped ones; ranker, a success model file "
        "(calibrate's ranker_out), ranks as `--ranker` does. The GIL is released while it runs. "
        "Raises InputError on bad input.");

  m.def("plan_cloud", &graspcell::plan_cloud, py::arg("points"), py::kw_only(), py::arg("colours") = py::none(),
        py::arg("pixels") = py::none(), py::arg("left") = py::none(), py::arg("platform"),
        py::arg("grippers") = std::vector<GripperArg>{}, py::arg("weights") = py::none(),
        py::arg("protocol") = py::none(), py::arg("ranker") = py::none(),
        "Models and plans a point cloud, as `graspcell plan SCENE --cloud FILE`: points N x 3 (float32, else "
        "converted), world frame (platform top at z = 0), m; colours N x 3 uint8 RGB or None; with the left "
        "image (H x W x 3 uint8 RGB) and each point's pixel (N int32, v * W + u) the model re-draws silhouettes by "
        "colour as run() does, so run()'s cloud, pixels and left give run()'s plan. `platform`, a Scene or scene file, gives the platform, obstacles, model parameters, seed and default grippers; its objects are "
        "not used; ranker as in run(). Returns a Result with model, plan and best (the rest None: the cloud is the caller's). The GIL is released while it runs.");

  bind_batch(m);
}
