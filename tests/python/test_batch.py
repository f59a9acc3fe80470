"""execute, experiment and calibrate against the program's verbs (docs/python.md)."""
import json
import os
import signal
import subprocess
import threading
import time

import pytest

import graspcell
from conftest import DEMO, EXE, SOURCE, runs_without_the_gil


def read_rows(path):
    return [json.loads(line) for line in path.read_text().splitlines()]


def cli(*args):
    subprocess.run([EXE, *map(str, args)], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def test_execute_a_grasps_file_gives_the_programs_rows(cli_run, tmp_path):
    grasps = cli_run / "grasps.json"
    cli("execute", DEMO, "--grasps", grasps, "--top", 2, "--no-timing", "--out", tmp_path)
    rows = graspcell.execute(graspcell.load_scene(DEMO), grasps, top=2)
    assert rows == read_rows(tmp_path / "trials.jsonl")
    assert len(rows) == 2 and rows[0]["candidate"] == json.loads(grasps.read_text())["best"]


def test_execute_a_list_of_grasp_dicts_runs_them_in_order(result, cli_run, tmp_path):
    candidates = {c["id"]: c for c in result.plan["candidates"]}
    second = sorted((c for c in candidates.values() if c["eliminated"] is None), key=lambda c: -c["score"])[1]
    rows = graspcell.execute(graspcell.load_scene(DEMO), [second, result.best])
    cli("execute", DEMO, "--grasps", cli_run / "grasps.json", "--top", 2, "--no-timing", "--out", tmp_path)
    program = read_rows(tmp_path / "trials.jsonl")
    assert [r["candidate"] for r in rows] == [second["id"], result.best["id"]]
    assert rows[1]["success"] == result.trials[0]["success"]
    assert {k: v for k, v in rows[0].items() if k != "index"} == {k: v for k, v in program[1].items() if k != "index"}


def test_execute_rejects_a_grasp_of_a_gripper_not_loaded(result):
    with pytest.raises(graspcell.InputError) as caught:
        graspcell.execute(graspcell.load_scene(DEMO), [dict(result.best, gripper="two_one_padded")])
    assert caught.value.key == "gripper"


TINY = """name: tiny
seed: 11
scenes: [{demo}]
generated:
  count: 2
  objects: [1, 1]
  kinds: [box, cylinder]
grippers: [{gripper}]
execute: {{top: 1, sample: 1}}
"""


@pytest.fixture(scope="module")
def experiment(tmp_path_factory):
    """A 3-scene experiment run from Python and by the program, without timing fields."""
    tmp = tmp_path_factory.mktemp("experiment")
    spec = tmp / "tiny.yaml"
    spec.write_text(TINY.format(demo=DEMO, gripper=SOURCE / "grippers" / "two_one_flat.yaml"))
    ran = graspcell.experiment(spec, tmp / "python", jobs=2, timing=False)
    cli("experiment", spec, "--out", tmp / "cli", "--jobs", 2, "--no-timing")
    return tmp, ran


def test_experiment_rows_equal_the_programs(experiment):
    tmp, ran = experiment
    assert ran["status"] == 0 and ran["out"] == tmp / "python"
    program = read_rows(tmp / "cli" / "results.jsonl")
    key = lambda row: json.dumps(row, sort_keys=True)
    assert sorted(ran["rows"], key=key) == sorted(program, key=key)
    assert ran["rows"] == read_rows(tmp / "python" / "results.jsonl")
    assert {r["scene"] for r in ran["rows"]} == {"demo", "gen-000000", "gen-000001"}
    assert sum(1 for r in ran["rows"] if "selection" in r) == 6  # a top and a sampled candidate per scene


def test_calibration_from_python_equals_the_programs(experiment):
    tmp, ran = experiment
    results = tmp / "python" / "results.jsonl"
    fitted = graspcell.calibrate([results], out=tmp / "py_cal" / "weights.yaml", folds=3, bootstrap=20)
    cli("calibrate", results, "--out", tmp / "cli_cal" / "weights.yaml", "--folds", 3, "--bootstrap", 20)
    assert fitted["weights"].read_text() == (tmp / "cli_cal" / "weights.yaml").read_text()
    assert fitted["calibration"] == json.loads((tmp / "cli_cal" / "calibration.json").read_text())
    assert "top-1 calibrated" in fitted["log"]
    assert graspcell.load_weights(fitted["weights"]).weights.clearance >= 0


def test_a_ranker_from_python_ranks_as_the_program_does(experiment, tmp_path):
    tmp, _ = experiment
    # The tiny run's chosen grasps all lift: fail one candidate by hand, so there is something to learn.
    rows = read_rows(tmp / "python" / "results.jsonl")
    failed = next(r for r in rows if r.get("type") == "trial" and r.get("lift") and r["eliminated"] is None)
    failed["lift"].update(success=False, failure="missed")
    failed["verdict"] = None  # its expected success is then the single trial's: 0
    results = tmp_path / "results.jsonl"
    results.write_text("".join(json.dumps(r) + "\n" for r in rows))
    model = tmp_path / "ranker.yaml"
    fitted = graspcell.calibrate([results], out=tmp_path / "weights.yaml", folds=3, bootstrap=20, ranker_out=model)
    assert fitted["calibration"]["ranker"]["model"] in ("logistic", "forest")
    ranked = graspcell.run(graspcell.load_scene(DEMO), last="plan", ranker=model)
    cli("plan", DEMO, "--ranker", model, "--out", tmp_path / "plan")
    program = json.loads((tmp_path / "plan" / "grasps.json").read_text())
    assert ranked.best["id"] == program["best"]
    scores = {c["id"]: c["score"] for c in program["candidates"]}
    assert all(c["score"] == scores[c["id"]] for c in ranked.plan["candidates"])
    with pytest.raises(graspcell.InputError) as caught:
        graspcell.run(graspcell.load_scene(DEMO), last="plan", ranker=tmp_path / "weights.yaml")
    assert caught.value.file == str(tmp_path / "weights.yaml")


def test_experiment_releases_the_gil(experiment):
    tmp, _ = experiment
    ran_meanwhile, ran = runs_without_the_gil(
        lambda: graspcell.experiment(tmp / "tiny.yaml", tmp / "python", resume=True, timing=False))
    assert ran_meanwhile and ran["status"] == 0


def test_plan_cloud_and_execute_release_the_gil(result):
    scene = graspcell.load_scene(DEMO)
    ran_meanwhile, planned = runs_without_the_gil(
        lambda: graspcell.plan_cloud(result.points, colours=result.colours, platform=scene))
    assert ran_meanwhile and planned.best is not None
    ran_meanwhile, rows = runs_without_the_gil(lambda: graspcell.execute(scene, [result.best]))
    assert ran_meanwhile and rows[0]["candidate"] == result.best["id"]


def interrupt_when(condition):
    """A thread that sends this process SIGINT (Ctrl-C) once condition() holds."""
    def watch():
        while not condition():
            time.sleep(0.01)
        os.kill(os.getpid(), signal.SIGINT)
    watcher = threading.Thread(target=watch, daemon=True)
    watcher.start()
    return watcher


def test_ctrl_c_stops_an_experiment_keeping_finished_scenes_and_resume_finishes_it(experiment, tmp_path):
    tmp, _ = experiment
    out = tmp_path / "interrupted"
    results = out / "results.jsonl"
    watcher = interrupt_when(lambda: results.exists() and results.read_text().count("\n") > 0)
    with pytest.raises(KeyboardInterrupt):
        graspcell.experiment(tmp / "tiny.yaml", out, jobs=1, timing=False)
    watcher.join()
    kept = {r["scene"] for r in read_rows(results)}
    assert kept and kept < {"demo", "gen-000000", "gen-000001"}, "the scene under way finishes, the rest waits"
    resumed = graspcell.experiment(tmp / "tiny.yaml", out, jobs=1, timing=False, resume=True)
    assert resumed["status"] == 0
    key = lambda row: json.dumps(row, sort_keys=True)
    assert sorted(resumed["rows"], key=key) == sorted(read_rows(tmp / "cli" / "results.jsonl"), key=key)


def test_ctrl_c_stops_a_run_at_its_next_stage():
    started = time.monotonic()
    watcher = interrupt_when(lambda: time.monotonic() - started > 0.2)
    with pytest.raises(KeyboardInterrupt):
        graspcell.run(graspcell.load_scene(DEMO))  # settle, render, stereo, model, plan and trials: seconds
    watcher.join()
