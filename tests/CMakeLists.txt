# Unit tests (physics functions on the host), validation (physics through the engine against
# analytic values), e2e (whole runs, determinism, restart, CLI). Slow checks carry the label
# "slow"; CI runs everything.
add_library(hopper_test_support INTERFACE)
target_include_directories(hopper_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hopper_test_support INTERFACE hopper_core GTest::gtest GTest::gtest_main)
target_compile_definitions(hopper_test_support INTERFACE
  HOPPER_EXE="$<TARGET_FILE:hopper>"
  HOPPER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

include(GoogleTest)
function(hopper_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE hopper_test_support)
  add_dependencies(${name} hopper)
  # ctest runs tests side by side: one OpenMP thread each (threads of parallel tests spinning
  # on a small machine starve each other); tests that compare thread counts set them themselves
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABEL}" ENVIRONMENT OMP_NUM_THREADS=1
                       DISCOVERY_TIMEOUT 60)
endfunction()

hopper_test(unit_tests LABEL unit SOURCES
  unit/test_hertz_mindlin.cpp
  unit/test_tangential_history.cpp
  unit/test_walls.cpp
  unit/test_rng.cpp
  unit/test_contact_rows.cpp
  unit/test_ownership_map.cpp
  unit/test_scene.cpp
  unit/test_study.cpp
  unit/test_avalanche_mean.cpp
  unit/test_wall_time_budget.cpp
  unit/test_padded_rows.cpp
  unit/test_compressed_bytes.cpp
  unit/test_study_file.cpp
  unit/test_closed_energy_watchdog.cpp
  unit/test_precision.cpp)
hopper_test(validation_tests LABEL validation SOURCES
  validation/test_impacts.cpp
  validation/test_energy.cpp
  validation/test_contact_mechanics.cpp
  validation/test_chung_ooi.cpp
  validation/test_hard_cases.cpp
  validation/test_rough_floor.cpp)
hopper_test(backend_tests LABEL backend SOURCES
  backend/test_backends.cpp
  backend/test_hard_cases_on_backends.cpp)
if(DEM_SKIP_GPU_TESTS)
  target_compile_definitions(backend_tests PRIVATE HOPPER_SKIP_GPU_TESTS)
endif()
hopper_test(slow_tests LABEL slow SOURCES
  slow/test_static_pile.cpp
  slow/test_janssen.cpp)
hopper_test(e2e_tests LABEL e2e SOURCES
  e2e/test_hopper_run.cpp
  e2e/test_cli.cpp)

# The XDMF sidecar resolves to the snapshot datasets (what ParaView reads): run a tiny scene
# with snapshots, then check the sidecar with h5py.
find_program(DEBIAN_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(DEBIAN_PYTHON3)
  add_test(NAME xdmf_sidecar_opens
           COMMAND ${CMAKE_COMMAND} -DHOPPER=$<TARGET_FILE:hopper> -DPYTHON=${DEBIAN_PYTHON3}
                   -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/xdmf_test
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/xdmf_sidecar.cmake)
  set_tests_properties(xdmf_sidecar_opens PROPERTIES LABELS e2e)
  # each analysis tool against synthetic files with known answers: tests/tools/test_<tool>.py
  # runs tools/<tool> and checks what it recovers
  function(hopper_tool_test name tool)
    add_test(NAME ${name}
             COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_${tool}.py
                     ${PROJECT_SOURCE_DIR}/tools/${tool} ${CMAKE_CURRENT_BINARY_DIR}/tools_${tool})
    set_tests_properties(${name} PROPERTIES LABELS tools)
  endfunction()
  hopper_tool_test(tools_report_recovers_known_answers report)
  hopper_tool_test(tools_invariance_tells_same_from_shifted invariance)  # same vs shifted law
  hopper_tool_test(tools_repose_recovers_crater_angles repose)
  hopper_tool_test(tools_beverloo_recovers_known_law beverloo)  # phi, C, k, the exponent
  hopper_tool_test(tools_trim_run_keeps_what_the_tools_read trim_run)
  # the smoke study end to end, killed with SIGKILL and resumed
  add_test(NAME study_smoke_resume
           COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/e2e/study_resume.py
                   $<TARGET_FILE:hopper> ${PROJECT_SOURCE_DIR}/input/studies/smoke.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/study_resume)
  set_tests_properties(study_smoke_resume PROPERTIES LABELS e2e)
  # replicas dealt out over 2 MPI ranks (each its own pool) give the 1-rank rows
  if(HOPPER_WITH_MPI)
    add_executable(mpi_tests mpi/test_halo_exchange.cpp mpi/test_decomposed_run.cpp)
    target_link_libraries(mpi_tests PRIVATE hopper_test_support)
    if(DEM_SKIP_GPU_TESTS)
      target_compile_definitions(mpi_tests PRIVATE HOPPER_SKIP_GPU_TESTS)
    endif()
    foreach(ranks 1 2 3)
      add_test(NAME mpi_decomposition_${ranks}_ranks
               COMMAND ${MPIEXEC_EXECUTABLE} -n ${ranks} --oversubscribe $<TARGET_FILE:mpi_tests>)
      set_tests_properties(mpi_decomposition_${ranks}_ranks PROPERTIES LABELS mpi PROCESSORS 2
        ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")
    endforeach()
    add_test(NAME mpi_ensemble_over_ranks
             COMMAND ${CMAKE_COMMAND} -DHOPPER=$<TARGET_FILE:hopper> -DPYTHON=${DEBIAN_PYTHON3}
                     -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DSOURCE=${PROJECT_SOURCE_DIR}
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/mpi_ensemble
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/mpi/ensemble_over_ranks.cmake)
    set_tests_properties(mpi_ensemble_over_ranks PROPERTIES LABELS mpi PROCESSORS 2)
    add_test(NAME mpi_files_over_ranks
             COMMAND ${CMAKE_COMMAND} -DHOPPER=$<TARGET_FILE:hopper> -DPYTHON=${DEBIAN_PYTHON3}
                     -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DSOURCE=${PROJECT_SOURCE_DIR}
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/mpi_files
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/mpi/files_over_ranks.cmake)
    set_tests_properties(mpi_files_over_ranks PROPERTIES LABELS mpi PROCESSORS 2)
    add_test(NAME mpi_study_over_ranks
             COMMAND ${CMAKE_COMMAND} -DHOPPER=$<TARGET_FILE:hopper> -DPYTHON=${DEBIAN_PYTHON3}
                     -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DSOURCE=${PROJECT_SOURCE_DIR}
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/mpi_study
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/mpi/study_over_ranks.cmake)
    set_tests_properties(mpi_study_over_ranks PROPERTIES LABELS mpi PROCESSORS 2)
  endif()
endif()
