# One static library a module; dependencies point one way (docs/ARCHITECTURE: app -> io,
# metrics -> core -> domain -> geometry, config; porepressure -> material).
set(RUNOUT_COMMON_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)

function(runout_module name)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_library(runout_${name} STATIC ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/empty.cpp)
  target_include_directories(runout_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(runout_${name} PRIVATE ${RUNOUT_COMMON_WARNINGS})
  target_link_libraries(runout_${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
endfunction()

runout_module(material PUBLIC Eigen3::Eigen)
runout_module(config PRIVATE toml11::toml11)
runout_module(geometry PUBLIC Eigen3::Eigen PRIVATE runout_gmsh GDAL::GDAL OpenMP::OpenMP_CXX)
runout_module(domain PUBLIC runout_config runout_geometry runout_material)
runout_module(core PUBLIC runout_domain runout_material OpenMP::OpenMP_CXX)
runout_module(porepressure PUBLIC runout_material Eigen3::Eigen
              PRIVATE runout_trilinos)
runout_module(metrics PUBLIC runout_core)
runout_module(io PUBLIC runout_metrics runout_core
              PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOImage
                      VTK::RenderingFreeType HDF5::HDF5 nlohmann_json::nlohmann_json)
target_link_libraries(runout_io PRIVATE MPI::MPI_C)  # hdf5.h of the OpenMPI build includes mpi.h
target_compile_definitions(runout_config PUBLIC
  RUNOUT_VERSION="${PROJECT_VERSION}"
  RUNOUT_MATERIALS_DIR="${PROJECT_SOURCE_DIR}/materials")

file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
set(revision_source ${CMAKE_CURRENT_BINARY_DIR}/generated/revision.cpp)
add_custom_target(runout_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DGIT_EXECUTABLE=${GIT_EXECUTABLE}
          -DOUT=${revision_source} -P ${CMAKE_CURRENT_SOURCE_DIR}/app/revision.cmake
  BYPRODUCTS ${revision_source} VERBATIM)
add_executable(runout ${app_sources} ${revision_source})
add_dependencies(runout runout_revision)
target_include_directories(runout PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(runout PRIVATE ${RUNOUT_COMMON_WARNINGS})
target_link_libraries(runout PRIVATE runout_io runout_metrics runout_core runout_porepressure
                      CLI11::CLI11 nlohmann_json::nlohmann_json MPI::MPI_C)  # MPI: `runout study` over ranks
