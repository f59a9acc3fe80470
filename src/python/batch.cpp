/// The module's batch front ends (docs/python.md): lift trials of given
/// grasps (`graspcell execute --grasps`), an experiment file (`graspcell
/// experiment`) and the weights' calibration (`graspcell calibrate`).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <stdlib.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "calibrate/files.hpp"
#include "core/data_dir.hpp"
#include "core/errors.hpp"
#include "experiment/experiment.hpp"
#include "io/io.hpp"
#include "loop/given_grasps.hpp"
#include "python/module.hpp"
#include "records/json.hpp"

namespace py = pybind11;

namespace graspcell {
namespace {

namespace fs = std::filesystem;

/// X_WG of a grasp dict: its "X_WG" (4 x 4, as run()'s best) or its "pose"
/// (grasps.json's {position, orientation [x, y, z, w]}).
Eigen::Isometry3d grasp_pose(const py::dict& d, const std::string& key) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (d.contains("X_WG")) {
    const auto m = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(d["X_WG"]);
    if (!m || m.ndim() != 2 || m.shape(0) != 4 || m.shape(1) != 4)
      throw InputError("grasps", 0, key + ".X_WG", "expected a 4 x 4 matrix");
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) X.matrix()(r, c) = m.at(r, c);
    return X;
  }
  if (!d.contains("pose")) throw InputError("grasps", 0, key + ".pose", "missing (or X_WG)");
  const py::dict pose = d["pose"].cast<py::dict>();
  const auto p = pose["position"].cast<std::vector<double>>();
  const auto q = pose["orientation"].cast<std::vector<double>>();
  if (p.size() != 3 || q.size() != 4) throw InputError("grasps", 0, key + ".pose", "expected {position, orientation}");
  const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  if (quat.norm() < 1e-9) throw InputError("grasps", 0, key + ".pose.orientation", "zero quaternion");
  X.linear() = quat.normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return X;
}

/// Grasp dicts (run()'s best, or grasps.json candidates: gripper, opening,
/// X_WG or pose, id if any) as trial requests, in list order.
std::vector<TrialRequest> given_grasps(const py::list& grasps, const std::vector<GripperSpec>& grippers) {
  std::vector<TrialRequest> trials;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const std::string key = "grasps[" + std::to_string(i) + "]";
    const py::dict d = grasps[i].cast<py::dict>();
    if (!d.contains("gripper") || !d.contains("opening"))
      throw InputError("grasps", 0, key, "a grasp needs gripper and opening");
    TrialRequest t;
    t.selection = "given";
    t.grasp.gripper = d["gripper"].cast<std::string>();
    t.grasp.opening = d["opening"].cast<double>();
    t.grasp.X_WG = grasp_pose(d, key);
    if (d.contains("id") && !d["id"].is_none()) t.candidate = d["id"].cast<int>();
    const GripperSpec& g = gripper_named(grippers, t.grasp.gripper, "grasps");
    if (t.grasp.opening < g.opening_min - 1e-9 || t.grasp.opening > g.opening_max + 1e-9)
      throw InputError("grasps", 0, key + ".opening", "outside gripper " + g.name + "'s opening range");
    trials.push_back(std::move(t));
  }
  return trials;
}

/// Lift trials of given grasps on the settled scene, as `graspcell execute
/// SCENE --grasps FILE`: the trials.jsonl rows.
py::list execute(const Scene& scene, const std::variant<fs::path, py::list>& grasps,
                 const std::vector<GripperArg>& grippers, const std::optional<ProtocolArg>& protocol,
                 std::optional<int> top, int jobs, bool timing) {
  if (jobs < 1) throw py::value_error("jobs must be >= 1");
  // Reading the grasps needs the GIL (a list of dicts); the trials do not.
  const LoopInputs inputs = loop_inputs(scene, grippers, std::nullopt, protocol);
  LoopGiven given;
  if (const auto* file = std::get_if<fs::path>(&grasps))
    given.grasps = read_given_grasps(*file, inputs.grippers, top);
  else
    given.grasps = given_grasps(std::get<py::list>(grasps), inputs.grippers);
  LoopRequest request;
  request.trial_jobs = jobs;
  LoopResult result;
  run_loop_interruptibly(request, [&] { result = Loop().run(inputs, request, std::move(given)); });
  py::list rows;
  for (std::size_t i = 0; i < result.trials.size(); ++i)
    rows.append(from_json(to_json(trial_row(static_cast<int>(i), result.trials[i], timing))));
  return rows;
}

