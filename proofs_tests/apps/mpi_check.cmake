# ctest mpi_2_ranks: `asmc check`, `asmc sweep`, `asmc singularity map` and `asmc verify` on
# 2 MPI ranks write the same files as on 1 rank (docs/check.md "Threads, MPI, interruption").
# Run by ctest with -DASMC, -DMPIEXEC, -DSRC, -DWORK.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(suite ${SRC}/scenarios/suites/tss_smc_reaching.toml)
set(sweep ${SRC}/scenarios/suites/tss_chattering_vs_h.toml)
set(map ${SRC}/scenarios/singularity/semi_regular_yaw.toml)
set(problem ${SRC}/scenarios/verify/double_integrator_gain.toml)
function(run expected)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expected)
    message(FATAL_ERROR "exit ${rc}, expected ${expected}: ${ARGN}\n${out}\n${err}")
  endif()
endfunction()
set(mpi ${MPIEXEC} --allow-run-as-root --oversubscribe -n 2)
set(small_map --set "singularity.map.points=[41,61]")
run(0 ${ASMC} check ${suite} --out ${WORK}/check1 --threads 1)
run(0 ${mpi} ${ASMC} check ${suite} --out ${WORK}/check2 --threads 1)
# interrupted on 2 ranks (the hook raises SIGINT on each rank at its 3rd finished case), then
# resumed on 2 ranks of 2 threads: the cases dealt but not started stay for --resume
run(130 ${CMAKE_COMMAND} -E env ASMC_TEST_INTERRUPT_AFTER=3
    ${mpi} -x ASMC_TEST_INTERRUPT_AFTER ${ASMC} check ${suite} --out ${WORK}/check3 --threads 1)
if(NOT EXISTS ${WORK}/check3/checkpoint.json)
  message(FATAL_ERROR "an interrupted run on 2 ranks left no checkpoint")
endif()
run(0 ${mpi} ${ASMC} check ${suite} --out ${WORK}/check3 --threads 2 --resume)
# SIGUSR1 to mpirun, which forwards it to both ranks at once (SIGINT/SIGTERM it answers
# itself, SIGKILL 2 s later): a clean stop with a partial report and a checkpoint, then
# --resume completes it. Sent 0.5 s after rank 0 has made its staging folder (both ranks
# have read the suite and set their handlers by then).
file(WRITE ${WORK}/usr1.sh [=[
out=$1
shift
"$@" --out "$out" &
p=$!
while [ -z "$(ls -A "$out" 2>/dev/null)" ]; do sleep 0.05; done
sleep 0.5
kill -USR1 $p
wait $p
]=])
run(130 sh ${WORK}/usr1.sh ${WORK}/check4 ${mpi} ${ASMC} check ${suite} --set cases=240
    --threads 1)
file(READ ${WORK}/check4/report.json text)
string(JSON status GET "${text}" status)
string(JSON finished GET "${text}" completed_cases)
if(NOT status STREQUAL "partial" OR finished GREATER_EQUAL 240 OR
   NOT EXISTS ${WORK}/check4/checkpoint.json)
  message(FATAL_ERROR "SIGUSR1 on 2 ranks: status ${status}, ${finished} of 240 cases")
endif()
run(0 ${mpi} ${ASMC} check ${suite} --set cases=240 --out ${WORK}/check4 --threads 1 --resume)
file(READ ${WORK}/check4/report.json text)
string(JSON finished GET "${text}" completed_cases)
if(NOT finished EQUAL 240 OR EXISTS ${WORK}/check4/checkpoint.json)
  message(FATAL_ERROR "resumed after SIGUSR1: ${finished} of 240 cases")
endif()
run(0 ${ASMC} sweep ${sweep} --out ${WORK}/sweep1 --threads 2)
# an input error in one run (rho < 0 in run 8), on whichever rank computes it: exit 2 with
# the run's message on rank 0, as on one rank
file(WRITE ${WORK}/bad_sweep.toml
     "name = \"bad\"\nscenario = \"${SRC}/scenarios/chapter5/tss_5_1_1_smc.toml\"\n"
     "method = \"grid\"\nset = [\"sim.t_end=0.2\"]\nmetrics = [\"sigma_rms\"]\n"
     "[[parameter]]\nkey = \"controller.rho\"\nvalues = [5, 4, 3, 2, 1, 2, 3, 4, -1, 3, 4]\n")
execute_process(COMMAND ${mpi} ${ASMC} sweep ${WORK}/bad_sweep.toml --out ${WORK}/bad --threads 1
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "run 8: .*controller.rho")
  message(FATAL_ERROR "an input error on 2 ranks: exit ${rc}, expected 2 naming run 8\n${err}")
endif()
run(0 ${mpi} ${ASMC} sweep ${sweep} --out ${WORK}/sweep2 --threads 1)
run(0 ${ASMC} singularity map ${map} ${small_map} --out ${WORK}/map1 --threads 2)
run(0 ${mpi} ${ASMC} singularity map ${map} ${small_map} --out ${WORK}/map2 --threads 1)
run(1 ${ASMC} verify ${problem} --out ${WORK}/verify1 --threads 2)
run(1 ${mpi} ${ASMC} verify ${problem} --out ${WORK}/verify2 --threads 1)
# report.json of verify: all but its wall time, thread count and --out folder must agree
foreach(dir verify1 verify2)
  file(READ ${WORK}/${dir}/report.json text)
  string(JSON text REMOVE "${text}" counters seconds)
  string(JSON text REMOVE "${text}" settings threads)
  string(JSON text REMOVE "${text}" replay scenario)
  string(JSON text REMOVE "${text}" replay command)
  file(WRITE ${WORK}/${dir}/report-untimed.json "${text}")
endforeach()
foreach(pair "check1;check2;report.json" "check1;check2;cases.csv" "check1;check2;report.md"
             "check1;check3;report.json" "check1;check3;cases.csv" "check1;check3;report.md"
             "sweep1;sweep2;metrics.csv" "sweep1;sweep2;report.json"
             "map1;map2;map.csv" "map1;map2;locus.csv" "map1;map2;coordinate_locus.csv"
             "map1;map2;summary.json" "verify1;verify2;paving.dat"
             "verify1;verify2;replay.toml" "verify1;verify2;report-untimed.json")
  list(GET pair 0 a)
  list(GET pair 1 b)
  list(GET pair 2 f)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/${a}/${f} ${WORK}/${b}/${f}
                  RESULT_VARIABLE differ)
  if(NOT differ EQUAL 0)
    message(FATAL_ERROR "${f} differs between 1 and 2 MPI ranks (${a} vs ${b})")
  endif()
endforeach()
# .asmc-outputs is the list of files the command owns (docs/trust.md), not scratch
file(GLOB left ${WORK}/verify2/.asmc-partial-*)
if(left)
  message(FATAL_ERROR "a rank left scratch files: ${left}")
endif()
message(STATUS "1 and 2 MPI ranks: identical outputs (check, sweep, singularity map, verify)")
