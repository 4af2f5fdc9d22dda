# asmc::singularity — see singularity/README.md. Sources are every src/*.cpp of this folder.
file(GLOB ASMC_SINGULARITY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
asmc_add_module(singularity
  SOURCES ${ASMC_SINGULARITY_SOURCES}
  DEPENDS asmc::model
  PRIVATE_DEPENDS CGAL::CGAL asmc::exec)
