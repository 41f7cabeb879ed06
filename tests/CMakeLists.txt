# grainflow tests. Labels: unit, regression, convergence, mpi, bad_input,
# format, slow. The README command runs everything but `slow`.
find_package(GTest REQUIRED)

set(GRAINFLOW_TEST_DATA ${CMAKE_SOURCE_DIR}/tests)
find_program(GRAINFLOW_MPIEXEC NAMES mpirun mpiexec REQUIRED)
set(MPIEXEC_ROOT_FLAGS --allow-run-as-root --oversubscribe)

function(grainflow_gtest name)
  add_executable(${name} ${ARGN} ${CMAKE_SOURCE_DIR}/tests/common/test_main.cc)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_link_libraries(${name} grainflow GTest::gtest)
  target_compile_definitions(${name} PRIVATE
    GRAINFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    GRAINFLOW_TEST_OUTPUT="${CMAKE_BINARY_DIR}/tests/output")
  deal_ii_setup_target(${name})
endfunction()

grainflow_gtest(unit_tests unit/test_rheology.cc unit/test_input_error.cc
  unit/test_mesh.cc unit/test_segregation_measures.cc unit/test_closures.cc
  unit/test_drum_kinematics.cc unit/test_time_stepping.cc
  unit/test_statistics_table.cc unit/test_nonlocal_fluidity.cc
  common/transport_case.cc)
add_test(NAME unit COMMAND unit_tests)
set_tests_properties(unit PROPERTIES LABELS unit)

grainflow_gtest(flow_regression_tests regression/test_flow.cc
  common/run_case.cc)
foreach(_case F1 F2 F3 F4)
  add_test(NAME regression_${_case}
    COMMAND flow_regression_tests --gtest_filter=${_case}*)
  set_tests_properties(regression_${_case} PROPERTIES
    LABELS "regression;convergence")
endforeach()

# An exception on one rank leaves the other in a collective for ever: a
# timeout far above the tests' own minutes turns such a hang into a failure.
set(GRAINFLOW_MPI_TEST_TIMEOUT 900)
grainflow_gtest(flow_mpi_tests mpi/test_parallel.cc common/run_case.cc)
add_test(NAME mpi_F5
  COMMAND ${GRAINFLOW_MPIEXEC} ${MPIEXEC_ROOT_FLAGS} -np 2
    $<TARGET_FILE:flow_mpi_tests> --gtest_filter=F5*)
set_tests_properties(mpi_F5 PROPERTIES LABELS mpi PROCESSORS 2
  TIMEOUT ${GRAINFLOW_MPI_TEST_TIMEOUT})
add_test(NAME mpi_transport
  COMMAND ${GRAINFLOW_MPIEXEC} ${MPIEXEC_ROOT_FLAGS} -np 2
    $<TARGET_FILE:flow_mpi_tests> --gtest_filter=TransportParallel*)
set_tests_properties(mpi_transport PROPERTIES LABELS mpi PROCESSORS 2
  TIMEOUT ${GRAINFLOW_MPI_TEST_TIMEOUT})
add_test(NAME mpi_drum_flow
  COMMAND ${GRAINFLOW_MPIEXEC} ${MPIEXEC_ROOT_FLAGS} -np 2
    $<TARGET_FILE:flow_mpi_tests> --gtest_filter=DrumFlowParallel*)
set_tests_properties(mpi_drum_flow PROPERTIES LABELS mpi PROCESSORS 2
  TIMEOUT ${GRAINFLOW_MPI_TEST_TIMEOUT})

