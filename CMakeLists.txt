cmake_minimum_required(VERSION 3.22)
project(hopper VERSION 0.2.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Options (docs/architecture.md "Build"). An option that is ON and cannot be satisfied is an
# error, never silently dropped.
set(HOPPER_ENABLE_CUDA AUTO CACHE STRING "Build the CUDA backend (cuda/): AUTO (when nvcc is found), ON or OFF")
option(HOPPER_CUDA_FMAD "Let nvcc contract multiply-adds (off: GPU doubles round as the CPU's, bit for bit)" OFF)
# 5 blocks of 128 threads per SM: at most 96 registers for the friction force kernel; unbounded
# it takes 106 (4 blocks) and the pool runs 10 % slower (bench/results/cuda.md)
set(HOPPER_CUDA_FORCES_MIN_BLOCKS 5 CACHE STRING
    "Blocks per SM the force kernel's registers must allow (__launch_bounds__; 0: the compiler's choice)")
option(HOPPER_SKIP_GPU_TESTS "Skip the CUDA backend tests (CI has no GPU); without it they fail when no GPU is found" OFF)
set(HOPPER_ENABLE_MPI AUTO CACHE STRING "Build the MPI Comm (mpi/): AUTO (when found), ON or OFF")
set(HOPPER_ENABLE_METIS AUTO CACHE STRING "METIS graph decomposition (mpi/): AUTO (when found), ON or OFF")
option(HOPPER_BUILD_TESTS "Build the GoogleTest suite" ON)

# CUDA: AUTO builds it when nvcc is found (also at the toolkit's usual place, /usr/local/cuda)
set(HOPPER_WITH_CUDA OFF)
if(NOT HOPPER_ENABLE_CUDA STREQUAL "OFF")
  if(NOT CMAKE_CUDA_COMPILER AND NOT DEFINED ENV{CUDACXX} AND EXISTS /usr/local/cuda/bin/nvcc)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    set(HOPPER_WITH_CUDA ON)
  elseif(NOT HOPPER_ENABLE_CUDA STREQUAL "AUTO")
    message(FATAL_ERROR "HOPPER_ENABLE_CUDA=ON but no CUDA compiler was found; install the CUDA "
                        "toolkit or set CMAKE_CUDA_COMPILER")
  endif()
endif()
if(HOPPER_WITH_CUDA)
  if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)  # the data-centre cards: A100 (80), H100/H200 (90)
    set(CMAKE_CUDA_ARCHITECTURES "80;90")
  endif()
  enable_language(CUDA)
  # CMake before 3.26 knows no C++20 flag for nvcc (12+ has it)
  if(NOT CMAKE_CUDA20_STANDARD_COMPILE_OPTION)
    set(CMAKE_CUDA20_STANDARD_COMPILE_OPTION "-std=c++20")
    set(CMAKE_CUDA20_EXTENSION_COMPILE_OPTION "-std=c++20")
  endif()
  find_package(CUDAToolkit REQUIRED)
endif()
message(STATUS "hopper: CUDA backend ${HOPPER_WITH_CUDA}")
# MPI (Open MPI from Debian): ensembles dealt out over ranks
set(HOPPER_WITH_MPI OFF)
if(NOT HOPPER_ENABLE_MPI STREQUAL "OFF")
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(HOPPER_WITH_MPI ON)
  elseif(NOT HOPPER_ENABLE_MPI STREQUAL "AUTO")
    message(FATAL_ERROR "HOPPER_ENABLE_MPI=ON but MPI was not found; install libopenmpi-dev")
  endif()
endif()
message(STATUS "hopper: MPI ${HOPPER_WITH_MPI}")
# METIS (libmetis-dev) for decomposition: graph
set(HOPPER_WITH_METIS OFF)
if(NOT HOPPER_ENABLE_METIS STREQUAL "OFF")
  find_path(METIS_INCLUDE_DIR metis.h)
  find_library(METIS_LIBRARY metis)
  if(METIS_INCLUDE_DIR AND METIS_LIBRARY)
    set(HOPPER_WITH_METIS ON)
  elseif(NOT HOPPER_ENABLE_METIS STREQUAL "AUTO")
    message(FATAL_ERROR "HOPPER_ENABLE_METIS=ON but METIS was not found; install libmetis-dev")
  endif()
endif()
message(STATUS "hopper: METIS ${HOPPER_WITH_METIS}")

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)

# No contraction of a*b+c into FMA on the host either: the CPU and GPU round alike.
# -fno-math-errno: sqrt is the bare instruction, with no errno branch (the same values).
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wall> $<$<COMPILE_LANGUAGE:CXX>:-Wextra>
                    $<$<COMPILE_LANGUAGE:CXX>:-Wno-unused-parameter>
                    $<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off>
                    $<$<COMPILE_LANGUAGE:CXX>:-fno-math-errno>)

