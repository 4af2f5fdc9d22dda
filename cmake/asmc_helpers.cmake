# Helpers shared by every module: warnings, sanitizers, library and test registration.

# Flags for project code only (third-party headers come in as SYSTEM).
# Sanitizers (presets `asan` and `fuzz`, docs/trust.md): every finding stops the program.
set(ASMC_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
                         -fno-omit-frame-pointer)

function(asmc_project_flags target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  if(ASMC_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  # GCC 12 reports false -Wrestrict, -Warray-bounds and -Wstringop-overflow on inlined
  # std::string concatenation (GCC bugs 105329, 105651): kept as warnings, not errors.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict -Wno-error=array-bounds
                                             -Wno-error=stringop-overflow)
  endif()
  # GCC reports -Wmaybe-uninitialized inside Eigen's fixed-size storage when inlining at -O1
  # (a known false positive of Eigen with GCC 12); valgrind memcheck finds real ones.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
  # Interval arithmetic needs the compiler to honour the rounding mode (SPEC 6).
  target_compile_options(${target} PRIVATE -frounding-math)
  if(ASMC_SANITIZE OR ASMC_FUZZ)
    target_compile_options(${target} PRIVATE ${ASMC_SANITIZER_FLAGS})
    target_link_options(${target} PRIVATE ${ASMC_SANITIZER_FLAGS})
  endif()
  if(ASMC_FUZZ)  # coverage instrumentation for libFuzzer; the fuzz targets link its main
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

# asmc_add_module(name SOURCES ... DEPENDS ... PRIVATE_DEPENDS ...): library asmc_<name>,
# alias asmc::<name>, installed with its headers as component <name> of the asmc package
# (cmake/asmc_package.cmake: its component and third-party dependencies are read from what
# it links, nothing to declare twice).
function(asmc_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  set(include_dir $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(ARG_SOURCES)
    add_library(asmc_${name} STATIC ${ARG_SOURCES})
    target_include_directories(asmc_${name} PUBLIC ${include_dir})
    target_link_libraries(asmc_${name} PUBLIC ${ARG_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
    asmc_project_flags(asmc_${name})
    target_precompile_headers(asmc_${name} PRIVATE <Eigen/Dense> <string> <vector>)
    if(ASMC_SANITIZE OR ASMC_FUZZ)
      target_link_options(asmc_${name} PUBLIC ${ASMC_SANITIZER_FLAGS})
    endif()
  else()
    add_library(asmc_${name} INTERFACE)
    target_include_directories(asmc_${name} INTERFACE ${include_dir})
    target_link_libraries(asmc_${name} INTERFACE ${ARG_DEPENDS})
  endif()
  add_library(asmc::${name} ALIAS asmc_${name})
  asmc_install_module(${name})
endfunction()

# asmc_add_test(name SOURCES ... DEPENDS ... [MODULE m] [TIMEOUT s]): a Catch2 executable
# with one ctest entry per test case, named "<m>: <case>" and labelled with the module and
# with the case's equation tags (cmake/asmc_discover_tests.cmake, run after each link).
# Every test executable links the shared Catch main (proofs_tests/catch_main.cpp).
function(asmc_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT;MODULE" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE asmc_catch_main ${ARG_DEPENDS})
  asmc_project_flags(${name})
  # Catch, RapidCheck and Eigen dominate the compile time of every test file (CI budget).
  target_precompile_headers(${name} PRIVATE <catch2/catch.hpp> <rapidcheck.h> <Eigen/Dense>)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  if(NOT ARG_MODULE)
    set(ARG_MODULE ${name})
  endif()
  set(list_file "${CMAKE_CURRENT_BINARY_DIR}/${name}_cases.cmake")
  add_custom_command(
    TARGET ${name} POST_BUILD
    BYPRODUCTS "${list_file}"
    COMMAND "${CMAKE_COMMAND}" -D "EXE=$<TARGET_FILE:${name}>" -D "MODULE=${ARG_MODULE}"
            -D "OUT=${list_file}" -D "WORKDIR=${CMAKE_CURRENT_BINARY_DIR}"
            -D "TIMEOUT=${ARG_TIMEOUT}" -P "${PROJECT_SOURCE_DIR}/cmake/asmc_discover_tests.cmake"
    VERBATIM)
  # ctest reads the list when it runs; before the first build it shows one failing entry
  set(include_file "${CMAKE_CURRENT_BINARY_DIR}/${name}_include.cmake")
  file(WRITE "${include_file}"
       "if(EXISTS \"${list_file}\")\n  include(\"${list_file}\")\nelse()\n"
       "  add_test(${name}_NOT_BUILT ${name}_NOT_BUILT)\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${include_file}")
endfunction()

# asmc_add_bench(name SOURCES ... DEPENDS ...): a Google Benchmark program.
function(asmc_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${ARG_DEPENDS})
  asmc_project_flags(${name})
endfunction()
