graspcell_test(test_scene SOURCES load_test.cpp mesh_test.cpp bad_input_test.cpp real_data_test.cpp LIBS graspcell_scene)
