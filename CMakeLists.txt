cmake_minimum_required(VERSION 3.22)
project(barrierdesign VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the solvers are useless unoptimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
option(BD_NATIVE "Compile for the host CPU (-march=native)" ON)
option(BD_BUILD_TESTS "Build the test suite" ON)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(BD_NATIVE)
  # -mprefer-vector-width=512: GCC 12 tunes AVX-512 Intel cores for 256-bit vectors; the shell's
  # element kernel (8 elements in one 512-bit lane set) and the fluid rows (16 floats) run in
  # whole 512-bit registers with it. No effect on cores without AVX-512. Measured (Xeon with
  # AVX-512, 14 Dec, docs/shell.md "512-bit vectors"): coupled shell section -23 %, results
  # byte-identical.
  add_compile_options(-march=native -mprefer-vector-width=512)
endif()

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)

set(BD_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# One target per library folder (STYLE.md layout). Physics modules never link each other.
add_subdirectory(lib/core)
add_subdirectory(lib/scene)
set(BD_SKIP_MODULES "" CACHE STRING "Library folders not to build (developer option, e.g. dem;lbm)")
foreach(mod dem lbm shell coupling io sim render report)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lib/${mod}/CMakeLists.txt AND NOT mod IN_LIST BD_SKIP_MODULES)
    add_subdirectory(lib/${mod})
  endif()
endforeach()
add_subdirectory(app)

if(BD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
