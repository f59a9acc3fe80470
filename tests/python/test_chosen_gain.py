"""tools/chosen_gain on hand-made results files (docs/calibration.md, "Measured")."""
import json
import re
import subprocess
import sys

from conftest import SOURCE

TOOL = SOURCE / "tools" / "chosen_gain"


def trial(scene, key, rank, p=None, lifted=None, failures=None, trials=4, eliminated=None, score=0.5):
    verdict = None if p is None else {"p_success": p, "trials": trials, "failures": failures or {}}
    lift = {"success": bool(lifted) if lifted is not None else p >= 0.5, "failure": None if lifted else "missed"}
    return {"type": "trial", "scene": scene, "key": f"{scene}/{key}", "rank": rank, "score": score,
            "eliminated": eliminated, "verdict": verdict, "lift": lift}


def write(path, rows):
    path.write_text("".join(json.dumps(r) + "\n" for r in rows))
    return path


def run(*args):
    return subprocess.run([sys.executable, str(TOOL), *map(str, args)], capture_output=True, text=True)


def test_chosen_gain_pairs_the_chosen_grasps_by_scene(tmp_path):
    scene = lambda name: {"type": "scene", "scene": name}
    a = write(tmp_path / "a.jsonl", [
        scene("s1"), trial("s1", 1, 1, p=0.5, failures={"collision during approach": 2}), trial("s1", 2, 2, p=1.0),
        scene("s2"), trial("s2", 1, 1, lifted=True), scene("only_a")])
    b = write(tmp_path / "b.jsonl", [
        scene("s1"), trial("s1", 2, 1, p=1.0),
        scene("s2"), trial("s2", 3, 1, p=0.0, failures={"missed": 4}), trial("s2", 4, None, p=1.0, eliminated="collision")])
    said = run(a, b, "--bootstrap", 200)
    assert said.returncode == 0, said.stderr
    out = said.stdout
    assert out.startswith("2 scenes in both runs")
    # A: (0.5 + 1) / 2; B: (1 + 0) / 2; oracle: the best accepted in either run, 1 in both scenes.
    assert re.search(r"A's chosen: 75\.0 %", out) and re.search(r"B's chosen: 50\.0 %", out)
    assert re.search(r"oracle \(best executed, either run\): 100\.0 %", out)
    assert "B - A paired by scene: -25.0 points" in out and "(1 scenes better, 1 worse)" in out
    assert "A: 0.750 of the oracle" in out and "collision during approach 25.0 %" in out
    assert "B: 0.500 of the oracle" in out and "missed 50.0 %" in out


def test_chosen_gain_names_the_file_and_line_of_a_bad_row(tmp_path):
    good = write(tmp_path / "good.jsonl", [{"type": "scene", "scene": "s1"}])
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"type": "scene", "scene": "s1"}\n{not json\n')
    said = run(good, bad)
    assert said.returncode == 2 and f"{bad}:2:" in said.stderr
