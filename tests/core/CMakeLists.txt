graspcell_test(test_core SOURCES worker_pool_test.cpp LIBS graspcell_core)
graspcell_test(test_data_dir SOURCES data_dir_test.cpp LIBS graspcell_core)
graspcell_test(test_numbers SOURCES numbers_test.cpp LIBS graspcell_core)
