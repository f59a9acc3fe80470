graspcell_test(test_plan
  SOURCES test_collision.cpp test_criteria.cpp test_candidates.cpp test_plan.cpp test_pruning.cpp test_grippers.cpp
          test_elimination.cpp test_real_scenes.cpp test_wrench.cpp
  LIBS graspcell_plan graspcell_render graspcell_stereo graspcell_model graspcell_loop graspcell_core graspcell_parsing)
