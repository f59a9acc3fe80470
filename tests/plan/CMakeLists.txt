graspcell_test(test_plan
  SOURCES test_collision.cpp test_criteria.cpp test_candidates.cpp test_plan.cpp test_pruning.cpp test_grippers.cpp
  LIBS graspcell_plan)
