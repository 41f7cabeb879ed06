# Run `grainflow run PRM` in WORKDIR and check the numerical-failure
# contract: exit status 1, a message naming the time and the steps, and the
# last good fields and the statistics in the output directory `out`.
# Variables: GRAINFLOW, PRM, WORKDIR.
file(REMOVE_RECURSE ${WORKDIR})
file(MAKE_DIRECTORY ${WORKDIR})
get_filename_component(SOURCE_DIR ${CMAKE_CURRENT_LIST_DIR}/../.. ABSOLUTE)
get_filename_component(_name ${PRM} NAME)
configure_file(${PRM} ${WORKDIR}/${_name} @ONLY)
execute_process(COMMAND ${GRAINFLOW} run ${_name}
  WORKING_DIRECTORY ${WORKDIR}
  RESULT_VARIABLE _status OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
message("stderr: ${_err}")
if(NOT _status EQUAL 1)
  message(FATAL_ERROR "expected exit status 1, got '${_status}'")
endif()
if(NOT _err MATCHES "numerical failure: .*; the step from t = [0-9.e+-]+ s failed after [0-9]+ flow and [0-9]+ transport steps; the fields at that time and the statistics so far are in out")
  message(FATAL_ERROR "the message does not name the time, the steps and the output")
endif()
file(GLOB _fields ${WORKDIR}/out/*.pvtu)
if(NOT _fields OR NOT EXISTS ${WORKDIR}/out/statistics.csv)
  message(FATAL_ERROR "no fields or no statistics.csv in out/")
endif()