# The core library's sources and settings, once: hopper_core below, and a test build of them
# with an extra particle field (tests/CMakeLists.txt, field_table_tests).
set(HOPPER_CORE_SOURCES
  src/scene/yaml_reader.cpp
  src/scene/scene_loader.cpp
  src/scene/funnel_shape.cpp
  src/scene/rough_floor.cpp
  src/scene/initial_overlaps.cpp
  src/model/features.cpp
  src/model/sim_params.cpp
  src/scene/timestep_analysis.cpp
  src/model/precision_check.cpp
  src/state/particle_store.cpp
  src/state/contact_rows_builder.cpp
  src/cpu/cpu_backend.cpp
  src/cpu/cpu_replica_pool.cpp
  src/cpu/decomposed_cpu_backend.cpp
  src/cpu/half_list.cpp
  src/cpu/pair_lanes.cpp
  src/backends/backend_factory.cpp
  mpi/world_comm.cpp
  src/decomposition/gather_state.cpp
  src/study/study.cpp
  src/study/wall_time_budget.cpp
  src/study/study_cost.cpp
  src/study/study_plan.cpp
  src/io/study_file.cpp
  src/io/study_merge.cpp
  src/sim/pour.cpp
  src/sim/replica_run.cpp
  src/sim/pool_key.cpp
  src/sim/run_limits.cpp
  src/sim/shared_packs.cpp
  src/sim/closed_energy_watchdog.cpp
  src/sim/progress.cpp
  src/sim/replica_cost.cpp
  src/sim/stage_profile.cpp
  src/io/hdf5_handle.cpp
  src/io/results_file.cpp
  src/io/discharge_curve.cpp
  src/io/snapshot_writer.cpp
  src/io/checkpoint.cpp
  src/io/pool_image_file.cpp
  src/io/pack_file.cpp
  src/decomposition/ownership_map.cpp
  src/decomposition/halo_plan.cpp
)
list(TRANSFORM HOPPER_CORE_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/)
# the build's identity (version and source commit), refreshed at every build
set(HOPPER_BUILD_ID_SOURCE ${CMAKE_BINARY_DIR}/generated/build_id.cpp)
add_custom_target(hopper_build_id
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${HOPPER_BUILD_ID_SOURCE}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/build_id.cmake
  BYPRODUCTS ${HOPPER_BUILD_ID_SOURCE}
  COMMENT "hopper: build id")
list(APPEND HOPPER_CORE_SOURCES ${HOPPER_BUILD_ID_SOURCE})
function(hopper_core_library name)
  add_library(${name} STATIC ${HOPPER_CORE_SOURCES})
  add_dependencies(${name} hopper_build_id)
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
  if(HOPPER_WITH_MPI)
    target_sources(${name} PRIVATE ${PROJECT_SOURCE_DIR}/mpi/mpi_comm.cpp)
    target_compile_definitions(${name} PUBLIC HOPPER_WITH_MPI)
    target_link_libraries(${name} PUBLIC MPI::MPI_CXX)
  endif()
  if(HOPPER_WITH_METIS)
    target_include_directories(${name} SYSTEM PRIVATE ${METIS_INCLUDE_DIR})
    target_compile_definitions(${name} PUBLIC HOPPER_WITH_METIS)
    target_link_libraries(${name} PUBLIC ${METIS_LIBRARY})
  endif()
  target_include_directories(${name} SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
  target_link_libraries(${name} PUBLIC OpenMP::OpenMP_CXX yaml-cpp fmt::fmt CLI11::CLI11
                                       ${HDF5_C_LIBRARIES})
endfunction()
hopper_core_library(hopper_core)
if(HOPPER_WITH_CUDA)
  # The CUDA backend: its own object library, linked into hopper_core. nvcc compiles the
  # kernels (.cu, one file per precision mode); the host compiler compiles the engine's host
  # code and the backends (.cpp), which call the kernels through cuda/engine_kernels.hpp.
  add_library(hopper_cuda OBJECT cuda/engine_kernels_double.cu cuda/engine_kernels_mixed.cu
                                 cuda/engine_kernels_float.cu cuda/device_engine_double.cpp
                                 cuda/device_engine_mixed.cpp cuda/device_engine_float.cpp
                                 cuda/cuda_backend.cpp cuda/cuda_replica_pool.cpp
                                 cuda/decomposed_cuda_backend.cpp)
  # the settings of every target that compiles the engine (also the field-table GPU test)
  function(hopper_cuda_settings name)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
    target_compile_definitions(${name} PRIVATE HOPPER_WITH_CUDA
                               HOPPER_FORCES_MIN_BLOCKS=${HOPPER_CUDA_FORCES_MIN_BLOCKS})
    target_link_libraries(${name} PRIVATE CUDA::cudart)
    set_target_properties(${name} PROPERTIES CUDA_STANDARD 20 CUDA_STANDARD_REQUIRED ON)
    if(NOT HOPPER_CUDA_FMAD)
      target_compile_options(${name} PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--fmad=false>)
    endif()
  endfunction()
  hopper_cuda_settings(hopper_cuda)
  target_sources(hopper_core PRIVATE $<TARGET_OBJECTS:hopper_cuda>)
  target_compile_definitions(hopper_core PUBLIC HOPPER_WITH_CUDA)
  target_link_libraries(hopper_core PUBLIC CUDA::cudart)
endif()

# the command line: its commands sit in the program, not in the library the tests link
add_executable(hopper src/app/main.cpp src/app/run_command.cpp src/app/info_command.cpp
               src/app/bench_command.cpp src/app/accuracy_bench.cpp src/app/study_command.cpp
               src/app/merge_command.cpp)
target_link_libraries(hopper PRIVATE hopper_core)

# cmake --install build [--prefix /usr/local]: the program (bin/), the analysis tools with
# their Python modules (share/hopper/tools), the scenes (share/hopper/input), the docs
include(GNUInstallDirs)
install(TARGETS hopper RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
file(GLOB HOPPER_TOOLS LIST_DIRECTORIES false ${PROJECT_SOURCE_DIR}/tools/*)
install(PROGRAMS ${HOPPER_TOOLS} DESTINATION ${CMAKE_INSTALL_DATADIR}/hopper/tools)
install(DIRECTORY input/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hopper/input)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

if(HOPPER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
