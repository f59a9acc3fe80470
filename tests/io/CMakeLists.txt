graspcell_test(test_io SOURCES io_test.cpp LIBS graspcell_io)
