cmake_minimum_required(VERSION 3.22)
project(graspcell VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRASPCELL_TESTS "Build the test suite" ON)
option(GRASPCELL_BENCHMARKS "Build the benchmarks" ON)
option(GRASPCELL_FUZZ "Build only the libFuzzer targets (needs clang)" OFF)
option(GRASPCELL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The Python module (src/python, docs/python.md), for Debian's python3 by
# default, the one python3-numpy and python3-pytest are for (not, say, a pyenv
# shim earlier on PATH); -DPython_EXECUTABLE=... for another.
if(EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the module and its tests")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
# On by default where pybind11 is found, except in the sanitizer and fuzz
# builds (an instrumented module would need the sanitizer run-time preloaded into python3).
if(pybind11_FOUND AND NOT GRASPCELL_SANITIZE AND NOT GRASPCELL_FUZZ)
  set(graspcell_python_default ON)
else()
  set(graspcell_python_default OFF)
endif()
option(GRASPCELL_PYTHON "Build the Python module (pybind11): build/python/graspcell*.so" ${graspcell_python_default})
if(GRASPCELL_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "GRASPCELL_PYTHON is ON but pybind11 was not found (Debian: pybind11-dev python3-dev)")
endif()

if(GRASPCELL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d ml)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
# Qhull (reentrant): the 6-D wrench hull of the wrench_quality criterion (src/plan/wrench.cpp).
pkg_check_modules(QHULL REQUIRED IMPORTED_TARGET qhull_r)
find_package(yaml-cpp REQUIRED)
find_package(assimp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# `graspcell serve`'s HTTP server (Debian's libcpp-httplib-dev, header plus shared library).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# The shipped data (grippers/, scenes/) is found at run time (src/core/data_dir.hpp):
# this marker tells the binaries of this build tree that it is the source folder.
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/graspcell-data-dir CONTENT "${PROJECT_SOURCE_DIR}\n")

# Warnings per target, never in CMAKE_CXX_FLAGS.
function(graspcell_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-deprecated-copy)
endfunction()

# graspcell_library(TARGET): TARGET, the library of its folder src/F, is part of
# the installed package (docs/install.md): its headers are included as "F/x.hpp"
# from src/ in the build tree; installed as P/include/graspcell/F/x.hpp, a
# consumer includes them as <graspcell/F/x.hpp> and they include each other as
# "F/x.hpp" (P/include/graspcell is on the path too). They and the archive are
# installed, and the target is exported as graspcell::F (graspcell::graspcell
# links them all).
function(graspcell_library target)
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/graspcell>)
  # Position-independent, so the archives link into shared objects too (the
  # Python module); no semantic interposition, so the compiler still inlines
  # and specialises a folder's own functions as it does for an executable.
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${folder} POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/graspcell/${folder})
  install(TARGETS ${target} EXPORT graspcellTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  set_property(GLOBAL APPEND PROPERTY GRASPCELL_LIBRARIES ${target})
endfunction()

if(GRASPCELL_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(src)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(src)

if(GRASPCELL_TESTS OR GRASPCELL_BENCHMARKS)
  add_subdirectory(tests/support)
endif()

# Optional: Bullet Extras' HACD for the decomposition comparison tool
# (tools/decomposition); skipped, saying so, where it is not installed.
find_path(HACD_INCLUDE_DIR HACD/hacdHACD.h PATH_SUFFIXES bullet)
find_library(HACD_LIBRARY HACD)
if(HACD_INCLUDE_DIR AND HACD_LIBRARY)
  add_subdirectory(tools/decomposition)
else()
  message(STATUS "Bullet Extras' HACD not found (libbullet-extras-dev): compare_decompositions not built")
endif()

# `cmake --install build --prefix P`: P/bin/graspcell and P/share/graspcell/{grippers,scenes},
# the layout data_dir() looks for beside the executable, so P can be moved as a
# whole; and the CMake package (cmake/package.cmake, docs/install.md).
install(TARGETS graspcell RUNTIME DESTINATION bin)
install(DIRECTORY grippers scenes DESTINATION share/graspcell)
include(cmake/package.cmake)

if(GRASPCELL_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(GRASPCELL_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
