graspcell_test(test_rank SOURCES test_success_model.cpp LIBS graspcell_rank)
