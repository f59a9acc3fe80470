"""plan_cloud: the loop from a given point cloud up to the plan (docs/python.md)."""
import json
import subprocess

import numpy as np
import pytest

import graspcell
from conftest import DEMO, EXE, without_timing


@pytest.fixture(scope="module")
def cli_cloud_plan(cli_run, tmp_path_factory):
    """`graspcell plan DEMO --cloud cloud.ply` on the cloud `graspcell run` made."""
    out = tmp_path_factory.mktemp("cloud_plan")
    subprocess.run([EXE, "plan", str(DEMO), "--cloud", str(cli_run / "cloud.ply"), "--out", str(out)], check=True,
                   stdout=subprocess.DEVNULL)
    return json.loads((out / "grasps.json").read_text())


@pytest.fixture(scope="module")
def planned(result):
    return graspcell.plan_cloud(result.points, colours=result.colours, platform=DEMO)


def test_plan_cloud_equals_the_programs_plan_of_that_cloud(planned, cli_cloud_plan):
    assert without_timing(planned.plan) == without_timing(cli_cloud_plan)
    assert planned.best["id"] == cli_cloud_plan["best"]
    assert planned.model is not None
    assert planned.left is None and planned.points is None and planned.trials == []
    assert planned.plan is planned.plan and planned.model is planned.model, "made once, on first access"


def test_plan_cloud_with_pixels_and_left_image_equals_runs_plan(result_plan):
    # run() models its cloud with the left image (silhouettes by colour): given
    # the same cloud, pixels and image, plan_cloud plans the same, bit for bit.
    run = result_plan
    assert run.pixels.dtype == np.int32 and run.pixels.shape == (len(run.points),)
    same = graspcell.plan_cloud(run.points, colours=run.colours, pixels=run.pixels, left=run.left, platform=DEMO)
    assert without_timing(same.plan) == without_timing(run.plan)
    assert same.model == run.model and np.array_equal(same.best["X_WG"], run.best["X_WG"])
    assert same.best["id"] == run.best["id"] and same.best["score"] == run.best["score"]


def test_plan_cloud_takes_a_scene_and_other_dtypes(result, planned):
    as_float64 = graspcell.plan_cloud(result.points.astype(np.float64), colours=result.colours,
                                      platform=graspcell.load_scene(DEMO))
    assert without_timing(as_float64.plan) == without_timing(planned.plan)


def test_plan_cloud_rejects_a_cloud_of_the_wrong_shape(result):
    with pytest.raises(graspcell.InputError) as caught:
        graspcell.plan_cloud(result.points[:, :2], platform=DEMO)
    assert caught.value.key == "points"
    with pytest.raises(graspcell.InputError) as caught:
        graspcell.plan_cloud(result.points, colours=result.colours[:10], platform=DEMO)
    assert caught.value.key == "colours"
    with pytest.raises(graspcell.InputError) as caught:
        graspcell.plan_cloud(result.points, left=result.left, platform=DEMO)
    assert caught.value.key == "pixels"
