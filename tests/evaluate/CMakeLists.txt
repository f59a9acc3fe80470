graspcell_test(test_sensing_report SOURCES sensing_report_test.cpp
               LIBS graspcell_evaluate graspcell_render graspcell_stereo graspcell_parsing)
