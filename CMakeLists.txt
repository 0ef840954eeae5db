cmake_minimum_required(VERSION 3.25)
project(kpe VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# `cmake --install`: bin/kpe, the Python module (host/python), the command's
# --help text in share/doc/kpe.
include(GNUInstallDirs)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Vulkan REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_program(SPIRV_VAL spirv-val)

add_compile_options(-Wall -Wextra)
# GCC 12 reports a false -Wrestrict inside std::string concatenation at -O3
# (GCC bug 105651, fixed in 13); it would bury real warnings.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
include_directories(${PROJECT_SOURCE_DIR})
# The engine's static libraries link into the Python module (a shared
# object) as well as into the executables.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Where tests and benchmarks look for the optional reference data.
set(KPE_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "shared reference data (optional)")

option(KPE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(KPE_BUILD_BENCHMARKS "Build the benchmarks in bench/" ON)
# Before any add_test: the benchmarks register their brief checked runs with
# CTest too (label `bench`).
# GoogleTest only for them: `pip install .` builds with KPE_BUILD_TESTS=OFF.
if(KPE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()

add_subdirectory(engine)
add_subdirectory(shaders)
add_subdirectory(host)
if(KPE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(KPE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
