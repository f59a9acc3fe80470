# One Google Benchmark executable per stage: bench_<stage>.cpp.
foreach(stage render stereo model plan physics)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_${stage}.cpp)
    add_executable(bench_${stage} bench_${stage}.cpp)
    target_link_libraries(bench_${stage} PRIVATE graspcell_${stage} benchmark::benchmark)
    target_compile_definitions(bench_${stage} PRIVATE GRASPCELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    graspcell_warnings(bench_${stage})
  endif()
endforeach()

# BM_Sense (render + stereo + model) beside the raw SGBM call in one process.
target_link_libraries(bench_stereo PRIVATE graspcell_render graspcell_model graspcell_parsing graspcell_scenegen)

# bench_model's synthetic clouds (tests/model/synthetic_cloud.hpp) use the stereo types.
target_link_libraries(bench_model PRIVATE graspcell_stereo)

# bench_plan builds its real five-object model through the loop (render + stereo + model).
target_link_libraries(bench_plan PRIVATE graspcell_loop graspcell_render graspcell_stereo graspcell_model graspcell_core graspcell_parsing)

# Scenes and meshes loaded from their files.
target_link_libraries(bench_physics PRIVATE graspcell_parsing graspcell_shapes)
target_link_libraries(bench_render PRIVATE graspcell_parsing)

# Default SGBM vs the refined matcher on the Middlebury pairs (GRASPCELL_REAL_DATA).
add_executable(bench_middlebury bench_middlebury.cpp)
target_link_libraries(bench_middlebury PRIVATE graspcell_stereo graspcell_middlebury graspcell_io opencv_imgproc benchmark::benchmark)
target_compile_definitions(bench_middlebury PRIVATE GRASPCELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
graspcell_warnings(bench_middlebury)

# BM_TrialsOnThreads runs the product's trial runner (loop's run_trials).
target_link_libraries(bench_physics PRIVATE graspcell_loop)
# BM_Sense runs the loop's sensing stages.
target_link_libraries(bench_stereo PRIVATE graspcell_loop)

# BM_DecomposeHacd: Bullet Extras' HACD beside decompose_mesh, where it is installed.
if(TARGET graspcell_hacd)
  target_link_libraries(bench_physics PRIVATE graspcell_hacd)
  target_compile_definitions(bench_physics PRIVATE GRASPCELL_HACD)
endif()

# graspcell serve's overhead over the in-process loop (POST /v1/plan on loopback).
add_executable(bench_serve bench_serve.cpp)
target_link_libraries(bench_serve PRIVATE graspcell_serve graspcell_loop graspcell_io PkgConfig::HTTPLIB
                      opencv_imgcodecs benchmark::benchmark)
target_compile_definitions(bench_serve PRIVATE GRASPCELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
graspcell_warnings(bench_serve)

# The Python module's overhead on plan_cloud over the loop called from C++ (an embedded interpreter).
if(GRASPCELL_PYTHON)
  add_executable(bench_python bench_python.cpp)
  target_link_libraries(bench_python PRIVATE graspcell_loop pybind11::embed benchmark::benchmark)
  target_compile_definitions(bench_python PRIVATE GRASPCELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             GRASPCELL_PYTHON_DIR="${PROJECT_BINARY_DIR}/python")
  add_dependencies(bench_python graspcell_python)
  graspcell_warnings(bench_python)
endif()

# Every benchmark records the graspcell version and git revision in its context (context.hpp).
foreach(bench bench_render bench_stereo bench_model bench_plan bench_physics bench_middlebury bench_serve bench_python)
  if(TARGET ${bench})
    target_link_libraries(${bench} PRIVATE graspcell_version)
  endif()
endforeach()
