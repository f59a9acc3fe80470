"""The Python module against the command line on the demo scene (docs/python.md)."""
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import graspcell
from conftest import DEMO, EXE, runs_without_the_gil, without_timing


def read_pfm(path):
    """A little-endian 1-channel PFM as written by graspcell (rows bottom to top)."""
    data = Path(path).read_bytes()
    header = data.split(b"\n", 3)
    assert header[0] == b"Pf" and float(header[2]) < 0
    width, height = (int(v) for v in header[1].split())
    return np.frombuffer(header[3], dtype="<f4").reshape(height, width)[::-1]


def test_version_is_the_programs():
    said = subprocess.run([EXE, "--version"], check=True, capture_output=True, text=True).stdout.strip()
    assert graspcell.__version__ == os.environ["GRASPCELL_VERSION"]
    assert said == f"graspcell {graspcell.__version__} (git {graspcell.__git_revision__})"


def test_load_scene_reads_the_demo():
    scene = graspcell.load_scene(str(DEMO))
    assert scene.name == "demo"
    assert scene.seed == 1
    assert scene.objects == ["box", "cylinder"]
    assert scene.source == DEMO
    assert [Path(g).name for g in scene.grippers] == ["two_one_flat.yaml"]
    assert Path(scene.grippers[0]).is_absolute()


def test_bad_scene_raises_input_error_naming_file_line_and_key(tmp_path):
    text = DEMO.read_text().replace("seed: 1\n", "seed: 1\nsede: 2\n")
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    line = text.splitlines().index("sede: 2") + 1
    with pytest.raises(graspcell.InputError) as caught:
        graspcell.load_scene(bad)
    error = caught.value
    assert isinstance(error, ValueError)
    assert (Path(error.file), error.line, error.key) == (bad, line, "sede")
    assert str(bad) in str(error)


def test_missing_weights_file_raises_input_error(tmp_path):
    with pytest.raises(graspcell.InputError) as caught:
        graspcell.run(graspcell.load_scene(DEMO), last="plan", weights=tmp_path / "none.yaml")
    assert Path(caught.value.file) == tmp_path / "none.yaml"


def test_unknown_stage_is_a_value_error():
    with pytest.raises(ValueError, match="no stage 'lift'"):
        graspcell.run(graspcell.load_scene(DEMO), last="lift")


def test_images_depth_and_disparity_are_numpy_arrays(result):
    assert result.left.dtype == np.uint8 and result.left.shape == (480, 640, 3)
    assert result.right.dtype == np.uint8 and result.right.shape == (480, 640, 3)
    assert result.depth.dtype == np.float32 and result.depth.shape == (480, 640)
    assert result.disparity.dtype == np.float32 and result.disparity.shape == (480, 640)
    assert not np.array_equal(result.left, result.right)


def test_images_are_rgb(result):
    # The box (colour [0.8, 0.45, 0.2]) is seen near pixel (u, v) = (234, 197),
    # the cylinder ([0.25, 0.5, 0.8]) near (410, 285) (demo.yaml's rig: f = 600 px,
    # 0.75 m above the platform; u = 320 + f x / z, v = 240 - f y / z).
    box = result.left[195:200, 232:237].reshape(-1, 3).mean(axis=0)
    cylinder = result.left[283:288, 408:413].reshape(-1, 3).mean(axis=0)
    assert box[0] > box[2] and cylinder[2] > cylinder[0]


def test_depth_and_disparity_equal_the_programs(result, cli_run):
    assert np.array_equal(result.depth, read_pfm(cli_run / "depth_gt.pfm"))
    assert np.array_equal(result.disparity, read_pfm(cli_run / "disparity.pfm"), equal_nan=True)


def read_ply(path):
    """graspcell's binary PLY cloud (x, y, z float32, red, green, blue uint8)."""
    data = Path(path).read_bytes()
    header, body = data.split(b"end_header\n", 1)
    assert b"format binary_little_endian 1.0" in header and b"property uchar red" in header
    return np.frombuffer(body, dtype=[("p", "<f4", 3), ("c", "u1", 3)])


def test_cloud_equals_the_programs(result, cli_run):
    cloud = read_ply(cli_run / "cloud.ply")
    assert result.points.dtype == np.float32 and result.points.shape == (len(cloud), 3)
    assert result.colours.dtype == np.uint8 and result.colours.shape == (len(cloud), 3)
    assert np.array_equal(result.points, cloud["p"]) and np.array_equal(result.colours, cloud["c"])


def test_best_grasp_and_trial_equal_the_programs(result, cli_run):
    grasps = json.loads((cli_run / "grasps.json").read_text())
    trial = json.loads((cli_run / "trial.json").read_text())
    best = grasps["candidates"][grasps["best"]]
    assert result.best["id"] == grasps["best"] == best["id"]
    assert result.best["gripper"] == "two_one_flat"
    assert result.best["score"] == best["score"]
    assert result.best["X_WG"].shape == (4, 4)
    assert len(result.trials) == 1
    lift = result.trials[0]
    assert lift["selection"] == "best"
    assert lift["success"] is trial["success"] is True
    assert lift["failure"] is None
    assert lift["lift_height"] == trial["lift_height"]
    assert lift["p_success"] == trial["verdict"]["p_success"]


def test_model_and_plan_records_equal_the_programs(result, cli_run):
    grasps = json.loads((cli_run / "grasps.json").read_text())
    assert result.model == json.loads((cli_run / "model.json").read_text())
    assert without_timing(result.plan) == without_timing(grasps)
    assert set(result.plan["candidates"][0]["criteria"]) >= {"height", "centroid_distance", "collision"}


def test_run_up_to_render_stops_there():
    early = graspcell.run(graspcell.load_scene(DEMO), last="render")
    assert early.left.shape == (480, 640, 3)
    assert early.disparity is None and early.points is None and early.model is None
    assert early.plan is None and early.best is None and early.trials == []


def test_the_gil_is_released_while_the_loop_runs():
    scene = graspcell.load_scene(DEMO)
    ran_meanwhile, early = runs_without_the_gil(lambda: graspcell.run(scene, last="render"))
    assert ran_meanwhile
    assert early.left.shape == (480, 640, 3)
