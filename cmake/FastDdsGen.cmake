# xhmap_fastddsgen(OUT_SOURCES OUT_INCLUDE_DIRS IDL_ROOT root IDL_FILES ...)
# Runs fastddsgen at build time on IDL files laid out as <pkg>/msg/<Name>.idl.
# fastddsgen writes an include of another package as "<pkg>/msg/<Name>.h" and
# one of the same package as "<Name>.h", so each package is generated into
# generated/<pkg>/msg and both generated/ and every package folder are
# returned as include directories. One fastddsgen run per package (it also
# emits the included types' files there; only the package's own are compiled).
function(xhmap_fastddsgen out_sources out_include_dirs)
  cmake_parse_arguments(ARG "" "IDL_ROOT" "IDL_FILES" ${ARGN})
  find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)
  set(gen_root ${CMAKE_CURRENT_BINARY_DIR}/generated)

  set(packages)
  foreach(idl ${ARG_IDL_FILES})
    file(RELATIVE_PATH rel ${ARG_IDL_ROOT} ${idl})
    get_filename_component(pkg_dir ${rel} DIRECTORY)
    list(APPEND packages ${pkg_dir})
    list(APPEND idl_of_${pkg_dir} ${idl})
  endforeach()
  list(REMOVE_DUPLICATES packages)

  set(sources)
  set(include_dirs ${gen_root})
  foreach(pkg_dir ${packages})
    set(out_dir ${gen_root}/${pkg_dir})
    set(outputs)
    foreach(idl ${idl_of_${pkg_dir}})
      get_filename_component(base ${idl} NAME_WE)
      list(APPEND outputs
        ${out_dir}/${base}.cxx ${out_dir}/${base}.h
        ${out_dir}/${base}PubSubTypes.cxx ${out_dir}/${base}PubSubTypes.h)
    endforeach()
    string(REPLACE "/" "_" log_name ${pkg_dir})
    # Each run preprocesses its files and their includes into <Name>.idl.cc
    # of its temporary folder: one shared folder (the default, /tmp) let two
    # runs at once (geometry_msgs and tf2_msgs both read Transform.idl)
    # overwrite each other's file, and fastddsgen then failed on an empty one.
    set(tmp_dir ${gen_root}/tmp/${log_name})
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir} ${tmp_dir}
      COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -t ${tmp_dir} -I ${ARG_IDL_ROOT} -d ${out_dir}
              ${idl_of_${pkg_dir}} > ${gen_root}/${log_name}.log
      DEPENDS ${ARG_IDL_FILES}
      COMMENT "fastddsgen: ${pkg_dir}"
      VERBATIM)
    list(APPEND sources ${outputs})
    list(APPEND include_dirs ${out_dir})
  endforeach()
  set(${out_sources} ${sources} PARENT_SCOPE)
  set(${out_include_dirs} ${include_dirs} PARENT_SCOPE)
endfunction()
