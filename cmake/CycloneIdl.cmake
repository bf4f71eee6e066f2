# xhmap_cyclone_idlc(OUT_SOURCES OUT_DIR IDL_ROOT root IDL_FILES ...)
# Runs Cyclone DDS idlc (C back end) on the given IDL files at build time.
# The folder layout below IDL_ROOT is kept, so the generated headers include
# each other as "nav_msgs/msg/OccupancyGrid.h"; OUT_DIR is the folder to add
# to the include path and OUT_SOURCES lists the generated .c and .h files.
#
# The same file doubles as the build-time wrapper (cmake -P) that runs idlc
# once per IDL file and drops its notice that @default annotations are
# ignored by the C generator: C samples are zero-initialised, and every
# producer fills its fields explicitly.

if(CMAKE_SCRIPT_MODE_FILE)
  # Wrapper mode: -DIDLC=... -DIDL_ROOT=... -DOUT_DIR=... -DIDL_FILE=...
  execute_process(
    COMMAND ${IDLC} -Wno-implicit-extensibility -I ${IDL_ROOT} -b ${IDL_ROOT} -o ${OUT_DIR}
            ${IDL_FILE}
    RESULT_VARIABLE rc
    OUTPUT_VARIABLE out
    ERROR_VARIABLE err)
  set(kept)
  string(REPLACE "\n" ";" lines "${out}${err}")
  foreach(line IN LISTS lines)
    if(line AND NOT line MATCHES "Explicit defaults are not supported yet in the C generator")
      list(APPEND kept "${line}")
    endif()
  endforeach()
  if(kept)
    string(REPLACE ";" "\n" kept "${kept}")
    message("${kept}")
  endif()
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "idlc failed (${rc}) on ${IDL_FILE}")
  endif()
  return()
endif()

set(XHMAP_CYCLONE_IDL_SCRIPT ${CMAKE_CURRENT_LIST_FILE})

function(xhmap_cyclone_idlc out_sources out_dir)
  cmake_parse_arguments(ARG "" "IDL_ROOT" "IDL_FILES" ${ARGN})
  if(NOT ARG_IDL_ROOT OR NOT ARG_IDL_FILES)
    message(FATAL_ERROR "xhmap_cyclone_idlc: IDL_ROOT and IDL_FILES are required")
  endif()
  find_program(CYCLONE_IDLC_EXECUTABLE idlc REQUIRED)
  set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/cyclone_generated)
  set(outputs)
  foreach(idl ${ARG_IDL_FILES})
    file(RELATIVE_PATH rel ${ARG_IDL_ROOT} ${idl})
    if(rel MATCHES "^\\.\\.")
      message(FATAL_ERROR "xhmap_cyclone_idlc: ${idl} is not below ${ARG_IDL_ROOT}")
    endif()
    string(REGEX REPLACE "\\.idl$" "" stem ${rel})
    set(generated ${gen_dir}/${stem}.c ${gen_dir}/${stem}.h)
    # Every file depends on all IDL files because each one may include others.
    add_custom_command(
      OUTPUT ${generated}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
      COMMAND ${CMAKE_COMMAND} -DIDLC=${CYCLONE_IDLC_EXECUTABLE} -DIDL_ROOT=${ARG_IDL_ROOT}
              -DOUT_DIR=${gen_dir} -DIDL_FILE=${idl} -P ${XHMAP_CYCLONE_IDL_SCRIPT}
      DEPENDS ${ARG_IDL_FILES} ${XHMAP_CYCLONE_IDL_SCRIPT}
      COMMENT "idlc: generating C types from ${rel}"
      VERBATIM)
    list(APPEND outputs ${generated})
  endforeach()
  set(${out_sources} ${outputs} PARENT_SCOPE)
  set(${out_dir} ${gen_dir} PARENT_SCOPE)
endfunction()
