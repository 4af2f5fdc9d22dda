# asmc::sim — see sim/README.md. Sources are every src/*.cpp of this folder.
file(GLOB ASMC_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
asmc_add_module(sim
  SOURCES ${ASMC_SIM_SOURCES}
  DEPENDS asmc::model asmc::control asmc::filippov asmc::singularity
  PRIVATE_DEPENDS SuiteSparse::SuiteSparse)
# Boost 1.74's uBLAS (used by odeint's Rosenbrock stepper) does not build as C++20.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/stiff_rosenbrock.cpp
  PROPERTIES COMPILE_OPTIONS "-std=c++17" SKIP_PRECOMPILE_HEADERS ON)
# The sparse implicit stepper factorizes with SuiteSparse KLU through Eigen's KLUSupport,
# which includes <klu.h> and <btf.h> from the suitesparse folder.
target_include_directories(asmc_sim SYSTEM PRIVATE ${ASMC_SUITESPARSE_INCLUDE}/suitesparse)
