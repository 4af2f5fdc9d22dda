# fuzz/: one fuzz target per reader of user text (docs/trust.md, "Fuzzing").
#  - ASMC_FUZZ (preset `fuzz`, clang): fuzz_<target>, libFuzzer's main (scripts/fuzz.sh).
#  - otherwise, with the tests: replay_<target>, the same target with a plain main that
#    replays the seed corpus and the regression inputs once (ctest label `fuzz`; under the
#    `asan` preset also with the sanitizers, scripts/sanitize.sh).
set(ASMC_FUZZ_TARGETS formula set_override scenario)
set(fuzz_formula_deps asmc::expr)
set(fuzz_set_override_deps asmc_app_toml)
set(fuzz_scenario_deps asmc::app_support)
# what each replay reads: checked-in seeds, the scenario files, the regression inputs
set(regressions ${PROJECT_SOURCE_DIR}/proofs_tests/fuzz)
set(fuzz_formula_replay ${CMAKE_CURRENT_SOURCE_DIR}/seeds/formula ${regressions}/formula)
set(fuzz_set_override_replay ${CMAKE_CURRENT_SOURCE_DIR}/seeds/set_override
                             ${regressions}/set_override)
set(fuzz_scenario_replay ${PROJECT_SOURCE_DIR}/scenarios ${regressions}/scenario)

foreach(target IN LISTS ASMC_FUZZ_TARGETS)
  if(ASMC_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      message(FATAL_ERROR "ASMC_FUZZ needs clang (libFuzzer): use the preset `fuzz`")
    endif()
    set(exe fuzz_${target})
    add_executable(${exe} fuzz_${target}.cpp)
    target_compile_options(${exe} PRIVATE -fsanitize=fuzzer)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  elseif(ASMC_BUILD_TESTS)
    set(exe replay_${target})
    add_executable(${exe} fuzz_${target}.cpp replay_main.cpp)
    add_test(NAME "fuzz: replay ${target}" COMMAND ${exe} ${fuzz_${target}_replay})
    set_tests_properties("fuzz: replay ${target}" PROPERTIES LABELS fuzz TIMEOUT 600)
  else()
    continue()
  endif()
  target_link_libraries(${exe} PRIVATE ${fuzz_${target}_deps})
  asmc_project_flags(${exe})
endforeach()
