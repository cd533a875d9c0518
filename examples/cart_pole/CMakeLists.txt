# A project of its own that uses the installed workbench library:
#   cmake -S examples/cart_pole -B build-example -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-example && build-example/cart_pole
cmake_minimum_required(VERSION 3.22)
project(cart_pole LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(workbench 0.1 REQUIRED)

add_executable(cart_pole cart_pole.cc)
target_link_libraries(cart_pole PRIVATE workbench::workbench)
