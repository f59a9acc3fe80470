"""README.md's "Use it from Python" code and tools/examples/ run end to end (docs/python.md)."""
import json
import os
import re
import subprocess
import sys

from conftest import SOURCE


def readme_block(section, lang):
    """The first ```LANG block of README.md's "## SECTION" (as tests/install_test.sh reads it)."""
    lines, in_section, block = (SOURCE / "README.md").read_text().splitlines(), False, None
    for line in lines:
        if line.startswith("## "):
            in_section = line == "## " + section
        elif in_section and block is None and line == "```" + lang:
            block = []
        elif block is not None:
            if line == "```":
                return "\n".join(block) + "\n"
            block.append(line)
    raise AssertionError(f"README.md has no ```{lang} block under '## {section}'")


def run_python(args, **kwargs):
    return subprocess.run([sys.executable, *args], check=True, capture_output=True, text=True, env=os.environ,
                          **kwargs).stdout


def test_readme_python_block_runs_verbatim(cli_run, tmp_path):
    script = tmp_path / "readme.py"
    script.write_text(readme_block("Use it from Python", "python"))
    said = run_python([str(script)], cwd=SOURCE).splitlines()
    best = json.loads((cli_run / "grasps.json").read_text())["best"]
    assert said[0].startswith(os.environ["GRASPCELL_VERSION"] + " (480, 640, 3) uint8 float32 float32")
    assert re.fullmatch(rf"best grasp {best} \(two_one_flat\) at \[.*\] m, score 0\.\d{{6}}", said[1])
    assert said[2] == "lifted"
    assert re.fullmatch(r"plan_cloud: best grasp \d+ of \d+, lifted", said[3])


def test_plan_and_lift_example_runs_end_to_end():
    said = run_python([str(SOURCE / "tools" / "examples" / "plan_and_lift.py"), "--top", "2"]).splitlines()
    assert said[0].startswith("graspcell ") and "scene demo (box, cylinder)" in said[0]
    assert re.fullmatch(r"sensed \d+ points from \d+% of the pixels; cloud top at z = 0\.0\d\d m", said[1])
    planned = re.fullmatch(r"planned (\d+) candidates, (\d+) accepted, scores .*", said[2])
    assert planned and 0 < int(planned[2]) <= int(planned[1])
    assert len(said) == 6 and all(re.match(r"grasp +\d+ score 0\.\d{3}: (lifted|dropped)", l) for l in said[3:5])
    assert said[5].startswith("best grasp ") and said[5].endswith(" held")
