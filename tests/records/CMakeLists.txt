graspcell_test(test_records SOURCES records_test.cpp LIBS graspcell_records)
