# runout: Eulerian-Lagrangian (material point) simulation of rock avalanches and granular flows.
# One build; every dependency is a Debian 12 package (see README.md and .ci/setup).
cmake_minimum_required(VERSION 3.25)
project(runout VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)  # Debian's Kokkos (inside Trilinos) refuses GNU extensions
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RUNOUT_BUILD_TESTS "Build the test suite" ON)
option(RUNOUT_BUILD_BENCHMARKS "Build the Google Benchmark kernels" ON)
option(RUNOUT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# Undefined behaviour must stop the program (a signal or non-zero status the fuzzer sees), not
# just print and go on: hence -fno-sanitize-recover, in both the compile and the link flags.
if(RUNOUT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Tpetra REQUIRED)
find_package(Belos REQUIRED)
find_package(Ifpack2 REQUIRED)
find_package(GDAL REQUIRED)
# Trilinos (Belos) links the OpenMPI build of HDF5; use the same one so that only one HDF5 is loaded.
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOImage RenderingFreeType)
find_package(toml11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_library(runout_trilinos INTERFACE)
target_include_directories(runout_trilinos SYSTEM INTERFACE ${Tpetra_INCLUDE_DIRS} ${Tpetra_TPL_INCLUDE_DIRS}
                           ${Belos_TPL_INCLUDE_DIRS} ${Ifpack2_TPL_INCLUDE_DIRS})
target_link_libraries(runout_trilinos INTERFACE ${Ifpack2_LIBRARIES} ${Belos_LIBRARIES} ${Tpetra_LIBRARIES}
                      ${Ifpack2_TPL_LIBRARIES} ${Belos_TPL_LIBRARIES} ${Tpetra_TPL_LIBRARIES} MPI::MPI_CXX)
find_library(GMSH_LIBRARY NAMES gmsh REQUIRED)
find_path(GMSH_INCLUDE_DIR NAMES gmsh.h REQUIRED)
add_library(runout_gmsh INTERFACE)
target_link_libraries(runout_gmsh INTERFACE ${GMSH_LIBRARY})
target_include_directories(runout_gmsh SYSTEM INTERFACE ${GMSH_INCLUDE_DIR})

# Provenance: every output names the revision that made it (src/app/revision.cmake, at build time).
find_package(Git QUIET)

add_subdirectory(src)
if(RUNOUT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
