#!/usr/bin/env python3
"""Plan and lift, notebook style: graspcell from Python, one cell after another
(docs/python.md). Standard library and numpy only.

    PYTHONPATH=build/python python3 tools/examples/plan_and_lift.py [SCENE] [--top K]

SCENE defaults to scenes/demo.yaml of the repository. Prints what each cell
found; exits 0 when the best grasp held in its lift trial.
"""
import argparse
import sys
from pathlib import Path

import numpy as np

import graspcell

# %% The scene and the inputs each stage reads, as read-only views.
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("scene", nargs="?", default=Path(__file__).resolve().parents[2] / "scenes" / "demo.yaml")
parser.add_argument("--top", type=int, default=3, help="grasps to lift-test, best first")
args = parser.parse_args()

scene = graspcell.load_scene(args.scene)
gripper = graspcell.load_gripper(scene.grippers[0])
print(f"graspcell {graspcell.__version__}: scene {scene.name} ({', '.join(scene.objects)}), "
      f"gripper {gripper.name} opening {gripper.opening_min:.3f}..{gripper.opening_max:.3f} m")

# %% Sense: settle, render, stereo and the cloud, as numpy arrays.
sensed = graspcell.run(scene, last="stereo")
valid = np.isfinite(sensed.disparity) & (sensed.disparity > 0)
print(f"sensed {sensed.points.shape[0]} points from {valid.mean():.0%} of the pixels; "
      f"cloud top at z = {sensed.points[:, 2].max():.3f} m")

# %% Plan on the cloud as another camera would give it (points and colours;
# with run()'s pixels and left image too, plan_cloud plans exactly as run()):
# every candidate with its criteria, in plain dicts.
planned = graspcell.plan_cloud(sensed.points, colours=sensed.colours, platform=scene, grippers=[gripper])
candidates = planned.plan["candidates"]
accepted = [c for c in candidates if c["eliminated"] is None]
scores = np.array([c["score"] for c in accepted])
print(f"planned {len(candidates)} candidates, {len(accepted)} accepted, "
      f"scores {scores.min():.3f}..{scores.max():.3f} (median {np.median(scores):.3f})")
if planned.best is None:
    print("no grasp")
    sys.exit(1)

# %% Lift-test the best few in Bullet, best first.
ranked = sorted(accepted, key=lambda c: (-c["score"], c["id"]))[: args.top]
trials = graspcell.execute(scene, ranked, grippers=[gripper])
for candidate, trial in zip(ranked, trials):
    held = "lifted" if trial["success"] else f"dropped ({trial['failure']})"
    print(f"grasp {candidate['id']:4d} score {candidate['score']:.3f}: {held}, rose {trial['lift_height'] * 1000:.1f} mm")

best = trials[0]
print(f"best grasp {planned.best['id']} {'held' if best['success'] else 'did not hold'}")
sys.exit(0 if best["success"] else 1)