# Bad input: exit status 2, a message naming file/line/entry, nothing written.
file(GLOB _bad_inputs ${CMAKE_SOURCE_DIR}/tests/bad_input/*.prm)
foreach(_prm ${_bad_inputs})
  get_filename_component(_name ${_prm} NAME_WE)
  add_test(NAME bad_input_${_name}
    COMMAND ${CMAKE_COMMAND}
      -DGRAINFLOW=$<TARGET_FILE:grainflow-app>
      -DPRM=${_prm}
      -DWORKDIR=${CMAKE_BINARY_DIR}/tests/bad_input/${_name}
      -P ${CMAKE_SOURCE_DIR}/tests/bad_input/check_bad_input.cmake)
  set_tests_properties(bad_input_${_name} PROPERTIES LABELS bad_input)
endforeach()
add_test(NAME bad_input_missing_parameter_file
  COMMAND ${CMAKE_COMMAND}
    -DGRAINFLOW=$<TARGET_FILE:grainflow-app>
    -DPRM=${CMAKE_SOURCE_DIR}/tests/bad_input/does_not_exist.prm
    -DEXPECT=cannot\ open\ the\ parameter\ file
    -DWORKDIR=${CMAKE_BINARY_DIR}/tests/bad_input/missing_parameter_file
    -P ${CMAKE_SOURCE_DIR}/tests/bad_input/check_bad_input.cmake)
set_tests_properties(bad_input_missing_parameter_file PROPERTIES LABELS bad_input)

# Every shipped prm file mutated (fixed seed): `grainflow check` exits 0 or
# 2 only, with a message for every 2, and writes nothing.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME input_fuzz
  COMMAND ${Python3_EXECUTABLE}
    ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_parameter_files.py
    $<TARGET_FILE:grainflow-app> --mutants 240 --seed 1 --jobs 2)
set_tests_properties(input_fuzz PROPERTIES LABELS bad_input PROCESSORS 2)

# A run that fails numerically: exit 1, the time and the steps named, the
# last good fields and the statistics kept.
add_test(NAME numerical_failure_drum
  COMMAND ${CMAKE_COMMAND} -DGRAINFLOW=$<TARGET_FILE:grainflow-app>
    -DPRM=${CMAKE_SOURCE_DIR}/tests/numerical_failure/drum_flow_fails.prm
    -DWORKDIR=${CMAKE_BINARY_DIR}/tests/numerical_failure/drum_flow_fails
    -P ${CMAKE_SOURCE_DIR}/tests/numerical_failure/check_numerical_failure.cmake)
set_tests_properties(numerical_failure_drum PROPERTIES LABELS bad_input)

# The installed binary (cmake --install into a fresh prefix) from an
# unrelated directory: the drum, a chute and the DEM.
add_test(NAME install_smoke
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DWORKDIR=${CMAKE_BINARY_DIR}/tests/install_smoke
    -P ${CMAKE_SOURCE_DIR}/tests/install/check_installed.cmake)
set_tests_properties(install_smoke PROPERTIES LABELS regression)

# The command line: --version, --help and print-parameters answer with 0.
add_test(NAME cli_print_parameters
  COMMAND ${CMAKE_COMMAND} -DGRAINFLOW=$<TARGET_FILE:grainflow-app>
    -P ${CMAKE_SOURCE_DIR}/tests/bad_input/check_cli.cmake)
set_tests_properties(cli_print_parameters PROPERTIES LABELS unit)

# Formatting (deal.II style, .clang-format).
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME format
    COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT}
      -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
      -P ${CMAKE_SOURCE_DIR}/tests/check_format.cmake)
  set_tests_properties(format PROPERTIES LABELS format)
endif()

# Output files exist, are complete (renamed from .tmp) and hold the profile.
add_test(NAME output_files
  COMMAND ${CMAKE_COMMAND} -DGRAINFLOW=$<TARGET_FILE:grainflow-app>
    -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DWORKDIR=${CMAKE_BINARY_DIR}/tests/output_files
    -P ${CMAKE_SOURCE_DIR}/tests/check_output_files.cmake)
set_tests_properties(output_files PROPERTIES LABELS regression)

# Transport T1-T6 (VALIDATION.md).
grainflow_gtest(transport_tests transport/test_transport.cc
  transport/test_density_segregation.cc transport/test_coupled_chute.cc
  transport/test_kinetic_stress.cc transport/test_diffusion_models.cc
  common/transport_case.cc common/prescribed_flow_cases.cc
  common/run_case.cc)
foreach(_case T1 T2 T3 T4 T5 T6 CoupledChute K1 K2 FlatPressure SolidBody)
  add_test(NAME transport_${_case}
    COMMAND transport_tests --gtest_filter=${_case}*)
  set_tests_properties(transport_${_case} PROPERTIES
    LABELS "regression;convergence")
endforeach()

# DEM reference module (VALIDATION.md M1-M6).
grainflow_gtest(dem_tests dem/test_dem_contact.cc dem/test_dem_coarse_graining.cc
  dem/test_dem_chute.cc dem/test_dem_scenes.cc dem/test_dump_reader.cc
  common/dem_case.cc)
foreach(_case M1 M2 M3 M4 M6 CellList PartialStress KineticStress
    MeanSquareDisplacement Threads NeighbourSkin SpatialSort
    GridAverage VerticalChute Drum DumpReader DemState)
  add_test(NAME dem_${_case} COMMAND dem_tests --gtest_filter=${_case}.*)
  set_tests_properties(dem_${_case} PROPERTIES LABELS unit)
endforeach()
add_test(NAME dem_drum_pattern COMMAND dem_tests
  --gtest_filter=DrumPattern.*)
set_tests_properties(dem_drum_pattern PROPERTIES LABELS regression)
add_test(NAME dem_M5 COMMAND dem_tests --gtest_filter=M5.*)
set_tests_properties(dem_M5 PROPERTIES LABELS slow)

# Calibration of the closures from DEM (VALIDATION.md C1, C2).
grainflow_gtest(calibration_tests calibration/test_closure_fits.cc
  calibration/test_dem_to_closures.cc calibration/test_drum_layer_profile.cc
  common/dem_case.cc)
add_test(NAME calibration_C1 COMMAND calibration_tests
  --gtest_filter=C1.*:DrumLayerProfile.*)
set_tests_properties(calibration_C1 PROPERTIES LABELS unit)
add_test(NAME calibration_dem_to_closures
  COMMAND calibration_tests --gtest_filter=DemToClosures.Three*)
set_tests_properties(calibration_dem_to_closures PROPERTIES LABELS regression)
add_test(NAME calibration_drum_smoke
  COMMAND calibration_tests --gtest_filter=DemToClosures.StoredDrum*)
set_tests_properties(calibration_drum_smoke PROPERTIES LABELS unit)

# C2 with the nonlocal fluidity K4: the continuum chute against the DEM.
grainflow_gtest(chute_nonlocal_tests calibration/test_chute_nonlocal.cc
  common/run_case.cc)
add_test(NAME calibration_C2Nonlocal COMMAND chute_nonlocal_tests)
set_tests_properties(calibration_C2Nonlocal PROPERTIES LABELS regression)

# Rotating drum D1-D3 (VALIDATION.md).
grainflow_gtest(drum_tests drum/test_drum_kinematic.cc
  drum/test_free_surface_mesh.cc drum/test_drum_flow.cc
  drum/test_drum_full_segregation.cc drum/test_drum_loop.cc
  drum/test_drum_whole_loop.cc
  drum/drum_case.cc common/run_case.cc
  common/transport_case.cc common/prescribed_flow_cases.cc)
foreach(_case D1 D2 D3 D2Full D3Full DrumALE DrumAdaptiveSteps CoulombWall
    DrumIterativeSolver C3Prediction C3Calibration)
  add_test(NAME drum_${_case} COMMAND drum_tests --gtest_filter=${_case}.*)
  set_tests_properties(drum_${_case} PROPERTIES LABELS regression)
endforeach()
add_test(NAME drum_D1_slow COMMAND drum_tests --gtest_filter=D1Slow.*)
set_tests_properties(drum_D1_slow PROPERTIES LABELS slow)
add_test(NAME drum_C3WholeLoop
  COMMAND drum_tests --gtest_filter=C3WholeLoop.*)
set_tests_properties(drum_C3WholeLoop PROPERTIES LABELS regression)
add_test(NAME drum_FreeSurfaceMesh
  COMMAND drum_tests --gtest_filter=FreeSurfaceMesh.*:AleTransport.*)
set_tests_properties(drum_FreeSurfaceMesh PROPERTIES LABELS unit)
add_test(NAME mpi_free_surface_mesh
  COMMAND ${GRAINFLOW_MPIEXEC} ${MPIEXEC_ROOT_FLAGS} -np 2
    $<TARGET_FILE:drum_tests> --gtest_filter=FreeSurfaceMesh.*)
set_tests_properties(mpi_free_surface_mesh PROPERTIES LABELS mpi PROCESSORS 2
  TIMEOUT ${GRAINFLOW_MPI_TEST_TIMEOUT})

# Benchmark drivers (not tests): run by scripts/benchmark_*.py.
add_executable(transport_work_precision
  benchmarks/transport_work_precision.cc common/prescribed_flow_cases.cc
  common/transport_case.cc)
target_include_directories(transport_work_precision PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(transport_work_precision grainflow)
deal_ii_setup_target(transport_work_precision)
