# Every C++ file follows .clang-format (deal.II style).
file(GLOB_RECURSE _files ${SOURCE_DIR}/include/*.h ${SOURCE_DIR}/source/*.cc
  ${SOURCE_DIR}/tests/*.cc ${SOURCE_DIR}/tests/*.h)
set(_bad "")
foreach(_f ${_files})
  execute_process(COMMAND ${CLANG_FORMAT} --dry-run -Werror ${_f}
    RESULT_VARIABLE _status OUTPUT_QUIET ERROR_QUIET)
  if(NOT _status EQUAL 0)
    list(APPEND _bad ${_f})
  endif()
endforeach()
if(_bad)
  message(FATAL_ERROR "not clang-formatted: ${_bad}")
endif()
