graspcell_test(test_plan
  SOURCES test_collision.cpp test_criteria.cpp test_candidates.cpp test_plan.cpp
  LIBS graspcell_plan)
