# Third-party dependencies, all from Debian 12 packages (see scripts/install_deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
find_package(CGAL REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
# LAPACK (liblapack-dev: reference LAPACK + BLAS, or any liblapack.so.3 alternative):
# dsterf in the singularity map's kernel, called through its Fortran symbol (no LAPACKE).
find_package(LAPACK REQUIRED)
# SuiteSparse on Debian 12 ships no CMake config: headers in <suitesparse/...>.
find_library(ASMC_CHOLMOD_LIB cholmod)
find_library(ASMC_UMFPACK_LIB umfpack)
find_library(ASMC_KLU_LIB klu)
find_library(ASMC_SUITESPARSECONFIG_LIB suitesparseconfig)
find_path(ASMC_SUITESPARSE_INCLUDE suitesparse/cholmod.h)
add_library(asmc_suitesparse INTERFACE)
target_include_directories(asmc_suitesparse SYSTEM INTERFACE ${ASMC_SUITESPARSE_INCLUDE})
target_link_libraries(asmc_suitesparse INTERFACE ${ASMC_KLU_LIB} ${ASMC_UMFPACK_LIB}
                      ${ASMC_CHOLMOD_LIB} ${ASMC_SUITESPARSECONFIG_LIB})
if(ASMC_BUILD_TESTS)
  find_package(rapidcheck REQUIRED)
endif()
if(ASMC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
