cmake_minimum_required(VERSION 3.22)
project(hopper VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Options (docs/architecture.md "Build"). An option that is ON and cannot be satisfied is an
# error, never silently dropped.
option(DEM_ENABLE_CUDA "Build the CUDA backend (cuda/)" OFF)
option(DEM_ENABLE_MPI "Build the MPI Comm and domain decomposition (mpi/)" OFF)
option(DEM_ENABLE_HDF5 "HDF5 results, snapshots and checkpoints" ON)
option(DEM_ENABLE_METIS "METIS graph decomposition (mpi/)" OFF)
option(DEM_BUILD_TESTS "Build the GoogleTest suite" ON)

if(DEM_ENABLE_CUDA)
  message(FATAL_ERROR "DEM_ENABLE_CUDA=ON: the CUDA backend is not part of this version yet "
                      "(cuda/README.md); configure with -DDEM_ENABLE_CUDA=OFF")
endif()
if(DEM_ENABLE_MPI OR DEM_ENABLE_METIS)
  message(FATAL_ERROR "DEM_ENABLE_MPI/DEM_ENABLE_METIS=ON: the MPI decomposition is not part of "
                      "this version yet (mpi/README.md); configure with them OFF")
endif()
if(NOT DEM_ENABLE_HDF5)
  message(FATAL_ERROR "DEM_ENABLE_HDF5=OFF: results, snapshots and checkpoints are HDF5 files; "
                      "install libhdf5-dev and leave the option ON")
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

add_library(hopper_core STATIC
  src/scene/yaml_reader.cpp
  src/scene/scene_loader.cpp
  src/scene/funnel_shape.cpp
  src/model/features.cpp
  src/model/sim_params.cpp
  src/model/timestep_analysis.cpp
  src/state/particle_store.cpp
  src/cpu/contact_rows_builder.cpp
  src/cpu/cpu_backend.cpp
  src/sim/pour.cpp
  src/sim/replica_run.cpp
  src/sim/progress.cpp
  src/io/hdf5_handle.cpp
  src/io/results_file.cpp
  src/io/snapshot_writer.cpp
  src/io/checkpoint.cpp
  src/app/run_command.cpp
  src/app/info_command.cpp
  src/app/bench_command.cpp
)
target_include_directories(hopper_core PUBLIC src)
target_compile_definitions(hopper_core PUBLIC HOPPER_VERSION="${PROJECT_VERSION}")
target_include_directories(hopper_core SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(hopper_core PUBLIC OpenMP::OpenMP_CXX yaml-cpp fmt::fmt CLI11::CLI11
                                         ${HDF5_C_LIBRARIES})

add_executable(hopper src/app/main.cpp)
target_link_libraries(hopper PRIVATE hopper_core)

if(DEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
