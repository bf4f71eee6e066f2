# xhmap_fastddsgen(OUT_SOURCES OUT_DIR IDL_ROOT root IDL_FILES ...)
# Runs fastddsgen on the given IDL files at build time. Output goes to one
# flat folder because fastddsgen writes includes by base name.
function(xhmap_fastddsgen out_sources out_dir)
  cmake_parse_arguments(ARG "" "IDL_ROOT" "IDL_FILES" ${ARGN})
  find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)
  set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
  set(outputs)
  foreach(idl ${ARG_IDL_FILES})
    get_filename_component(base ${idl} NAME_WE)
    list(APPEND outputs
      ${gen_dir}/${base}.cxx ${gen_dir}/${base}.h
      ${gen_dir}/${base}PubSubTypes.cxx ${gen_dir}/${base}PubSubTypes.h)
  endforeach()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
    COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -I ${ARG_IDL_ROOT} -d ${gen_dir} ${ARG_IDL_FILES}
            > ${gen_dir}.log
    DEPENDS ${ARG_IDL_FILES}
    COMMENT "fastddsgen: generating C++ types from ${ARG_IDL_ROOT}"
    VERBATIM)
  set(${out_sources} ${outputs} PARENT_SCOPE)
  set(${out_dir} ${gen_dir} PARENT_SCOPE)
endfunction()
