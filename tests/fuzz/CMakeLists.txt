# libFuzzer targets (clang only): configure with CC=clang CXX=clang++ -DGRASPCELL_FUZZ=ON.
# tools/fuzz builds and runs them, each with a seed corpus from scenes/, grippers/ and tests/.
set(kinds scene gripper weights protocol ply pfm mesh_obj mesh_stl mesh_off)
list(LENGTH kinds count)
math(EXPR last "${count} - 1")
foreach(index RANGE ${last})
  list(GET kinds ${index} kind)
  add_executable(fuzz_${kind} fuzz_loader.cpp)
  target_compile_definitions(fuzz_${kind} PRIVATE GRASPCELL_FUZZ_KIND=${index})
  target_compile_options(fuzz_${kind} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${kind} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${kind} PRIVATE graspcell_io graspcell_parsing graspcell_shapes)
endforeach()

# The decoder of graspcell serve's POST /v1/plan (tests/fuzz/fuzz_plan_request.cpp).
add_executable(fuzz_plan_request fuzz_plan_request.cpp)
target_compile_options(fuzz_plan_request PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_plan_request PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_plan_request PRIVATE graspcell_serve)

# Its multipart/form-data parser, and the decoders after it (tests/fuzz/fuzz_form_data.cpp).
add_executable(fuzz_form_data fuzz_form_data.cpp)
target_compile_options(fuzz_form_data PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_form_data PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_form_data PRIVATE graspcell_serve)
