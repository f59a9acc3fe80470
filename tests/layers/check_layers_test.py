#!/usr/bin/env python3
"""Tests of tools/check_layers on small temporary trees: a tree whose
includes point down passes; an upward include, a sideways include between
stages, a folder in no layer and a stage linking yaml-cpp each fail, naming
file:line and both layers.

Usage: check_layers_test.py PATH/TO/tools/check_layers
"""
import os
import subprocess
import sys
import tempfile
import unittest

CHECKER = None


def write(root, path, text):
    full = os.path.join(root, path)
    os.makedirs(os.path.dirname(full), exist_ok=True)
    with open(full, "w", encoding="utf-8") as f:
        f.write(text)


def run(root):
    done = subprocess.run([sys.executable, CHECKER, root], capture_output=True, text=True)
    return done.returncode, done.stdout


class CheckLayersTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.root = self.dir.name
        write(self.root, "src/core/errors.hpp", "#pragma once\n#include <string>\n")
        write(self.root, "src/scene/scene.hpp", '#pragma once\n#include "core/errors.hpp"\n')
        write(self.root, "src/plan/plan.hpp", '#pragma once\n#include "model/model.hpp"\n#include "scene/scene.hpp"\n')
        write(self.root, "src/model/model.hpp", '#pragma once\n#include "scene/scene.hpp"\n')
        write(self.root, "src/plan/CMakeLists.txt", "target_link_libraries(graspcell_plan PUBLIC graspcell_scene)\n")
        write(self.root, "src/cli/main.cpp", '#include "plan/plan.hpp"\n#include "local.hpp"\n')

    def tearDown(self):
        self.dir.cleanup()

    def expect_violation(self, *fragments):
        """The checker fails on the tree, its output holding every fragment."""
        code, out = run(self.root)
        self.assertEqual(code, 1, out)
        for fragment in fragments:
            self.assertIn(fragment, out)

    def test_includes_pointing_down_pass(self):
        code, out = run(self.root)
        self.assertEqual(code, 0, out)

    def test_upward_include_fails_naming_file_line_and_layers(self):
        write(self.root, "src/scene/scene.hpp", '#pragma once\n#include "core/errors.hpp"\n#include "plan/plan.hpp"\n')
        self.expect_violation(
            os.path.join("src", "scene", "scene.hpp") + ":3:",
            "scene (scene types, layer 1)",
            "plan (stages, layer 5)",
            "upward",
        )

    def test_sideways_include_between_stages_fails(self):
        write(self.root, "src/physics/physics.hpp", '#pragma once\n#include "plan/plan.hpp"\n')
        self.expect_violation(
            os.path.join("src", "physics", "physics.hpp") + ":2:",
            "sideways",
        )

    def test_allowed_sideways_include_passes(self):
        code, out = run(self.root)  # plan/plan.hpp includes model/model.hpp
        self.assertEqual(code, 0, out)

    def test_stage_including_parsing_fails(self):
        write(self.root, "src/render/render.cpp", '#include "parsing/load.hpp"\n')
        self.expect_violation(
            os.path.join("src", "render", "render.cpp") + ":1:",
            "parsing (parsing, layer 3)",
        )

    def test_folder_in_no_layer_fails(self):
        write(self.root, "src/gui/window.cpp", '#include "core/errors.hpp"\n')
        self.expect_violation(
            "gui",
        )

    def test_stage_linking_yaml_cpp_fails(self):
        write(self.root, "src/plan/CMakeLists.txt", "target_link_libraries(graspcell_plan PRIVATE yaml-cpp)\n")
        self.expect_violation(
            "plan links yaml-cpp",
        )

    def test_scene_types_linking_bullet_fails(self):
        write(self.root, "src/scene/CMakeLists.txt", "target_link_libraries(graspcell_scene PRIVATE PkgConfig::BULLET)\n")
        self.expect_violation(
            "scene links PkgConfig::BULLET",
        )

    def test_stage_including_assimp_fails(self):
        write(self.root, "src/render/render.cpp", "#include <assimp/Importer.hpp>\n")
        self.expect_violation(
            "<assimp/Importer.hpp>",
        )


if __name__ == "__main__":
    CHECKER = os.path.abspath(sys.argv.pop(1))
    unittest.main()
