# The build links third-party libraries from their static archives where Debian ships them
# (ASMC_STATIC_THIRD_PARTY, docs/speed.md "Start-up"): `asmc info` loaded 26 shared
# libraries, and resolving GiNaC's, CLN's and SuiteSparse's symbols at every start cost more
# than a short command's work. Only the build's imported targets change: the installed
# package (asmcConfig.cmake) finds the shared libraries again for its consumers.

# What each archive needs after it on the link line (a static archive carries no NEEDED list).
set(_asmc_archive_needs
  "ginac=cln,gmp" "cln=gmp" "mpfr=gmp" "gmpxx=gmp" "fftw3=m"
  "klu=btf,amd,colamd,suitesparseconfig" "umfpack=amd,cholmod,suitesparseconfig"
  "cholmod=amd,colamd,camd,ccolamd,suitesparseconfig")

function(_asmc_archive_of library out)
  set(${out} "" PARENT_SCOPE)
  if(NOT library MATCHES "^(.*)/lib([^/]+)\\.so$")
    return()
  endif()
  set(dir "${CMAKE_MATCH_1}")
  set(name "${CMAKE_MATCH_2}")
  if(EXISTS "${dir}/lib${name}.a")
    set(${out} "${dir}/lib${name}.a;${name};${dir}" PARENT_SCOPE)
  endif()
endfunction()

# The archives (and what they need) that replace the shared libraries `target` links.
function(asmc_use_static_archives target)
  get_target_property(aliased ${target} ALIASED_TARGET)
  if(aliased)
    set(target ${aliased})
  endif()
  get_target_property(links ${target} INTERFACE_LINK_LIBRARIES)
  set(result "")
  set(needed "")
  foreach(item IN LISTS links)
    _asmc_archive_of("${item}" archive)
    if(NOT archive)
      list(APPEND result "${item}")
      continue()
    endif()
    list(GET archive 0 path)
    list(GET archive 1 name)
    list(GET archive 2 dir)
    list(APPEND result "${path}")
    foreach(pair IN LISTS _asmc_archive_needs)
      if(pair MATCHES "^${name}=(.*)$")
        string(REPLACE "," ";" deps "${CMAKE_MATCH_1}")
        foreach(dep IN LISTS deps)
          if(EXISTS "${dir}/lib${dep}.a" AND NOT dep STREQUAL "m")  # never the static libm
            list(APPEND needed "${dir}/lib${dep}.a")
          else()
            list(APPEND needed "${dep}")
          endif()
        endforeach()
      endif()
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES needed)
  list(REMOVE_ITEM needed ${result})
  set_property(TARGET ${target} PROPERTY INTERFACE_LINK_LIBRARIES ${result} ${needed})
endfunction()

foreach(target PkgConfig::GINAC PkgConfig::FFTW3 CGAL::CGAL SuiteSparse::SuiteSparse)
  asmc_use_static_archives(${target})
endforeach()
