# asmc::control — see control/README.md. Sources are every src/*.cpp of this folder.
file(GLOB ASMC_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
asmc_add_module(control
  SOURCES ${ASMC_CONTROL_SOURCES}
  DEPENDS asmc::model
  PRIVATE_DEPENDS PkgConfig::FFTW3)
