# proofs_tests: Catch2 v2 + RapidCheck suites, one executable per module, run by ctest.
# Each test_<module> collects every proofs_tests/<module>/*.cpp.
add_library(asmc_catch_main STATIC catch_main.cpp)
target_link_libraries(asmc_catch_main PUBLIC rapidcheck Eigen3::Eigen)
target_include_directories(asmc_catch_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(asmc_catch_main PUBLIC
  ASMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ASMC_BINARY_DIR="${PROJECT_BINARY_DIR}")

foreach(module model control filippov singularity sim lyapunov apps)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(sources)
    if(module STREQUAL "apps")
      set(deps asmc::app_support asmc::sim asmc::lyapunov)
    else()
      set(deps asmc::${module})
    endif()
    asmc_add_test(test_${module} SOURCES ${sources} DEPENDS ${deps})
  endif()
endforeach()
if(TARGET test_apps)
  add_dependencies(test_apps asmc)
  target_compile_definitions(test_apps PRIVATE ASMC_EXE="$<TARGET_FILE:asmc>")
endif()
# The TSS Euler-Lagrange test differentiates the Lagrangian symbolically (GiNaC).
if(TARGET test_model)
  target_link_libraries(test_model PRIVATE PkgConfig::GINAC)
endif()
# test_filippov runs `asmc compare` on scenarios/compare (filippov engineer).
if(TARGET test_filippov)
  add_dependencies(test_filippov asmc)
  target_compile_definitions(test_filippov PRIVATE ASMC_EXE="$<TARGET_FILE:asmc>")
endif()
# test_singularity runs the documented `asmc singularity` examples (docs/singularity.md).
if(TARGET test_singularity AND TARGET asmc)
  add_dependencies(test_singularity asmc)
  target_compile_definitions(test_singularity PRIVATE ASMC_EXE="$<TARGET_FILE:asmc>")
endif()
# check, sweep, singularity map and verify on 2 MPI ranks against 1 rank (optional MPI build, docs/check.md).
if(ASMC_WITH_MPI AND TARGET asmc)
  add_test(NAME mpi_2_ranks
           COMMAND ${CMAKE_COMMAND} -DASMC=$<TARGET_FILE:asmc> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
                   -DSRC=${PROJECT_SOURCE_DIR} -DWORK=${PROJECT_BINARY_DIR}/test-scratch/mpi
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/mpi_check.cmake)
endif()
