# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(rollsim VERSION 0.1.0 LANGUAGES C CXX)

option(ROLLSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROLLSIM_BENCH "Build the Google Benchmark programs in bench/" ON)
option(ROLLSIM_TESTS "Build the tests in tests/" ON)
option(ROLLSIM_AVX2 "Compile for AVX2: the four-cell kernels' vectors fill one register" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# No fused multiply-adds: they round differently from a multiply and an add, so the results would
# depend on the instruction set, and the four-cell kernels (core/lanes.hpp) would not give the
# bits of the one-cell arithmetic they stand for.
add_compile_options(-ffp-contract=off)
if(ROLLSIM_AVX2)
  add_compile_options(-mavx2)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's cpp-httplib is a compiled library; its .pc carries the feature defines it was built with.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# Our own targets link this: warnings are errors in project code only.
add_library(rollsim_warnings INTERFACE)
target_compile_options(rollsim_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror
  # GCC 12 reports std::string concatenation as overlapping memcpy (GCC bug 105329, fixed in 13).
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>
  # GCC 12 to 14 with -fsanitize=address report std::regex's own state as maybe uninitialized
  # (GCC bug 105616); the release build keeps the warning.
  $<$<AND:$<BOOL:${ROLLSIM_SANITIZE}>,$<CXX_COMPILER_ID:GNU>>:-Wno-maybe-uninitialized>
  # Without AVX GCC notes that four-double vectors pass differently; they never cross a library.
  $<$<NOT:$<BOOL:${ROLLSIM_AVX2}>>:-Wno-psabi>)

if(ROLLSIM_SANITIZE)
  # Line tables are all a sanitizer report needs; full debug information doubled the build.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
                      -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(solver)
add_subdirectory(server)
add_subdirectory(worker)

if(ROLLSIM_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(ROLLSIM_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
