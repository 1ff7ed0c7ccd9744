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
# GPU tests run in a CUDA build unless HOPPER_SKIP_GPU_TESTS is on; they carry the label `gpu`
# (`ctest -L gpu` on a GPU machine) and fail, not skip, when the GPU gives a wrong answer or
# when there is no GPU.
set(HOPPER_GPU_TESTS OFF)
if(HOPPER_WITH_CUDA AND NOT HOPPER_SKIP_GPU_TESTS)
  set(HOPPER_GPU_TESTS ON)
endif()
function(hopper_test name)
  cmake_parse_arguments(T "PER_BACKEND" "LABEL" "SOURCES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE hopper_test_support)
  add_dependencies(${name} hopper)
  # ctest runs tests side by side: one OpenMP thread each (threads of parallel tests spinning
  # on a small machine starve each other); tests that compare thread counts set them themselves
  if(T_PER_BACKEND AND HOPPER_GPU_TESTS)  # the CUDA instances (suffix /cuda) are GPU tests
    gtest_discover_tests(${name} TEST_FILTER "*/cpu" PROPERTIES LABELS "${T_LABEL}"
                         ENVIRONMENT OMP_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)
    gtest_discover_tests(${name} TEST_FILTER "*/cuda" PROPERTIES LABELS "${T_LABEL};gpu"
                         ENVIRONMENT OMP_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABEL}" ENVIRONMENT OMP_NUM_THREADS=1
                         DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

hopper_test(unit_tests LABEL unit SOURCES
  unit/test_hertz_mindlin.cpp
  unit/test_tangential_history.cpp
  unit/test_walls.cpp
  unit/test_rng.cpp
  unit/test_contact_rows.cpp
  unit/test_half_list.cpp
  unit/test_simd_real.cpp
  unit/test_ownership_map.cpp
  unit/test_scene.cpp
  unit/test_study.cpp
  unit/test_avalanche_mean.cpp
  unit/test_wall_time_budget.cpp
  unit/test_padded_rows.cpp
  unit/test_compressed_bytes.cpp
  unit/test_study_file.cpp
  unit/test_closed_energy_watchdog.cpp
  unit/test_precision.cpp
  unit/test_stage_machine.cpp
  unit/test_pack_file.cpp)
hopper_test(validation_tests LABEL validation SOURCES
  validation/test_impacts.cpp
  validation/test_energy.cpp
  validation/test_contact_mechanics.cpp
  validation/test_chung_ooi.cpp
  validation/test_hard_cases.cpp
  validation/test_rough_floor.cpp
  validation/test_baffle.cpp)
hopper_test(backend_tests PER_BACKEND LABEL backend SOURCES
  backend/test_backends.cpp
  backend/test_hard_cases_on_backends.cpp)
if(HOPPER_SKIP_GPU_TESTS)
  target_compile_definitions(backend_tests PRIVATE HOPPER_SKIP_GPU_TESTS)
endif()
hopper_test(slow_tests LABEL slow SOURCES
  slow/test_static_pile.cpp
  slow/test_janssen.cpp)
hopper_test(e2e_tests LABEL e2e SOURCES
  e2e/test_hopper_run.cpp
  e2e/test_cli.cpp)

# The field table: the core library built again with one more particle field
# (field_table/tagged_field.hpp, included ahead of every file) and tests that follow that
# field through every path a particle takes; on 2 ranks when MPI is there, on the GPU as a
# GPU test.
hopper_core_library(hopper_core_tagged)
target_compile_options(hopper_core_tagged PUBLIC
  "SHELL:-include ${CMAKE_CURRENT_SOURCE_DIR}/field_table/tagged_field.hpp")
add_library(hopper_tagged_test_support INTERFACE)
target_include_directories(hopper_tagged_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hopper_tagged_test_support INTERFACE hopper_core_tagged GTest::gtest
                      GTest::gtest_main)
add_executable(field_table_tests field_table/test_field_table.cpp)
target_link_libraries(field_table_tests PRIVATE hopper_tagged_test_support)
gtest_discover_tests(field_table_tests PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1
                     DISCOVERY_TIMEOUT 60)
if(HOPPER_WITH_MPI)
  add_test(NAME field_table_2_ranks
           COMMAND ${MPIEXEC_EXECUTABLE} -n 2 --oversubscribe $<TARGET_FILE:field_table_tests>
                   --gtest_filter=*Decomposed*)
  set_tests_properties(field_table_2_ranks PROPERTIES LABELS mpi PROCESSORS 2
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")
endif()
if(HOPPER_GPU_TESTS)
  add_executable(field_table_gpu_tests field_table/test_field_table_gpu.cpp
                                       field_table/tagged_engine.cpp
                                       field_table/tagged_engine_kernels.cu)
  hopper_cuda_settings(field_table_gpu_tests)
  target_link_libraries(field_table_gpu_tests PRIVATE hopper_tagged_test_support)
  gtest_discover_tests(field_table_gpu_tests PROPERTIES LABELS gpu DISCOVERY_TIMEOUT 60)
endif()

# Python 3 with numpy, scipy and h5py (ci/install_deps.sh adds matplotlib and PyYAML for the
# tools) runs the tool tests and the tests that read results files: the first python3 that
# imports them, Debian's /usr/bin/python3 before the PATH's. Without one those tests are not
# registered, and configuring says so.
find_program(HOPPER_PYTHON_DEBIAN python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(HOPPER_PYTHON_ON_PATH python3)
set(HOPPER_PYTHON "")
foreach(py ${HOPPER_PYTHON_DEBIAN} ${HOPPER_PYTHON_ON_PATH})
  if(NOT HOPPER_PYTHON)
    execute_process(COMMAND ${py} -c "import numpy, scipy, h5py" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)
      set(HOPPER_PYTHON ${py})
    endif()
  endif()
endforeach()
if(NOT HOPPER_PYTHON)
  message(WARNING "hopper: no python3 with numpy, scipy and h5py; the tool and results-file tests are not registered")
endif()

# The decomposition on 1, 2 and 3 MPI ranks (C++ only)
if(HOPPER_WITH_MPI)
  add_executable(mpi_tests mpi/test_halo_exchange.cpp mpi/test_decomposed_run.cpp)
  target_link_libraries(mpi_tests PRIVATE hopper_test_support)
  if(HOPPER_SKIP_GPU_TESTS)
    target_compile_definitions(mpi_tests PRIVATE HOPPER_SKIP_GPU_TESTS)
  endif()
  foreach(ranks 1 2 3)
    add_test(NAME mpi_decomposition_${ranks}_ranks
             COMMAND ${MPIEXEC_EXECUTABLE} -n ${ranks} --oversubscribe $<TARGET_FILE:mpi_tests>)
    set_tests_properties(mpi_decomposition_${ranks}_ranks PROPERTIES LABELS mpi PROCESSORS 2
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")
  endforeach()
  if(HOPPER_GPU_TESTS)  # the decomposition's GPU tests on 2 ranks sharing the GPU
    add_test(NAME gpu_decomposition_2_ranks
             COMMAND ${MPIEXEC_EXECUTABLE} -n 2 --oversubscribe $<TARGET_FILE:mpi_tests> --gtest_filter=*Gpu*)
    set_tests_properties(gpu_decomposition_2_ranks PROPERTIES LABELS gpu PROCESSORS 2
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")
  endif()
endif()

# A test that runs the program and checks what it wrote with Python: NAME, LABEL, the cmake
# script under tests/, then extra -D definitions.
function(hopper_script_test name label script)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DHOPPER=$<TARGET_FILE:hopper> -DPYTHON=${HOPPER_PYTHON}
                   -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DSOURCE=${PROJECT_SOURCE_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${name} ${ARGN}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/${script})
  set_tests_properties(${name} PROPERTIES LABELS "${label}")
endfunction()

if(HOPPER_PYTHON)
  # the XDMF sidecar resolves to the snapshot datasets (what ParaView reads)
  hopper_script_test(xdmf_sidecar_opens e2e e2e/xdmf_sidecar.cmake)
  # each analysis tool against synthetic files with known answers: tests/tools/test_<tool>.py
  # runs tools/<tool> and checks what it recovers
  function(hopper_tool_test name tool)
    add_test(NAME ${name}
             COMMAND ${HOPPER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_${tool}.py
                     ${PROJECT_SOURCE_DIR}/tools/${tool} ${CMAKE_CURRENT_BINARY_DIR}/tools_${tool})
    set_tests_properties(${name} PROPERTIES LABELS tools)
  endfunction()
  hopper_tool_test(tools_report_recovers_known_answers report)
  hopper_tool_test(tools_invariance_tells_same_from_shifted invariance)  # same vs shifted law
  hopper_tool_test(tools_repose_recovers_crater_angles repose)
  hopper_tool_test(tools_beverloo_recovers_known_law beverloo)  # phi, C, k, the exponent
  hopper_tool_test(tools_trim_run_keeps_what_the_tools_read trim_run)
  hopper_tool_test(tools_render_draws_the_grains_where_they_are render)
  hopper_tool_test(tools_packing_counts_a_known_lattice packing)
  hopper_tool_test(tools_time_limit_recensors_as_a_shorter_limit_would time_limit)
  hopper_tool_test(tools_ladder_picks_the_softest_agreeing_setting ladder)
  # a hopper pack as a LIGGGHTS data file and deck, read back by hopper exactly
  add_test(NAME tools_to_liggghts_round_trips_a_pack
           COMMAND ${HOPPER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_to_liggghts.py
                   ${PROJECT_SOURCE_DIR}/tools/to_liggghts $<TARGET_FILE:hopper> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/tools_to_liggghts)
  set_tests_properties(tools_to_liggghts_round_trips_a_pack PROPERTIES LABELS tools)
  # a LIGGGHTS dump judged by hopper's clog rules, and the two codes' rows compared
  add_test(NAME tools_cross_code_counts_known_runs
           COMMAND ${HOPPER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_cross_code.py
                   ${PROJECT_SOURCE_DIR}/tools ${CMAKE_CURRENT_BINARY_DIR}/tools_cross_code)
  set_tests_properties(tools_cross_code_counts_known_runs PROPERTIES LABELS tools)
  # the two-population model: known parameters recovered, verdicts, a broken estimator caught
  add_test(NAME tools_resampling_keeps_the_pairing
           COMMAND ${HOPPER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_resampling.py ${PROJECT_SOURCE_DIR}/tools)
  set_tests_properties(tools_resampling_keeps_the_pairing PROPERTIES LABELS tools)
  add_test(NAME tools_mixture_recovers_known_populations
           COMMAND ${HOPPER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_mixture.py
                   ${PROJECT_SOURCE_DIR}/tools/report ${CMAKE_CURRENT_BINARY_DIR}/tools_mixture)
  # 3-5 minutes alone; the headroom is for a machine busy with other tests
  set_tests_properties(tools_mixture_recovers_known_populations PROPERTIES LABELS tools TIMEOUT 1800)
  # every `<page>.md "<section>"` reference names a heading or bold title of that page
  add_test(NAME docs_section_references_resolve
           COMMAND ${HOPPER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/section_references.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs_section_references_resolve PROPERTIES LABELS tools)
  # the smoke study end to end, killed with SIGKILL and resumed
  add_test(NAME study_smoke_resume
           COMMAND ${HOPPER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/e2e/study_resume.py
                   $<TARGET_FILE:hopper> ${PROJECT_SOURCE_DIR}/input/studies/smoke.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/study_resume)
  set_tests_properties(study_smoke_resume PROPERTIES LABELS e2e)
  # the smoke study as 3 shards, merged: the rows of the whole run; what merge refuses
  add_test(NAME study_shards_merge_to_the_whole_run
           COMMAND ${HOPPER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/e2e/study_shards.py
                   $<TARGET_FILE:hopper> ${PROJECT_SOURCE_DIR}/input/studies/smoke.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/study_shards)
  set_tests_properties(study_shards_merge_to_the_whole_run PROPERTIES LABELS e2e)
  # the Slurm recipe (tools/batch): syntax, a dry run under stand-in commands, real shards merged
  add_test(NAME batch_scripts_run_shards_and_merge
           COMMAND ${HOPPER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/e2e/batch_scripts.py
                   $<TARGET_FILE:hopper> ${PROJECT_SOURCE_DIR}/input/studies/smoke.yaml
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/batch_scripts)
  set_tests_properties(batch_scripts_run_shards_and_merge PROPERTIES LABELS e2e)
  if(HOPPER_WITH_MPI)
    # replicas dealt out over 2 ranks (each its own pool), rank files, a study over ranks
    hopper_script_test(mpi_ensemble_over_ranks mpi mpi/ensemble_over_ranks.cmake)
    hopper_script_test(mpi_files_over_ranks mpi mpi/files_over_ranks.cmake)
    hopper_script_test(mpi_study_over_ranks mpi mpi/study_over_ranks.cmake)
    set_tests_properties(mpi_ensemble_over_ranks mpi_files_over_ranks mpi_study_over_ranks PROPERTIES PROCESSORS 2)
  endif()
  if(HOPPER_GPU_TESTS)
    # the GPU pool's study rows against the CPU's, row for row
    hopper_script_test(gpu_study_rows_equal_the_cpu_rows gpu gpu/study_rows_on_gpu.cmake)
    if(HOPPER_WITH_MPI)  # one scene split over 2 GPU ranks against one CPU rank
      hopper_script_test(gpu_split_run_equals_the_cpu_run gpu gpu/split_run_on_gpu.cmake)
      set_tests_properties(gpu_split_run_equals_the_cpu_run PROPERTIES PROCESSORS 2)
    endif()
  endif()
endif()

# compute-sanitizer over the short CUDA backend tests: memcheck (out-of-bounds and misaligned
# accesses, leaks) and racecheck (shared-memory races; slow, so fewer steps)
if(HOPPER_GPU_TESTS)
  find_program(COMPUTE_SANITIZER compute-sanitizer PATHS ${CUDAToolkit_BIN_DIR} /usr/local/cuda/bin)
  if(COMPUTE_SANITIZER)
    add_test(NAME gpu_memcheck
             COMMAND ${COMPUTE_SANITIZER} --tool memcheck --error-exitcode 9 $<TARGET_FILE:backend_tests>
                     --gtest_filter=*ShortRun*/cuda:*Stored*/cuda:*RoughFloor*/cuda)
    set_tests_properties(gpu_memcheck PROPERTIES LABELS "gpu;sanitizer" ENVIRONMENT HOPPER_TEST_STEPS=2000)
    add_test(NAME gpu_racecheck
             COMMAND ${COMPUTE_SANITIZER} --tool racecheck --error-exitcode 9 $<TARGET_FILE:backend_tests>
                     --gtest_filter=*ShortRun*/cuda)
    set_tests_properties(gpu_racecheck PROPERTIES LABELS "gpu;sanitizer" ENVIRONMENT HOPPER_TEST_STEPS=200)
  endif()
endif()
