graspcell_test(test_physics SOURCES test_physics.cpp LIBS graspcell_physics)
