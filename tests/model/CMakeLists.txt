graspcell_test(test_model SOURCES test_model.cpp test_model_pipeline.cpp test_model_colour.cpp test_unseen.cpp
               LIBS graspcell_model graspcell_stereo graspcell_render graspcell_parsing graspcell_scenegen)
