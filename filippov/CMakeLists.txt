# asmc::filippov — see filippov/README.md. Sources are every src/*.cpp of this folder.
file(GLOB ASMC_FILIPPOV_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
asmc_add_module(filippov
  SOURCES ${ASMC_FILIPPOV_SOURCES}
  DEPENDS asmc::model asmc::expr
  PRIVATE_DEPENDS )
