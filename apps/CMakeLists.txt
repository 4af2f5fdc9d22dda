# apps: the `asmc` command (thin subcommand files, one per subcommand, self-registering)
# and asmc_app_support (TOML validation, atomic output directories, gnuplot figures).
# The validated TOML reader and the --set parser alone (asmc_app_toml): app_support uses it,
# and the --set fuzz target (fuzz/) needs nothing else.
add_library(asmc_app_toml STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/src/toml_reader.cpp)
target_include_directories(asmc_app_toml PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support/include)
target_link_libraries(asmc_app_toml PUBLIC asmc::model Eigen3::Eigen
                      PRIVATE tomlplusplus::tomlplusplus)
asmc_project_flags(asmc_app_toml)
file(GLOB ASMC_APP_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/src/*.cpp)
list(REMOVE_ITEM ASMC_APP_SUPPORT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/support/src/toml_reader.cpp)
add_library(asmc_app_support STATIC ${ASMC_APP_SUPPORT_SOURCES})
target_include_directories(asmc_app_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support/include)
target_link_libraries(asmc_app_support PUBLIC asmc_app_toml asmc::exec asmc::analysis asmc::sim asmc::lyapunov asmc::control asmc::model tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json CLI11::CLI11)
asmc_project_flags(asmc_app_support)
add_library(asmc::app_support ALIAS asmc_app_support)

file(GLOB ASMC_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(asmc ${ASMC_APP_SOURCES})
target_link_libraries(asmc PRIVATE asmc::app_support asmc::sim asmc::lyapunov asmc::filippov
                      asmc::singularity asmc::control asmc::model Threads::Threads)
asmc_project_flags(asmc)
target_compile_definitions(asmc PRIVATE
  ASMC_DEFAULT_MANIFEST="${PROJECT_SOURCE_DIR}/scenarios/chapter5/studies.toml")
# Installed (cmake --install, README.md): the binary and the scenarios; an installed binary's
# `reproduce` defaults to the installed manifest, found relative to the binary, so it never
# reads the source tree it was built from (docs/reproduce.md). Tests and benchmarks: never.
install(TARGETS asmc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/asmc/scenarios)
file(RELATIVE_PATH ASMC_INSTALLED_MANIFEST /prefix/${CMAKE_INSTALL_BINDIR}
     /prefix/${CMAKE_INSTALL_DATADIR}/asmc/scenarios/chapter5/studies.toml)
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/cmd_reproduce.cpp APPEND PROPERTY
  COMPILE_DEFINITIONS "ASMC_INSTALLED_MANIFEST=\"${ASMC_INSTALLED_MANIFEST}\"")
# `asmc info` prints the build type and the flags the project code was compiled with.
string(TOUPPER "${CMAKE_BUILD_TYPE}" ASMC_BUILD_TYPE_UPPER)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${ASMC_BUILD_TYPE_UPPER}}" ASMC_BUILD_FLAGS)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cmd_version.cpp PROPERTIES
  COMPILE_DEFINITIONS "ASMC_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";ASMC_BUILD_FLAGS=\"${ASMC_BUILD_FLAGS} -frounding-math\"")
