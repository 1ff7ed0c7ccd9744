# Replicas dealt out over 2 MPI ranks give the same result rows as on 1 rank: run 4 replicas of
# the tiny hopper both ways, then compare the rows (all fields but the wall time) by replica.
set(scene ${SOURCE}/input/test_tiny_hopper.yaml)
file(MAKE_DIRECTORY ${WORK})
set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
set(ENV{OMP_NUM_THREADS} 1)
execute_process(COMMAND ${HOPPER} run ${scene} --replicas 4 --threads 1 --quiet --overwrite
                        --out ${WORK}/one_rank.h5 RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "1-rank run failed (${rc})")
endif()
execute_process(COMMAND ${MPIEXEC} -n 2 --oversubscribe ${HOPPER} run ${scene} --replicas 4
                        --threads 1 --quiet --overwrite --out ${WORK}/two_ranks.h5
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "2-rank run failed (${rc})")
endif()
execute_process(COMMAND ${PYTHON} -c "
import h5py, sys
def rows(p):
    r = h5py.File(p, 'r')['results'][...]
    return {int(x['replica']): tuple(x[n] for n in r.dtype.names if n != 'wall_seconds') for x in r}
a, b = rows(sys.argv[1]), rows(sys.argv[2])
assert sorted(a) == [0, 1, 2, 3], sorted(a)
assert a == b, (a, b)
print('4 replicas: identical rows on 1 and 2 ranks')
" ${WORK}/one_rank.h5 ${WORK}/two_ranks.h5 RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the rows differ between 1 and 2 ranks")
endif()