/// `graspcell experiment PATH --out OUT`: its status, directory, rows and log.
py::dict experiment(const fs::path& path, const fs::path& out, int jobs, bool timing, bool resume,
                    std::pair<int, int> shard, const std::optional<fs::path>& mesh_dir,
                    const std::optional<fs::path>& protocol) {
  if (jobs < 1) throw py::value_error("jobs must be >= 1");
  if (shard.second < 1 || shard.first < 0 || shard.first >= shard.second)
    throw py::value_error("shard must be (i, N) with 0 <= i < N");
  ExperimentRequest request;
  request.experiment = path;
  request.out = out;
  request.jobs = jobs;
  request.timing = timing;
  request.resume = resume;
  std::tie(request.shard_index, request.shard_count) = shard;
  request.mesh_dir = mesh_dir;
  request.protocol = protocol;
  request.progress_tty = 0;
  std::atomic<int> stop_signal{0};
  request.stop_signal = &stop_signal;
  std::ostringstream said, log;
  int status = 0;
  std::vector<nlohmann::json> rows;
  // Ctrl-C: the scenes under way finish and are kept (resume=True runs the rest).
  run_interruptibly(
      [&] {
        // As the program: each scene runs single-threaded, `jobs` is the parallelism
        // (llvmpipe reads it when its first context is made; a user's value is kept).
        setenv("LP_NUM_THREADS", "1", 0);
        status = run_experiment(request, said, log);
        for (const StoredRow& r : read_result_rows(out / "results.jsonl", log)) rows.push_back(r.row);
      },
      nullptr, &stop_signal);
  py::dict d;
  d["status"] = status;
  d["out"] = out;
  d["rows"] = from_json(nlohmann::json(rows));
  d["log"] = log.str() + said.str();
  return d;
}

/// `graspcell calibrate RESULTS... --out OUT`: the fitted weights file, its report and the log.
py::dict calibrate(const std::vector<fs::path>& results, const fs::path& out, const std::optional<fs::path>& weights,
                   int folds, std::uint64_t seed, int bootstrap, const std::vector<std::string>& criteria,
                   const std::optional<fs::path>& ranker_out) {
  if (folds < 2 || bootstrap < 1) throw py::value_error("folds must be >= 2 and bootstrap >= 1");
  CalibrateRequest request;
  request.results = results;
  request.out = out;
  request.weights = weights.value_or(data_dir() / "scenes/config/weights.yaml");
  request.folds = folds;
  request.seed = seed;
  request.bootstrap = bootstrap;
  request.criteria = criteria;
  request.ranker_out = ranker_out;
  std::ostringstream log;
  nlohmann::json report;
  {
    py::gil_scoped_release unlocked;
    run_calibrate(request, log);
    const fs::path dir = out.parent_path().empty() ? fs::path(".") : out.parent_path();
    report = read_json(dir / "calibration.json");
  }
  py::dict d;
  d["weights"] = out;
  d["calibration"] = from_json(report);
  d["log"] = log.str();
  return d;
}

}  // namespace

void bind_batch(py::module_& m) {
  m.def("execute", &execute, py::arg("scene"), py::arg("grasps"), py::kw_only(),
        py::arg("grippers") = std::vector<GripperArg>{}, py::arg("protocol") = py::none(), py::arg("top") = py::none(),
        py::arg("jobs") = 1, py::arg("timing") = false,
        "Lift trials of given grasps on the settled scene, as `graspcell execute SCENE --grasps FILE`: `grasps` a "
        "grasps.json or grasp CSV path (grasps.json: its non-eliminated candidates, best first; `top`: the first K), "
        "or a list of grasp dicts run in list order (run()'s best, or grasps.json candidates: gripper, opening in m, "
        "X_WG 4 x 4 in m or pose {position m, orientation [x, y, z, w]}, id). Returns trials.jsonl's rows (dicts; "
        "wall_ms only with timing). The GIL is released while the trials run.");
  m.def("experiment", &experiment, py::arg("path"), py::arg("out"), py::kw_only(), py::arg("jobs") = 1,
        py::arg("timing") = true, py::arg("resume") = false, py::arg("shard") = std::make_pair(0, 1),
        py::arg("mesh_dir") = py::none(), py::arg("protocol") = py::none(),
        "Runs an experiment file into `out`, as `graspcell experiment PATH --out OUT` (timing=False: --no-timing; "
        "shard=(i, N): --shard i/N). Returns a dict: status (0 done, 1 a scene failed), out, rows (results.jsonl's "
        "rows) and log (the progress lines). The GIL is released while it runs.");
  m.def("calibrate", &calibrate, py::arg("results"), py::kw_only(), py::arg("out"), py::arg("weights") = py::none(),
        py::arg("folds") = 5, py::arg("seed") = 1, py::arg("bootstrap") = 1000,
        py::arg("criteria") = std::vector<std::string>{}, py::arg("ranker_out") = py::none(),
        "Fits the criteria weights to experiments' results.jsonl files, as `graspcell calibrate RESULTS... --out "
        "OUT`: writes the weights file `out` and calibration.json beside it (and with ranker_out the success model, "
        "as --ranker-out). Returns a dict: weights (the file), calibration (calibration.json's record) and log. The "
        "GIL is released while it runs.");
}

}  // namespace graspcell
