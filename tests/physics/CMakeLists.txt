graspcell_test(test_physics SOURCES test_physics.cpp LIBS graspcell_physics)
graspcell_test(test_bag_physics SOURCES bag_physics_test.cpp LIBS graspcell_physics)
graspcell_test(test_frozen SOURCES frozen_test.cpp LIBS graspcell_physics)
