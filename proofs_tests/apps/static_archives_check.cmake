# `asmc` loads none of the third-party libraries that ASMC_STATIC_THIRD_PARTY links from
# their archives (docs/speed.md "Start-up"): its dynamic section names none of them.
# Usage: cmake -DASMC=<asmc> -DREADELF=<readelf> -P static_archives_check.cmake
execute_process(COMMAND ${READELF} -d ${ASMC} OUTPUT_VARIABLE dynamic RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "readelf -d ${ASMC} failed (${rc})")
endif()
string(REGEX MATCHALL "\\(NEEDED\\)[^\n]*" needed "${dynamic}")
if(NOT needed)
  message(FATAL_ERROR "no NEEDED entries in ${ASMC}: not a dynamic executable?")
endif()
foreach(lib ginac cln gmp gmpxx mpfr fftw3 klu umfpack cholmod amd colamd btf suitesparseconfig)
  if(needed MATCHES "\\[lib${lib}\\.so")
    message(FATAL_ERROR "asmc still loads lib${lib}.so: ${needed}")
  endif()
endforeach()
message(STATUS "asmc loads: ${needed}")
