# Third-party dependencies, all from Debian 12 packages (see scripts/install_deps.sh).
# The libraries the modules link are found by the recipes of asmcDependencies.cmake, which the
# installed package (asmcConfig.cmake) uses too; the rest serve apps/, tests and benchmarks.
include(asmcDependencies)
foreach(recipe Eigen3 Boost Threads FFTW3 GINAC CGAL SuiteSparse)
  asmc_find_dependency(${recipe})
endforeach()
find_package(nlohmann_json REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
if(ASMC_BUILD_TESTS)
  find_package(rapidcheck REQUIRED)
endif()
if(ASMC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
