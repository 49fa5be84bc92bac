# Checks the SONAME of libpsmodel.so and what a program linked with it records:
#   cmake -DDUMP=<readelf or objdump> -DLIBRARY=<libpsmodel.so> -DSONAME=<libpsmodel.so.X>
#         [-DPROGRAM=<executable>] -P check_soname.cmake
# The library's DT_SONAME must be SONAME (build.rs sets it from the crate's major
# version), or absent when SONAME is empty (the FMU binary); PROGRAM, when given, must
# have SONAME among its DT_NEEDED entries and no other entry naming libpsmodel (a path,
# or the unversioned name).
cmake_minimum_required(VERSION 3.16)

foreach(_var DUMP LIBRARY SONAME)
  if(NOT DEFINED ${_var})
    message(FATAL_ERROR "check_soname.cmake: ${_var} is not set")
  endif()
endforeach()

# The dynamic-section entries of kind `tag` (SONAME or NEEDED) of `file`, from
#   readelf -d:  0x000000000000000e (SONAME)             Library soname: [libpsmodel.so.0]
#   objdump -p:    SONAME               libpsmodel.so.0
function(_psm_dynamic_entries file tag out)
  get_filename_component(_tool "${DUMP}" NAME)
  if(_tool MATCHES "objdump")
    set(_args -p)
    set(_entry "(^|\n) +${tag} +[^ \n]+")
    set(_value "^\n? +${tag} +")
  else()
    set(_args -d)
    set(_entry "\\(${tag}\\)[^\n]*\\[[^]\n]*\\]")
    set(_value "^.*\\[|\\]$")
  endif()
  execute_process(COMMAND "${DUMP}" ${_args} "${file}" RESULT_VARIABLE _rc
                  OUTPUT_VARIABLE _text ERROR_VARIABLE _err)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "${DUMP} ${_args} ${file} failed (${_rc}): ${_err}")
  endif()
  string(REGEX MATCHALL "${_entry}" _lines "${_text}")
  set(_values "")
  foreach(_line IN LISTS _lines)
    string(REGEX REPLACE "${_value}" "" _line "${_line}")
    list(APPEND _values "${_line}")
  endforeach()
  set(${out} "${_values}" PARENT_SCOPE)
endfunction()

_psm_dynamic_entries("${LIBRARY}" SONAME _soname)
if(NOT "${_soname}" STREQUAL "${SONAME}")
  if(SONAME STREQUAL "")
    message(FATAL_ERROR "${LIBRARY}: SONAME is '${_soname}', expected none")
  endif()
  message(FATAL_ERROR "${LIBRARY}: SONAME is '${_soname}', expected '${SONAME}' "
                      "(rebuild the library with cargo: build.rs sets it)")
endif()
message(STATUS "${LIBRARY}: SONAME '${_soname}'")

if(DEFINED PROGRAM)
  _psm_dynamic_entries("${PROGRAM}" NEEDED _needed)
  if(NOT SONAME IN_LIST _needed)
    message(FATAL_ERROR "${PROGRAM}: NEEDED is '${_needed}', which lacks '${SONAME}'")
  endif()
  foreach(_entry IN LISTS _needed)
    if(_entry MATCHES "psmodel" AND NOT _entry STREQUAL SONAME)
      message(FATAL_ERROR "${PROGRAM}: NEEDED has '${_entry}' besides '${SONAME}'")
    endif()
  endforeach()
  message(STATUS "${PROGRAM}: NEEDED ${_needed}")
endif()
