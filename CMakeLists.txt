cmake_minimum_required(VERSION 3.13.4)

find_package(deal.II 9.4 REQUIRED
  HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR} /usr/share/cmake/deal.II)

foreach(_feature MPI P4EST TRILINOS PETSC HDF5 GMSH)
  if(NOT DEAL_II_WITH_${_feature})
    message(FATAL_ERROR
      "grainflow needs deal.II configured with ${_feature} "
      "(DEAL_II_WITH_${_feature} is OFF). On Debian 12: "
      "apt-get install libdeal.ii-dev, or run scripts/setup.")
  endif()
endforeach()

deal_ii_initialize_cached_variables()

project(grainflow VERSION 0.1.0 LANGUAGES CXX)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

set(GRAINFLOW_LINEAR_ALGEBRA "Trilinos" CACHE STRING
  "Linear algebra backend: Trilinos or PETSc")
set_property(CACHE GRAINFLOW_LINEAR_ALGEBRA PROPERTY STRINGS Trilinos PETSc)

file(GLOB_RECURSE GRAINFLOW_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/source/*.cc)
list(FILTER GRAINFLOW_SOURCES EXCLUDE REGEX "/source/apps/")

configure_file(${CMAKE_SOURCE_DIR}/include/grainflow/core/version.h.in
  ${CMAKE_BINARY_DIR}/include/grainflow/core/version.h)

# All code lives in the shared library (models register themselves when it
# is loaded); the executables are thin main()s.
add_library(grainflow SHARED ${GRAINFLOW_SOURCES})
target_include_directories(grainflow PUBLIC
  ${CMAKE_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/include)
if(GRAINFLOW_LINEAR_ALGEBRA STREQUAL "PETSc")
  target_compile_definitions(grainflow PUBLIC GRAINFLOW_USE_PETSC)
endif()
deal_ii_setup_target(grainflow)

# grainflow's data files (the meshes' .geo) are found beside the library:
# share/grainflow in the build tree, PREFIX/share/grainflow once installed
# (source/core/data_files.cc); never a source path compiled in
add_custom_target(grainflow-data ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_SOURCE_DIR}/meshes
    ${CMAKE_BINARY_DIR}/share/grainflow/meshes
  COMMENT "grainflow's meshes into the build tree's share/grainflow")
add_dependencies(grainflow grainflow-data)

add_executable(grainflow-app ${CMAKE_SOURCE_DIR}/source/apps/grainflow.cc)
set_target_properties(grainflow-app PROPERTIES OUTPUT_NAME grainflow)
target_link_libraries(grainflow-app grainflow)
deal_ii_setup_target(grainflow-app)

# `cmake --install build --prefix P`: P/bin/grainflow finds P/lib's library
# by its run path and P/share/grainflow's meshes beside it
include(GNUInstallDirs)
set_target_properties(grainflow-app PROPERTIES
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set_target_properties(grainflow PROPERTIES
  INSTALL_RPATH "$ORIGIN")
install(TARGETS grainflow grainflow-app
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/meshes/
  DESTINATION ${CMAKE_INSTALL_DATADIR}/grainflow/meshes)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/prm/
  DESTINATION ${CMAKE_INSTALL_DATADIR}/grainflow/prm)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/scripts/
  DESTINATION ${CMAKE_INSTALL_DATADIR}/grainflow/scripts
  USE_SOURCE_PERMISSIONS)

enable_testing()
add_subdirectory(tests)
# The DEM's contact loop takes square roots of what cannot be negative:
# without errno, each is one instruction with no test and call behind it.
set_source_files_properties(
  ${CMAKE_SOURCE_DIR}/source/dem/dem_system.cc
  ${CMAKE_SOURCE_DIR}/source/dem/neighbour_search.cc
  PROPERTIES COMPILE_OPTIONS -fno-math-errno)
