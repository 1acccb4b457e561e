cmake_minimum_required(VERSION 3.16)
project(ksph LANGUAGES C CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(KSPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(KSPH_BUILD_PERF "Build the benchmarks in perf/" ON)
option(KSPH_SINGLE_PRECISION "Hydro attributes and pair arithmetic in float (positions stay double)" OFF)

# Any Kokkos >= 3.4 found through Kokkos_ROOT / CMAKE_PREFIX_PATH (a user's own
# Kokkos 4.x with CUDA works the same way).
find_package(Kokkos 3.4 REQUIRED)
# Kokkos-Kernels usually sits beside Kokkos: look there too.
find_package(KokkosKernels REQUIRED HINTS ${Kokkos_ROOT} ${Kokkos_DIR}/../../..)
set(_ksph_backends "")
foreach(_b SERIAL OPENMP THREADS CUDA HIP SYCL)
  kokkos_check(DEVICES ${_b} RETURN_VALUE _has)
  if(_has)
    list(APPEND _ksph_backends ${_b})
  endif()
endforeach()
message(STATUS "ksph: Kokkos ${Kokkos_VERSION} from ${Kokkos_DIR}")
message(STATUS "ksph: Kokkos backends: ${_ksph_backends}")

# Ranks: MPI when enabled (the default set-up installs Debian's OpenMPI), else
# one rank. Only src/parallel/*_mpi.cpp name MPI, so the two builds differ in
# those object files.
option(KSPH_ENABLE_MPI "Run on several MPI ranks under mpirun (needs an MPI, e.g. libopenmpi-dev)" ON)
# With MPI every rank writes its own rows of each snapshot where HDF5 was built
# for MPI (Debian: libhdf5-openmpi-dev); with a serial HDF5 rank 0 writes them.
option(KSPH_PARALLEL_HDF5 "With MPI: snapshots written by every rank at once (needs a parallel HDF5)" ON)
# A CUDA-aware MPI reads and writes device memory: messages skip the host copies.
option(KSPH_MPI_DEVICE_BUFFERS "With MPI: hand device buffers to MPI directly (a CUDA-aware MPI)" OFF)
if(KSPH_ENABLE_MPI AND KSPH_PARALLEL_HDF5)
  set(HDF5_PREFER_PARALLEL TRUE)
endif()
find_package(HDF5 REQUIRED COMPONENTS C)
# HDF5 as ksph uses it: a parallel HDF5's headers include mpi.h.
add_library(ksph_hdf5 INTERFACE)
target_link_libraries(ksph_hdf5 INTERFACE HDF5::HDF5)
if(HDF5_IS_PARALLEL)
  find_package(MPI REQUIRED COMPONENTS C)
  target_link_libraries(ksph_hdf5 INTERFACE MPI::MPI_C)
endif()

# Interface target: the solver is header-only templates over Dim and the
# execution space; the executables instantiate them.
add_library(ksph_core INTERFACE)
target_include_directories(ksph_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ksph_core INTERFACE Kokkos::kokkos Kokkos::kokkoskernels)
# g++ vectorises no pair loop while std::sqrt keeps its errno path; the pair
# loops' `omp simd` reductions need -fopenmp-simd (no OpenMP runtime).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(ksph_core INTERFACE -fno-math-errno -fopenmp-simd)
  target_compile_definitions(ksph_core INTERFACE KSPH_OMP_SIMD)
endif()
kokkos_check(DEVICES CUDA RETURN_VALUE _ksph_has_cuda)
option(KSPH_NATIVE "Tune host code for this machine's CPU (-march=native)" ON)
if(KSPH_NATIVE AND NOT _ksph_has_cuda AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # 512-bit registers where the CPU has them (g++ 12 tunes an unknown Zen for 256)
  target_compile_options(ksph_core INTERFACE -march=native -mprefer-vector-width=512)
endif()

if(KSPH_SINGLE_PRECISION)
  target_compile_definitions(ksph_core INTERFACE KSPH_SINGLE_PRECISION)
endif()

find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
target_link_libraries(ksph_core INTERFACE ksph_hdf5)

# Scene-file parsing: toml++ stays in this host-only library (nvcc cannot compile it).
add_library(ksph_scene_doc STATIC src/scene/scene_doc.cpp)
target_include_directories(ksph_scene_doc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ksph_scene_doc PRIVATE tomlplusplus::tomlplusplus)
target_compile_features(ksph_scene_doc PUBLIC cxx_std_17)
if(CMAKE_CXX_COMPILER MATCHES "nvcc_wrapper")
  target_compile_options(ksph_scene_doc PRIVATE --host-only)
endif()
target_link_libraries(ksph_core INTERFACE ksph_scene_doc)

if(KSPH_ENABLE_MPI)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "ksph: KSPH_ENABLE_MPI is ON but no MPI was found: install libopenmpi-dev "
                        "(bash scripts/setup.sh does) or configure with -DKSPH_ENABLE_MPI=OFF")
  endif()
  set(KSPH_HAS_PARALLEL_HDF5 0)
  if(KSPH_PARALLEL_HDF5 AND HDF5_IS_PARALLEL)
    set(KSPH_HAS_PARALLEL_HDF5 1)
    set(_ksph_hdf5_ranks src/parallel/hdf5_ranks_mpi.cpp)
    message(STATUS "ksph: parallel HDF5: every rank writes its rows of each snapshot")
  else()
    set(_ksph_hdf5_ranks src/parallel/hdf5_ranks_none.cpp)
    message(STATUS "ksph: serial HDF5: rank 0 writes each snapshot (install libhdf5-openmpi-dev for parallel writes)")
  endif()
  add_library(ksph_comm STATIC src/parallel/comm_mpi.cpp ${_ksph_hdf5_ranks})
  target_link_libraries(ksph_comm PUBLIC MPI::MPI_CXX)
  if(KSPH_MPI_DEVICE_BUFFERS)
    target_compile_definitions(ksph_comm PUBLIC KSPH_MPI_DEVICE_BUFFERS)
  endif()
  message(STATUS "ksph: MPI ${MPI_CXX_VERSION} (${MPIEXEC_EXECUTABLE})")
else()
  add_library(ksph_comm STATIC src/parallel/comm_serial.cpp src/parallel/hdf5_ranks_none.cpp)
  message(STATUS "ksph: MPI off (one rank)")
endif()
target_link_libraries(ksph_comm PUBLIC ksph_hdf5)
target_include_directories(ksph_comm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(ksph_comm PUBLIC cxx_std_17)
if(CMAKE_CXX_COMPILER MATCHES "nvcc_wrapper")
  target_compile_options(ksph_comm PRIVATE --host-only)
endif()
target_link_libraries(ksph_core INTERFACE ksph_comm)

# The default scene (`ksph run` without a file) is compiled in from inputs/.
set(KSPH_DEFAULT_SCENE ${CMAKE_CURRENT_SOURCE_DIR}/inputs/default.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${KSPH_DEFAULT_SCENE})
file(READ ${KSPH_DEFAULT_SCENE} KSPH_DEFAULT_SCENE_TEXT)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/default_scene.hpp.in
     "#pragma once\n// Generated from inputs/default.toml by CMake.\nnamespace ksph {\ninline constexpr const char* kDefaultSceneText = R\"ksph(${KSPH_DEFAULT_SCENE_TEXT})ksph\";\n}\n")
# copied only when it changed, so a reconfigure does not rebuild ksph
configure_file(${CMAKE_CURRENT_BINARY_DIR}/generated/default_scene.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/app/default_scene.hpp COPYONLY)

set(KSPH_APP_SOURCES src/app/main.cpp src/app/run_1d.cpp src/app/run_2d.cpp src/app/run_3d.cpp)
add_executable(ksph ${KSPH_APP_SOURCES})
target_include_directories(ksph PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(ksph PRIVATE ksph_core CLI11::CLI11)

# The same program in single precision beside the default one, so the tests
# can state what float costs (tests/test_precision.py) and CI compiles both.
option(KSPH_BUILD_FLOAT "Also build ksph_float (hydro in float, positions in double)" ON)
if(KSPH_BUILD_FLOAT AND NOT KSPH_SINGLE_PRECISION)
  add_executable(ksph_float ${KSPH_APP_SOURCES})
  target_include_directories(ksph_float PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_link_libraries(ksph_float PRIVATE ksph_core CLI11::CLI11)
  target_compile_definitions(ksph_float PRIVATE KSPH_SINGLE_PRECISION)
endif()

if(KSPH_BUILD_PERF)
  add_subdirectory(perf)
endif()
if(KSPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

