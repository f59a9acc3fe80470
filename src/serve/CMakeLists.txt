# `graspcell serve`: the loop as an HTTP/1.1 + JSON service (docs/serve.md).
# cpp-httplib is Debian's split build (libcpp-httplib-dev): its header must be
# compiled with the definitions the library was built with (TLS, zlib,
# brotli), which its pkg-config file carries.
add_library(graspcell_serve request.cpp work_queue.cpp plan_job.cpp service.cpp)
target_include_directories(graspcell_serve PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(graspcell_serve
  PUBLIC graspcell_loop graspcell_core
  PRIVATE graspcell_version
  PRIVATE graspcell_experiment graspcell_io graspcell_parsing graspcell_records PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
          opencv_imgcodecs opencv_imgproc Threads::Threads)
graspcell_warnings(graspcell_serve)
