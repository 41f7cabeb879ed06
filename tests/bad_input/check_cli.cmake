# --version, --help and print-parameters exit 0 and say what they should.
foreach(_args "--version" "--help" "print-parameters" "print-parameters;--prm"
              "print-parameters;dem" "print-parameters;calibrate")
  execute_process(COMMAND ${GRAINFLOW} ${_args}
    RESULT_VARIABLE _status OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
  if(NOT _status EQUAL 0)
    message(FATAL_ERROR "grainflow ${_args}: exit status ${_status}: ${_err}")
  endif()
  # one variable per command line: "print-parameters;dem" -> ..._dem
  string(REPLACE ";" "_" _key "${_args}")
  set(_ok_${_key} "${_out}")
endforeach()
if(NOT _ok_--version MATCHES "grainflow [0-9]+\\.[0-9]+\\.[0-9]+")
  message(FATAL_ERROR "--version: ${_ok_--version}")
endif()
# every documented entry appears with its documentation and default
foreach(_entry "Inclination angle" "Friction law" "Minimum shear rate"
               "Nonlinear solver" "Confining pressure" "Particle diameters")
  if(NOT _ok_print-parameters MATCHES "${_entry}")
    message(FATAL_ERROR "print-parameters lacks '${_entry}'")
  endif()
endforeach()
if(NOT _ok_print-parameters MATCHES "Bercovier")
  message(FATAL_ERROR "print-parameters lacks the documentation strings")
endif()
# the DEM entries, with their documentation
foreach(_entry "Volume fractions" "Restitution" "Rayleigh")
  if(NOT _ok_print-parameters_dem MATCHES "${_entry}")
    message(FATAL_ERROR "print-parameters dem lacks '${_entry}'")
  endif()
endforeach()
# the calibration entries
foreach(_entry "DEM runs" "Tracked species" "Excluded depth" "MSD fit start")
  if(NOT _ok_print-parameters_calibrate MATCHES "${_entry}")
    message(FATAL_ERROR "print-parameters calibrate lacks '${_entry}'")
  endif()
endforeach()
if(NOT _ok_--help MATCHES "grainflow calibrate FILE.prm")
  message(FATAL_ERROR "--help does not list calibrate")
endif()
execute_process(COMMAND ${GRAINFLOW} frobnicate RESULT_VARIABLE _status
  OUTPUT_QUIET ERROR_QUIET)
if(NOT _status EQUAL 2)
  message(FATAL_ERROR "an unknown command must exit 2, got ${_status}")
endif()
