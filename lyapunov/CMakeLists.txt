# asmc::lyapunov — see lyapunov/README.md. Sources are every src/*.cpp of this folder.
file(GLOB ASMC_LYAPUNOV_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
asmc_add_module(lyapunov
  SOURCES ${ASMC_LYAPUNOV_SOURCES}
  DEPENDS asmc::model asmc::expr asmc::control asmc::singularity asmc::exec Threads::Threads
  PRIVATE_DEPENDS )
