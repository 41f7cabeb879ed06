# `cmake --install` into a fresh prefix, then the installed binary run from
# an unrelated directory on a short drum (its mesh made by gmsh from the
# installed .geo), a chute and a DEM chute: exit 0 and their outputs.
# Variables: BUILD_DIR, WORKDIR.
file(REMOVE_RECURSE ${WORKDIR})
file(MAKE_DIRECTORY ${WORKDIR}/elsewhere)
set(PREFIX ${WORKDIR}/prefix)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX}
  RESULT_VARIABLE _status OUTPUT_QUIET)
if(NOT _status EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${_status}")
endif()
set(SHARE ${PREFIX}/share/grainflow)
foreach(_file bin/grainflow share/grainflow/meshes/rotating_drum.geo
    share/grainflow/prm/drum_flow.prm share/grainflow/scripts/study_drum_loop.py)
  if(NOT EXISTS ${PREFIX}/${_file})
    message(FATAL_ERROR "not installed: ${_file}")
  endif()
endforeach()
file(WRITE ${WORKDIR}/elsewhere/drum.prm
  "include ${SHARE}/prm/drum_flow.prm\n"
  "subsection Time stepping\n  set End time = 0.02\nend\n"
  "subsection Output\n  set Directory = drum\nend\n")
file(WRITE ${WORKDIR}/elsewhere/chute.prm
  "include ${SHARE}/prm/inclined_chute.prm\n"
  "subsection Output\n  set Directory = chute\nend\n")
file(WRITE ${WORKDIR}/elsewhere/dem.prm
  "include ${SHARE}/prm/dem_periodic_chute.prm\n"
  "subsection DEM\n  subsection Chute\n    set Length = 0.02\n"
  "    set Width = 0.012\n    set Depth = 0.02\n  end\n"
  "  subsection Time stepping\n    set End time = 0.01\n"
  "    set Averaging start = 0\n  end\n"
  "  subsection Output\n    set Directory = dem\n  end\nend\n")
foreach(_case drum:run:drum/statistics.csv chute:run:chute/statistics.csv
    dem:dem:dem/dem_profiles.csv)
  string(REPLACE ":" ";" _parts ${_case})
  list(GET _parts 0 _name)
  list(GET _parts 1 _command)
  list(GET _parts 2 _output)
  execute_process(COMMAND ${PREFIX}/bin/grainflow ${_command} ${_name}.prm
    WORKING_DIRECTORY ${WORKDIR}/elsewhere
    RESULT_VARIABLE _status OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
  if(NOT _status EQUAL 0)
    message(FATAL_ERROR "installed grainflow ${_command} ${_name}.prm: "
      "exit ${_status}\n${_out}\n${_err}")
  endif()
  if(NOT EXISTS ${WORKDIR}/elsewhere/${_output})
    message(FATAL_ERROR "installed grainflow ${_command} ${_name}.prm wrote no ${_output}")
  endif()
  message("installed grainflow ${_command} ${_name}.prm: exit 0, ${_output}")
endforeach()
