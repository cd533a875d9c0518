cmake_minimum_required(VERSION 3.22)
project(workbench VERSION 0.1.0 LANGUAGES CXX)

# Trajectory optimization through contact: planar multibody models, collocation,
# Ipopt, CVODE, mesh refinement, studies and figures.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(WORKBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WORKBENCH_WERROR "Treat compiler warnings as errors" OFF)
option(WORKBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(WORKBENCH_FUZZ
       "Build the libFuzzer targets of fuzz/ (clang; needs WORKBENCH_SANITIZE)" OFF)
# Precompiled headers (workbench/common/precompiled.h for the two largest
# libraries, tests/support/precompiled.h for the tests) cut the build's CPU
# time; OFF builds every object from its own includes only, which shows an
# include a file forgot.
option(WORKBENCH_PRECOMPILED_HEADERS "Precompile the common headers" ON)
# A faster linker than the default GNU ld: GNU gold with GCC, LLVM lld
# with clang (clang's ASan runtime makes gold warn at every link). Each
# links the static libraries into an executable in a third to a half of
# GNU ld's CPU time (docs/reliability.md). OFF, or a toolchain without it,
# links with the compiler's default.
option(WORKBENCH_FAST_LINKER "Link with gold (GCC) or lld (clang) when available" ON)
# jemalloc (Debian's libjemalloc-dev) as the workbench command's malloc:
# Ipopt allocates and frees its iterates' vectors at every iteration, and
# the thesis tasks solve in about 5 % less CPU time with it, to the same
# bits (docs/results.md). Not with the sanitizers, whose runtime replaces
# malloc itself; OFF, or without the library, glibc's malloc.
option(WORKBENCH_JEMALLOC "Link the workbench command with jemalloc when available" ON)

if(WORKBENCH_FAST_LINKER)
  include(CheckLinkerFlag)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    set(workbench_linker lld)
  else()
    set(workbench_linker gold)
  endif()
  check_linker_flag(CXX -fuse-ld=${workbench_linker}
                    WORKBENCH_HAS_${workbench_linker})
  if(WORKBENCH_HAS_${workbench_linker})
    add_link_options(-fuse-ld=${workbench_linker})
  endif()
endif()

add_library(workbench_warnings INTERFACE)
target_compile_options(workbench_warnings INTERFACE -Wall -Wextra -Wpedantic
                                                    -Wshadow -Wnon-virtual-dtor)
if(WORKBENCH_WERROR)
  target_compile_options(workbench_warnings INTERFACE -Werror)
endif()
if(WORKBENCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(WORKBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT WORKBENCH_SANITIZE)
    message(FATAL_ERROR "WORKBENCH_FUZZ needs clang++ and WORKBENCH_SANITIZE=ON")
  endif()
  # Coverage for libFuzzer in every object; the fuzz targets link the driver.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(SUNDIALS REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options iostreams filesystem)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
set(WORKBENCH_JEMALLOC_LIBRARY "")
if(WORKBENCH_JEMALLOC AND NOT WORKBENCH_SANITIZE)
  find_library(WORKBENCH_JEMALLOC_LIBRARY_PATH jemalloc)
  if(WORKBENCH_JEMALLOC_LIBRARY_PATH)
    set(WORKBENCH_JEMALLOC_LIBRARY "${WORKBENCH_JEMALLOC_LIBRARY_PATH}")
    message(STATUS "workbench command: jemalloc (${WORKBENCH_JEMALLOC_LIBRARY})")
  else()
    message(STATUS "workbench command: glibc's malloc (no libjemalloc found; "
                   "apt-get install libjemalloc-dev)")
  endif()
endif()

include(GNUInstallDirs)

# Shipped model and task files, located at run time in this source tree, or
# once installed in <prefix>/share/workbench, unless WORKBENCH_DATA_DIR says
# otherwise (DataDirectory in workbench/model/model_file.h).
set(WORKBENCH_SOURCE_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
set(WORKBENCH_INSTALL_DATA_DIR "${CMAKE_INSTALL_FULL_DATADIR}/workbench")

# Every header has a workbench/... include path: workbench/ is the core's
# folder; the other top-level folders appear as workbench/<folder> through
# links in the build tree, as they are installed (include/workbench/...).
set(WORKBENCH_BUILD_INCLUDE_DIR "${PROJECT_BINARY_DIR}/include")
file(MAKE_DIRECTORY "${WORKBENCH_BUILD_INCLUDE_DIR}/workbench")
foreach(folder integrators meshrefine studies plots)
  file(CREATE_LINK "${PROJECT_SOURCE_DIR}/${folder}"
       "${WORKBENCH_BUILD_INCLUDE_DIR}/workbench/${folder}" SYMBOLIC)
endforeach()

# workbench_include_directories(TARGET): the include paths of a library.
function(workbench_include_directories target)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<BUILD_INTERFACE:${WORKBENCH_BUILD_INCLUDE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endfunction()

add_subdirectory(workbench)
add_subdirectory(integrators)
add_subdirectory(meshrefine)
add_subdirectory(studies)
add_subdirectory(plots)
add_subdirectory(workbench/cli)
# The readers as fuzz targets: libFuzzer executables with WORKBENCH_FUZZ, and
# the entry points fuzz_regression_test replays the found inputs through.
if(WORKBENCH_BUILD_TESTS OR WORKBENCH_FUZZ)
  add_subdirectory(fuzz)
endif()

include(cmake/install.cmake)

if(WORKBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
