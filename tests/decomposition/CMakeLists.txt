# tools/decomposition's measures (built only where Bullet Extras' HACD is).
if(TARGET graspcell_hacd)
  graspcell_test(test_decomposition SOURCES coverage_test.cpp LIBS graspcell_hacd graspcell_shapes)
endif()
