graspcell_test(test_model SOURCES test_model.cpp test_model_pipeline.cpp
               LIBS graspcell_model graspcell_stereo graspcell_render)
