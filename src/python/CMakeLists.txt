# The Python module: build/python/graspcell*.so (PYTHONPATH=build/python),
# installed into P/lib/python3/dist-packages, where Debian's python3 looks.
# NO_EXTRAS: no link-time optimisation or stripping (the archives it links are not LTO objects).
pybind11_add_module(graspcell_python MODULE NO_EXTRAS module.cpp views.cpp batch.cpp)
set_target_properties(graspcell_python PROPERTIES OUTPUT_NAME graspcell
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_include_directories(graspcell_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(graspcell_python PRIVATE graspcell_calibrate graspcell_experiment graspcell_loop graspcell_parsing
                      graspcell_physics graspcell_records graspcell_io graspcell_core graspcell_version)
graspcell_warnings(graspcell_python)
# graspcell's archives bound inside the module: direct calls, not through the PLT, and
# none of their symbols exported (only PyInit_graspcell is).
target_link_options(graspcell_python PRIVATE -Wl,--exclude-libs,ALL)
install(TARGETS graspcell_python LIBRARY DESTINATION lib/python3/dist-packages)
