graspcell_test(test_scene SOURCES load_test.cpp mesh_test.cpp bad_input_test.cpp real_data_test.cpp generators_test.cpp generate_test.cpp
               convex_test.cpp
               LIBS graspcell_parsing graspcell_shapes graspcell_scenegen graspcell_io graspcell_physics)
graspcell_test(test_bag SOURCES bag_test.cpp LIBS graspcell_parsing graspcell_shapes)
