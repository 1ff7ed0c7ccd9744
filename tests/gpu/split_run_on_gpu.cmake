# One scene split over 2 MPI ranks, each with the GPU backend (both ranks share the one GPU),
# gives the row of the same scene on one CPU rank: the tiny hopper as a lattice pile, 10 ms of
# settling and at most 20 ms of discharge, so that grains migrate between the slabs.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
set(ENV{OMP_NUM_THREADS} 2)
file(READ ${SOURCE}/input/test_tiny_hopper.yaml scene)
string(REPLACE "  height: 16 d" "  mode: lattice\n  height: 16 d" scene "${scene}")
string(REPLACE "max_time: 0.3" "max_time: 0.01" scene "${scene}")
string(REPLACE "time_limit: 1.0" "time_limit: 0.02" scene "${scene}")
string(REPLACE "clog_window: 0.1" "clog_window: 0.005\n  rest_window: 0.0025" scene "${scene}")
file(WRITE ${WORK}/split.yaml "${scene}")
execute_process(COMMAND ${HOPPER} run ${WORK}/split.yaml --out ${WORK}/cpu.h5 --quiet RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the 1-rank CPU run failed (exit ${rc})")
endif()
execute_process(COMMAND ${MPIEXEC} -n 2 --oversubscribe ${HOPPER} run ${WORK}/split.yaml --backend cuda
                        --out ${WORK}/cuda2.h5 --quiet RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the 2-rank GPU run failed (exit ${rc})")
endif()
execute_process(COMMAND ${PYTHON} ${SOURCE}/tools/compare_ensembles.py --a ${WORK}/cpu.h5 --b ${WORK}/cuda2.h5
                        --names "cpu 1 rank" "cuda 2 ranks" --require-identical RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the 2-rank GPU run's row differs from the 1-rank CPU run's")
endif()
