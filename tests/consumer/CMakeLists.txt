# A project of its own that uses the installed graspcell package (README.md,
# "Use it from C++"); tests/install_test.sh builds it against a fresh install:
#   cmake -S tests/consumer -B B -DCMAKE_PREFIX_PATH=P && cmake --build B
cmake_minimum_required(VERSION 3.22)
project(lift_best LANGUAGES CXX)

find_package(graspcell 0.1 REQUIRED)

add_executable(lift_best main.cpp)
target_compile_features(lift_best PRIVATE cxx_std_17)
target_link_libraries(lift_best PRIVATE graspcell::graspcell)
