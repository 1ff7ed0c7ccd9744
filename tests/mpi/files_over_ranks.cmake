# Snapshots and checkpoints of a run over ranks hold the whole scene in id order, whatever the
# rank count: the tiny hopper (pour, then 50 ms of settling) with snapshots and checkpoints on 1
# and on 2 ranks gives identical snapshot datasets; a restart on 1 rank from the 2-rank
# checkpoint gives the uninterrupted run's row.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(READ ${SOURCE}/input/test_tiny_hopper.yaml scene)
string(REPLACE "  check_every: 100" "  check_every: 100\n  snapshot_every: 10000" scene "${scene}")
string(REPLACE "  max_time: 0.3" "  max_time: 0.05" scene "${scene}")
file(WRITE ${WORK}/files.yaml "${scene}stages: [pour, settle]\n")
set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
set(ENV{OMP_NUM_THREADS} 1)
set(run ${HOPPER} run ${WORK}/files.yaml --threads 1 --quiet --checkpoint-every 10000)
execute_process(COMMAND ${run} --out ${WORK}/one.h5 RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "1-rank run failed (${rc})")
endif()
execute_process(COMMAND ${MPIEXEC} -n 2 --oversubscribe ${run} --out ${WORK}/two.h5 RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "2-rank run failed (${rc})")
endif()
execute_process(COMMAND ${run} --out ${WORK}/two.h5 --restart ${WORK}/two.checkpoint.h5
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "restart on 1 rank from the 2-rank checkpoint failed (${rc})")
endif()
execute_process(COMMAND ${PYTHON} -c "
import h5py, sys
one, two = h5py.File(sys.argv[1], 'r'), h5py.File(sys.argv[2], 'r')
steps = sorted(one['snapshots'], key=int)
assert len(steps) >= 2, steps
assert steps == sorted(two['snapshots'], key=int), (steps, list(two['snapshots']))
for s in steps:
    for name in one['snapshots'][s]:
        a, b = one['snapshots'][s][name][...], two['snapshots'][s][name][...]
        assert a.shape == b.shape and a.tobytes() == b.tobytes(), (s, name)
rows = lambda f: [tuple(r[n] for n in r.dtype.names if n != 'wall_seconds') for r in f['results'][...]]
r1, r2 = rows(one), rows(two)
assert len(r1) == 1 and len(r2) == 2, (r1, r2)
assert r2[0] == r1[0] and r2[1] == r1[0], (r1, r2)
print(f'{len(steps)} snapshots identical on 1 and 2 ranks; 1-rank restart from the 2-rank '
      'checkpoint gives the same row')
" ${WORK}/one.h5 ${WORK}/two.h5 RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "snapshots or rows differ between 1 and 2 ranks")
endif()
