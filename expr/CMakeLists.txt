# asmc::expr — see expr/README.md. Sources are every src/*.cpp of this folder.
file(GLOB ASMC_EXPR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
asmc_add_module(expr
  SOURCES ${ASMC_EXPR_SOURCES}
  DEPENDS asmc::model
  PRIVATE_DEPENDS PkgConfig::GINAC)
