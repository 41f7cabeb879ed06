# Run `grainflow run PRM` (or the prm's "# command:") in WORKDIR and check the bad-input contract:
# exit status 2, a message naming the file (and line and entry where the
# prm's "# expect:" line says so), and no output directory created.
# Variables: GRAINFLOW, PRM, WORKDIR, optionally EXPECT (a regex).
file(REMOVE_RECURSE ${WORKDIR})
file(MAKE_DIRECTORY ${WORKDIR})
get_filename_component(SOURCE_DIR ${CMAKE_CURRENT_LIST_DIR}/../.. ABSOLUTE)
if(NOT DEFINED EXPECT)
  file(STRINGS ${PRM} _expect_lines REGEX "^# expect: ")
  list(GET _expect_lines 0 _expect)
  string(REGEX REPLACE "^# expect: " "" EXPECT "${_expect}")
endif()
# the prm may name files of the source tree as @SOURCE_DIR@
get_filename_component(_name ${PRM} NAME)
get_filename_component(_parent ${WORKDIR} DIRECTORY)
if(EXISTS ${PRM})
  configure_file(${PRM} ${_parent}/${_name} @ONLY)
  set(PRM ${_parent}/${_name})
endif()
# the grainflow command: `run`, or what the prm's "# command:" line says
set(_command run)
if(EXISTS ${PRM})
  file(STRINGS ${PRM} _command_lines REGEX "^# command: ")
  if(_command_lines)
    list(GET _command_lines 0 _command)
    string(REGEX REPLACE "^# command: " "" _command "${_command}")
  endif()
endif()
execute_process(COMMAND ${GRAINFLOW} ${_command} ${PRM}
  WORKING_DIRECTORY ${WORKDIR}
  RESULT_VARIABLE _status
  OUTPUT_VARIABLE _out
  ERROR_VARIABLE _err)
message("stderr: ${_err}")
if(NOT _status EQUAL 2)
  message(FATAL_ERROR "expected exit status 2, got '${_status}'\nstdout: ${_out}")
endif()
if(NOT _err MATCHES "${EXPECT}")
  message(FATAL_ERROR "the message does not match '${EXPECT}'")
endif()
file(GLOB _written ${WORKDIR}/*)
if(_written)
  message(FATAL_ERROR "bad input wrote files: ${_written}")
endif()
