# asmc::analysis — see analysis/README.md. Sources are every src/*.cpp of this folder.
file(GLOB ASMC_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
asmc_add_module(analysis
  SOURCES ${ASMC_ANALYSIS_SOURCES}
  DEPENDS asmc::exec asmc::sim asmc::control asmc::model Eigen3::Eigen
  PRIVATE_DEPENDS )
