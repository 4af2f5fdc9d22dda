# One ctest entry per Catch2 test case, run as a post-build step of each test executable
# (cmake -P, called by asmc_add_test in asmc_helpers.cmake; docs/contributing.md "Tests").
# Inputs: EXE (the test executable), MODULE (its label), OUT (the ctest file to write),
# WORKDIR, TIMEOUT. Every entry is labelled with its module and with each equation or
# appendix tag of its case ([eq2.5] -> label eq2.5, [appC] -> appC), so
# `ctest -L eq2.5` runs every test of (2.5) and `ctest -L control` one module.

function(asmc_list_names exe spec out_var)
  execute_process(COMMAND "${exe}" ${spec} --list-test-names-only
                  OUTPUT_VARIABLE text RESULT_VARIABLE rc)
  # Catch2 v2 exits with the number of cases listed; a negative code is a crash
  if(rc LESS 0 OR NOT rc MATCHES "^[0-9]+$")
    message(FATAL_ERROR "${exe} --list-test-names-only failed: ${rc}")
  endif()
  # a name may hold ';': kept out of CMake's list splitting as @SEMICOLON@
  string(REPLACE ";" "@SEMICOLON@" text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  set(names "")
  foreach(line IN LISTS lines)
    if(NOT line STREQUAL "")
      list(APPEND names "${line}")
    endif()
  endforeach()
  set(${out_var} "${names}" PARENT_SCOPE)
endfunction()

# A test name as a Catch2 test spec: , [ ] * and \ would be parsed, so each is escaped.
function(asmc_catch_spec name out_var)
  set(spec "${name}")
  foreach(ch "\\" "," "[" "]" "*")
    string(REPLACE "${ch}" "\\${ch}" spec "${spec}")
  endforeach()
  set(${out_var} "${spec}" PARENT_SCOPE)
endfunction()

asmc_list_names("${EXE}" "" cases)
list(LENGTH cases n_cases)
if(n_cases EQUAL 0)
  message(FATAL_ERROR "${EXE} lists no test cases")
endif()

# Equation and appendix tags: one listing per tag gives its cases.
execute_process(COMMAND "${EXE}" --list-tags OUTPUT_VARIABLE tag_text)
string(REGEX MATCHALL "\\[(eq[^]]+|app[A-Z][^]]*)\\]" tags "${tag_text}")
list(REMOVE_DUPLICATES tags)
foreach(tag IN LISTS tags)
  string(REGEX REPLACE "^\\[(.*)\\]$" "\\1" label "${tag}")
  asmc_list_names("${EXE}" "${tag}" tagged)
  foreach(name IN LISTS tagged)
    string(SHA1 key "${name}")
    list(APPEND labels_${key} "${label}")
  endforeach()
endforeach()

set(script "")
foreach(encoded IN LISTS cases)
  string(SHA1 key "${encoded}")
  string(REPLACE "@SEMICOLON@" ";" name "${encoded}")
  asmc_catch_spec("${name}" spec)
  set(labels "${MODULE}")
  if(DEFINED labels_${key})
    list(APPEND labels ${labels_${key}})
  endif()
  set(test "${MODULE}: ${name}")
  # bracket arguments keep the name as it is (quotes, parentheses, semicolons)
  string(APPEND script
         "add_test([==[${test}]==] [==[${EXE}]==] [==[${spec}]==] --warn NoTests "
         "--rng-seed 20261214)\n"
         "set_tests_properties([==[${test}]==] PROPERTIES LABELS \"${labels}\" "
         "TIMEOUT ${TIMEOUT} WORKING_DIRECTORY [==[${WORKDIR}]==])\n")
endforeach()
file(WRITE "${OUT}" "${script}")
