# The smoke study in GPU replica pools gives the rows of the same study on the CPU, row for
# row (end reason, avalanche size, steps, every time): a replica's row depends only on its
# scene, seed and index.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(study ${SOURCE}/input/studies/smoke.yaml)
foreach(backend cpu cuda)
  execute_process(COMMAND ${HOPPER} study ${study} --backend ${backend} --quiet --out ${WORK}/${backend}.h5
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the smoke study failed on the ${backend} backend (exit ${rc})")
  endif()
endforeach()
execute_process(COMMAND ${PYTHON} ${SOURCE}/tools/compare_ensembles.py --a ${WORK}/cpu.h5 --b ${WORK}/cuda.h5
                        --names cpu cuda --require-identical RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the GPU pool's rows differ from the CPU's")
endif()
