# asmc: adaptive sliding-mode control, simulated and verified.
# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.25)
project(asmc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ASMC_BUILD_TESTS "Build the proofs_tests suites" ON)
option(ASMC_BUILD_BENCH "Build the Google Benchmark programs in bench/" OFF)
option(ASMC_SANITIZE "Build with AddressSanitizer and UBSan (preset asan)" OFF)
option(ASMC_FUZZ "Build the libFuzzer targets of fuzz/ (clang; preset fuzz)" OFF)
option(ASMC_WERROR "Warnings of project code are errors" ON)
option(ASMC_STATIC_THIRD_PARTY
       "Link GiNaC, CLN, GMP, MPFR, FFTW and SuiteSparse from their static archives (start-up)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(asmc_helpers)
include(asmc_package)
include(asmc_dependencies)
if(ASMC_STATIC_THIRD_PARTY)
  include(asmc_static_archives)
endif()

# Modules, in the dependency order of SPEC section 2.
add_subdirectory(exec)
add_subdirectory(model)
add_subdirectory(expr)
add_subdirectory(control)
add_subdirectory(filippov)
add_subdirectory(singularity)
add_subdirectory(sim)
add_subdirectory(lyapunov)
add_subdirectory(analysis)
add_subdirectory(apps)

if(ASMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(proofs_tests)
endif()
# fuzz/: libFuzzer targets (clang, ASMC_FUZZ) or, with any compiler, plain drivers that
# replay the seed corpus and the regression inputs (ctest label `fuzz`, docs/trust.md).
add_subdirectory(fuzz)
if(ASMC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
