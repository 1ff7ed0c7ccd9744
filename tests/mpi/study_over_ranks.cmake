# A study over 2 MPI ranks (replicas dealt out by index, each rank its own pool and journal)
# gives the rows of the 1-rank study.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
set(ENV{OMP_NUM_THREADS} 1)
set(study ${SOURCE}/input/studies/smoke.yaml)
execute_process(COMMAND ${HOPPER} study ${study} --quiet --threads 1 --out ${WORK}/one.h5 RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "1-rank study failed (${rc})")
endif()
execute_process(COMMAND ${MPIEXEC} -n 2 --oversubscribe ${HOPPER} study ${study} --quiet --threads 1
                        --out ${WORK}/two.h5 RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "2-rank study failed (${rc})")
endif()
execute_process(COMMAND ${PYTHON} -c "
import glob, h5py, sys
rows = lambda p: [tuple(x[n] for n in x.dtype.names if n != 'wall_seconds') for x in h5py.File(p, 'r')['results'][...]]
a, b = rows(sys.argv[1]), rows(sys.argv[2])
assert len(a) == 6 and a == b, (a, b)
assert not glob.glob(sys.argv[2] + '.rank*.journal'), 'journals left behind'
print('smoke study: the 6 rows of 2 ranks equal those of 1 rank')
" ${WORK}/one.h5 ${WORK}/two.h5 RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the study's rows differ between 1 and 2 ranks")
endif()
