# fastdds_generate(OUT_VAR idl1.idl idl2.idl ...)
# Generates Fast DDS type support for each IDL into the build tree at build
# time (fastddsgen 2.3 for Fast DDS 2.9: the generated code is tied to the
# library's major version, so it is never committed). Sets OUT_VAR to the
# generated .cxx files and FASTDDS_GENERATED_DIR to their folder.
#
# fastddsgen skips existing files silently (exit 0, stale code) unless given
# -replace, and needs its -d folder to exist: the command makes it first.
find_program(FASTDDSGEN fastddsgen REQUIRED)

function(fastdds_generate out_var)
  set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
  set(sources "")
  foreach(idl ${ARGN})
    get_filename_component(idl_abs ${idl} ABSOLUTE)
    get_filename_component(stem ${idl} NAME_WE)
    set(outputs
      ${gen_dir}/${stem}.h ${gen_dir}/${stem}.cxx
      ${gen_dir}/${stem}PubSubTypes.h ${gen_dir}/${stem}PubSubTypes.cxx)
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
      COMMAND ${FASTDDSGEN} -replace -d ${gen_dir} ${idl_abs}
      DEPENDS ${idl_abs}
      COMMENT "fastddsgen ${stem}.idl"
      VERBATIM)
    list(APPEND sources ${gen_dir}/${stem}.cxx ${gen_dir}/${stem}PubSubTypes.cxx)
  endforeach()
  set(${out_var} ${sources} PARENT_SCOPE)
  set(FASTDDS_GENERATED_DIR ${gen_dir} PARENT_SCOPE)
endfunction()
