# proofs_tests: Catch2 v2 + RapidCheck suites, one executable per module; ctest runs each
# test case as its own entry "<module>: <case>", labelled with the module and the case's
# equation tags (cmake/asmc_discover_tests.cmake). Each test_<module> collects every
# proofs_tests/<module>/*.cpp. Only test_apps runs the asmc binary.
add_library(asmc_catch_main STATIC catch_main.cpp)
target_link_libraries(asmc_catch_main PUBLIC rapidcheck Eigen3::Eigen)
target_include_directories(asmc_catch_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(asmc_catch_main PUBLIC
  ASMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ASMC_BINARY_DIR="${PROJECT_BINARY_DIR}")

foreach(module exec model expr control filippov singularity sim lyapunov analysis apps)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(sources)
    if(module STREQUAL "apps")
      set(deps asmc::app_support asmc::sim asmc::lyapunov asmc::singularity asmc::filippov)
    else()
      set(deps asmc::${module})
    endif()
    asmc_add_test(test_${module} SOURCES ${sources} DEPENDS ${deps} MODULE ${module})
  endif()
endforeach()
# Counts heap allocations by interposing malloc: its own executable, and not under the
# sanitizers (they own malloc).
if(NOT ASMC_SANITIZE)
  asmc_add_test(test_allocation
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/allocation/closed_loop_allocation_test.cpp
    DEPENDS asmc::sim MODULE sim)
  asmc_add_test(test_allocation_filippov
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/allocation/event_driven_allocation_test.cpp
    DEPENDS asmc::filippov MODULE filippov)
endif()
if(TARGET test_apps)
  add_dependencies(test_apps asmc)
  target_compile_definitions(test_apps PRIVATE ASMC_EXE="$<TARGET_FILE:asmc>")
endif()
# The TSS Euler-Lagrange test differentiates the Lagrangian symbolically (GiNaC).
if(TARGET test_model)
  target_link_libraries(test_model PRIVATE PkgConfig::GINAC)
endif()
# The branch and bound's per-box evaluation, counted the same way (malloc_counter.hpp).
if(NOT ASMC_SANITIZE)
  asmc_add_test(test_allocation_lyapunov
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/allocation/bnb_allocation_test.cpp
    DEPENDS asmc::lyapunov MODULE lyapunov)
endif()
# Start-up: the archives of ASMC_STATIC_THIRD_PARTY are linked in, not loaded at run time.
if(ASMC_STATIC_THIRD_PARTY AND TARGET asmc AND CMAKE_READELF)
  add_test(NAME "apps: asmc loads no shared GiNaC, CLN, GMP, MPFR, FFTW or SuiteSparse"
           COMMAND ${CMAKE_COMMAND} -DASMC=$<TARGET_FILE:asmc> -DREADELF=${CMAKE_READELF}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/static_archives_check.cmake)
endif()
# check, sweep, singularity map and verify on 2 MPI ranks against 1 rank (optional MPI build, docs/check.md).
if(ASMC_WITH_MPI AND TARGET asmc)
  add_test(NAME mpi_2_ranks
           COMMAND ${CMAKE_COMMAND} -DASMC=$<TARGET_FILE:asmc> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
                   -DSRC=${PROJECT_SOURCE_DIR} -DWORK=${PROJECT_BINARY_DIR}/test-scratch/mpi
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/mpi_check.cmake)
endif()
# The executor on two ranks (proofs_tests/exec/executor_test.cpp, the hidden [.mpi2] cases).
if(ASMC_WITH_MPI AND TARGET test_exec)
  add_test(NAME "exec: executor on 2 ranks"
           COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -n 2
                   $<TARGET_FILE:test_exec> [mpi2] --warn NoTests)
  set_tests_properties("exec: executor on 2 ranks" PROPERTIES LABELS "exec;mpi" TIMEOUT 300)
endif()

# Golden outputs (docs/golden.md): one entry per case of golden/cases.tsv, and one that
# every scenario file and every ```toml example of the docs has a case (or a skip line with
# its reason, or a same line naming the scenario file it is).
if(TARGET asmc)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
               ${CMAKE_CURRENT_SOURCE_DIR}/golden/cases.tsv)
  file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/golden/cases.tsv golden_lines REGEX "^[a-z0-9_.-]+\t")
  set(golden ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/golden.py
             --asmc $<TARGET_FILE:asmc> --work ${PROJECT_BINARY_DIR}/test-scratch/golden)
  foreach(line IN LISTS golden_lines)
    string(REGEX REPLACE "\t.*" "" case "${line}")
    if(NOT case STREQUAL "skip" AND NOT case STREQUAL "same")
      add_test(NAME "golden: ${case}" COMMAND ${golden} ${case})
      set_tests_properties("golden: ${case}" PROPERTIES LABELS golden TIMEOUT 900)
    endif()
  endforeach()
  add_test(NAME "golden: every scenario file and documented example has a case" COMMAND ${golden} --coverage)
  set_tests_properties("golden: every scenario file and documented example has a case" PROPERTIES LABELS golden)
endif()
