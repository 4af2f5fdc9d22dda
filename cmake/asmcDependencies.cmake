# How to find each third-party library a module links: one recipe per library, shared by
# the build (cmake/asmc_dependencies.cmake) and the installed package (asmcConfig.cmake), so
# a consumer finds a dependency exactly as the build did. Installed next to asmcConfig.cmake.
#
# asmc_dependency_of(<target> <out>): the recipe name of an imported target a module links
# (empty if none is known). asmc_find_dependency(<recipe>): find it; in the build a missing
# library stops the configure (REQUIRED), in a consumer (asmc_FINDING_PACKAGE set by
# asmcConfig.cmake) find_package(asmc) fails cleanly with a message naming the library.
# A new third-party dependency of a module needs one line in each of the two tables below.

function(asmc_dependency_of target out)
  set(pairs "Eigen3::Eigen=Eigen3" "Boost::headers=Boost" "Threads::Threads=Threads"
            "PkgConfig::FFTW3=FFTW3" "PkgConfig::GINAC=GINAC" "CGAL::CGAL=CGAL"
            "SuiteSparse::SuiteSparse=SuiteSparse" "MPI::MPI_CXX=MPI"
            "nlohmann_json::nlohmann_json=nlohmann_json" "tomlplusplus::tomlplusplus=tomlplusplus")
  set(${out} "" PARENT_SCOPE)
  foreach(pair IN LISTS pairs)
    string(REPLACE "=" ";" pair "${pair}")
    list(GET pair 0 name)
    list(GET pair 1 recipe)
    if(target STREQUAL name)
      set(${out} ${recipe} PARENT_SCOPE)
    endif()
  endforeach()
endfunction()

# Macros, not functions: find_dependency returns from the calling config file on failure.
macro(asmc_find_dependency recipe)
  if("${recipe}" STREQUAL "Eigen3")
    _asmc_find_package(Eigen3 3.4 NO_MODULE)
  elseif("${recipe}" STREQUAL "Boost")
    _asmc_find_package(Boost 1.74)
  elseif("${recipe}" STREQUAL "Threads")
    _asmc_find_package(Threads)
  elseif("${recipe}" STREQUAL "CGAL")
    _asmc_find_package(CGAL)
  elseif("${recipe}" STREQUAL "MPI")  # optional in the build (ASMC_WITH_MPI, apps/)
    _asmc_find_package(MPI COMPONENTS CXX)
  elseif("${recipe}" STREQUAL "nlohmann_json")
    _asmc_find_package(nlohmann_json)
  elseif("${recipe}" STREQUAL "tomlplusplus")
    _asmc_find_package(tomlplusplus)
  elseif("${recipe}" STREQUAL "FFTW3")  # the chattering metrics' real FFT
    _asmc_find_pkg_config(FFTW3 fftw3)
  elseif("${recipe}" STREQUAL "GINAC")  # the formula parser
    _asmc_find_pkg_config(GINAC ginac)
  elseif("${recipe}" STREQUAL "SuiteSparse")
    _asmc_find_suitesparse()
  else()
    message(FATAL_ERROR "asmc: no recipe for the dependency '${recipe}' "
                        "(add one to cmake/asmcDependencies.cmake)")
  endif()
endmacro()

if(asmc_FINDING_PACKAGE)
  include(CMakeFindDependencyMacro)
  macro(_asmc_find_package)
    find_dependency(${ARGV})
  endmacro()
  macro(_asmc_missing what)
    set(${CMAKE_FIND_PACKAGE_NAME}_NOT_FOUND_MESSAGE "asmc needs ${what}, which was not found")
    set(${CMAKE_FIND_PACKAGE_NAME}_FOUND FALSE)
    return()
  endmacro()
  macro(_asmc_find_pkg_config prefix module)
    find_dependency(PkgConfig)
    if(NOT TARGET PkgConfig::${prefix})
      pkg_check_modules(${prefix} QUIET IMPORTED_TARGET ${module})
      if(NOT ${prefix}_FOUND)
        _asmc_missing("the pkg-config module ${module}")
      endif()
    endif()
  endmacro()
else()
  macro(_asmc_find_package)
    find_package(${ARGV} REQUIRED)
  endmacro()
  macro(_asmc_missing what)
    message(FATAL_ERROR "asmc needs ${what}, which was not found (scripts/install_deps.sh)")
  endmacro()
  macro(_asmc_find_pkg_config prefix module)
    find_package(PkgConfig REQUIRED)
    pkg_check_modules(${prefix} REQUIRED IMPORTED_TARGET ${module})
  endmacro()
endif()

# SuiteSparse on Debian 12 ships no CMake config: headers in <suitesparse/...>. The sparse
# implicit stepper (sim) factorizes with KLU through Eigen's KLUSupport.
macro(_asmc_find_suitesparse)
  if(NOT TARGET SuiteSparse::SuiteSparse)
    find_library(ASMC_CHOLMOD_LIB cholmod)
    find_library(ASMC_UMFPACK_LIB umfpack)
    find_library(ASMC_KLU_LIB klu)
    find_library(ASMC_SUITESPARSECONFIG_LIB suitesparseconfig)
    find_path(ASMC_SUITESPARSE_INCLUDE suitesparse/cholmod.h)
    foreach(_asmc_var ASMC_CHOLMOD_LIB ASMC_UMFPACK_LIB ASMC_KLU_LIB ASMC_SUITESPARSECONFIG_LIB
                      ASMC_SUITESPARSE_INCLUDE)
      if(NOT ${_asmc_var})
        _asmc_missing("SuiteSparse (${_asmc_var})")
      endif()
    endforeach()
    add_library(SuiteSparse::SuiteSparse INTERFACE IMPORTED)
    set_target_properties(SuiteSparse::SuiteSparse PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${ASMC_SUITESPARSE_INCLUDE}"
      INTERFACE_LINK_LIBRARIES "${ASMC_KLU_LIB};${ASMC_UMFPACK_LIB};${ASMC_CHOLMOD_LIB};${ASMC_SUITESPARSECONFIG_LIB}")
  endif()
endmacro()
