# asmc::sim — see sim/README.md. Sources are every src/*.cpp of this folder.
file(GLOB ASMC_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
asmc_add_module(sim
  SOURCES ${ASMC_SIM_SOURCES}
  DEPENDS asmc::model asmc::control asmc::filippov asmc::singularity
  PRIVATE_DEPENDS )
