"""Gripper, Weights and Protocol views, their loaders and run() taking them (docs/python.md)."""
from pathlib import Path

import pytest

import graspcell
from conftest import DEMO, SOURCE, without_timing

FLAT = SOURCE / "grippers" / "two_one_flat.yaml"
WEIGHTS = SOURCE / "scenes" / "config" / "weights.yaml"
PROTOCOL = SOURCE / "scenes" / "config" / "lift_protocol.yaml"


def test_load_gripper_reads_the_flat_gripper():
    g = graspcell.load_gripper(FLAT)
    assert (g.name, g.interface, g.source) == ("two_one_flat", "flat", FLAT)
    assert (g.finger_width, g.finger_thickness, g.finger_length, g.finger_spacing) == (0.02, 0.008, 0.07, 0.05)
    assert (g.opening_min, g.opening_max, g.finger_force, g.friction) == (0.0, 0.10, 20.0, 0.8)
    assert g.palm_size == (0.08, 0.14, 0.03)
    assert "m" in type(g).finger_width.__doc__


def test_load_weights_reads_weights_and_plan_section():
    w = graspcell.load_weights(WEIGHTS)
    assert w.source == WEIGHTS
    assert (w.weights.clearance, w.weights.friction_alignment) == (1.0, 0.0)
    assert (w.clearance_min, w.clearance_max, w.height_scale) == (0.003, 0.03, 0.3)
    assert (w.plan.pad_rays_across, w.plan.pad_rays_along, w.plan.exhaustive) == (5, 7, False)


def test_load_protocol_reads_lift_verdict_and_settle():
    p = graspcell.load_protocol(PROTOCOL)
    assert p.source == PROTOCOL
    assert (p.lift_height, p.hold_time, p.success_min_rise) == (0.10, 1.0, 0.05)
    assert p.verdict.max_trials >= p.verdict.min_trials >= 1
    assert p.settle.time_step > 0 and p.settle.max_time > 0
    assert (p.refine_attempts, p.refine_step_divisor, p.refine_solver_iterations) == (2, 2, 100)


def test_views_are_read_only():
    g = graspcell.load_gripper(FLAT)
    with pytest.raises(AttributeError):
        g.friction = 2.0
    with pytest.raises(AttributeError):
        graspcell.load_protocol(PROTOCOL).verdict.max_trials = 0


@pytest.mark.parametrize("loader, source, old, new, key", [
    (graspcell.load_gripper, FLAT, "friction: 0.8", "friction: -1", "friction"),
    (graspcell.load_weights, WEIGHTS, "clearance_min: 0.003", "clearence_min: 0.003", "clearence_min"),
    (graspcell.load_protocol, PROTOCOL, "lift_height: 0.10", "lift_height: fast", "lift_height"),
])
def test_bad_file_raises_input_error_naming_file_line_and_key(tmp_path, loader, source, old, new, key):
    text = source.read_text()
    assert old in text
    bad = tmp_path / source.name
    bad.write_text(text.replace(old, new))
    line = next(n for n, l in enumerate(bad.read_text().splitlines(), 1) if l.startswith(new))
    with pytest.raises(graspcell.InputError) as caught:
        loader(bad)
    assert (Path(caught.value.file), caught.value.line, caught.value.key) == (bad, line, key)


def test_run_takes_views_as_it_takes_files(result_plan):
    scene = graspcell.load_scene(DEMO)
    views = graspcell.run(scene, last="plan", grippers=[graspcell.load_gripper(FLAT)],
                          weights=graspcell.load_weights(WEIGHTS), protocol=graspcell.load_protocol(PROTOCOL))
    files = graspcell.run(scene, last="plan", grippers=[str(FLAT)], weights=WEIGHTS, protocol=str(PROTOCOL))
    assert without_timing(views.plan) == without_timing(files.plan) == without_timing(result_plan.plan)


def test_run_with_a_gripper_twice_raises_input_error():
    flat = graspcell.load_gripper(FLAT)
    with pytest.raises(graspcell.InputError) as caught:
        graspcell.run(graspcell.load_scene(DEMO), last="plan", grippers=[flat, FLAT])
    assert (Path(caught.value.file), caught.value.key) == (FLAT, "name")


def test_a_weights_view_of_another_file_changes_the_plan(tmp_path):
    strict = tmp_path / "strict.yaml"
    strict.write_text(WEIGHTS.read_text().replace("min_score: 0.0 ", "min_score: 0.99"))
    weights = graspcell.load_weights(strict)
    assert weights.min_score == 0.99
    planned = graspcell.run(graspcell.load_scene(DEMO), last="plan", weights=weights)
    assert planned.best is None and planned.plan["best"] is None
