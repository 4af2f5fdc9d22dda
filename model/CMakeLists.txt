# asmc::model — see model/README.md. Sources are every src/*.cpp of this folder.
file(GLOB ASMC_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
asmc_add_module(model
  SOURCES ${ASMC_MODEL_SOURCES}
  DEPENDS Eigen3::Eigen Boost::headers
  PRIVATE_DEPENDS )
