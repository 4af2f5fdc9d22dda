# asmc::exec — see exec/README.md. Sources are every src/*.cpp of this folder. No asmc
# dependency: threads, optional MPI and JSON results.
file(GLOB ASMC_EXEC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
asmc_add_module(exec
  SOURCES ${ASMC_EXEC_SOURCES}
  DEPENDS nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE_DEPENDS )
# asmc_add_module precompiles <Eigen/Dense>; exec has no Eigen
set_property(TARGET asmc_exec PROPERTY PRECOMPILE_HEADERS <string> <vector>)
# MPI (optional): check, sweep, singularity map and verify split their work across ranks
# (docs/check.md).
find_package(MPI QUIET COMPONENTS CXX)
option(ASMC_WITH_MPI "Split check, sweep, singularity map and verify across MPI ranks (OpenMPI)" ${MPI_CXX_FOUND})
if(ASMC_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(asmc_exec PRIVATE MPI::MPI_CXX)
  target_compile_definitions(asmc_exec PRIVATE ASMC_WITH_MPI=1)
endif()
