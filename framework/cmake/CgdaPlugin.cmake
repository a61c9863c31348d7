# cgda_add_plugin(NAME KIND SOURCES...)
# Builds a plugin library: hidden visibility, -Wl,--no-undefined (a missing
# symbol fails at link time, not at load time), linked to the framework, and
# placed where the loader looks. KIND is checked against the plugin kinds;
# the ABI record itself is emitted by CGDA_PLUGIN in the source.
function(cgda_add_plugin name kind)
  set(_kinds feature simulator optimizer strategy robot object)
  if(NOT kind IN_LIST _kinds)
    message(FATAL_ERROR "cgda_add_plugin(${name}): kind '${kind}' is not one of ${_kinds}")
  endif()
  # The CGDA_PLUGIN line of the sources must say the same kind and name:
  # the loader would refuse the library at run time, say so at configure
  # time instead. (A source without the line, e.g. a hand-made record, is
  # left alone.)
  foreach(_source IN LISTS ARGN)
    get_filename_component(_path "${_source}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    if(NOT EXISTS "${_path}")
      continue()
    endif()
    file(READ "${_path}" _text)
    string(REGEX MATCH "CGDA_PLUGIN\\([ \t\r\n]*([A-Za-z]+)[ \t\r\n]*,[^,]*,[ \t\r\n]*\"([^\"]*)\"" _line "${_text}")
    if(_line)
      string(TOLOWER "${CMAKE_MATCH_1}" _declared_kind)
      if(_declared_kind STREQUAL "worldobject")
        set(_declared_kind object)  # CGDA_PLUGIN(WorldObject, ...) is kind 'object'
      endif()
      set(_declared_name "${CMAKE_MATCH_2}")
      if(NOT _declared_kind STREQUAL kind OR NOT _declared_name STREQUAL name)
        message(FATAL_ERROR "cgda_add_plugin(${name} ${kind}): ${_path} declares CGDA_PLUGIN(${CMAKE_MATCH_1}, ..., "
                            "\"${_declared_name}\"): kind '${_declared_kind}' and name '${_declared_name}' must match")
      endif()
    endif()
  endforeach()
  set(_target cgda_plugin_${name})
  add_library(${_target} MODULE ${ARGN})
  if(TARGET cgda::cgda)
    target_link_libraries(${_target} PRIVATE cgda::cgda)
  else()
    target_link_libraries(${_target} PRIVATE cgda)
  endif()
  if(TARGET cgda_warnings)
    target_link_libraries(${_target} PRIVATE cgda_warnings)
  endif()
  set_target_properties(${_target} PROPERTIES
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    PREFIX "lib"
    OUTPUT_NAME cgda_plugin_${name}
    CGDA_PLUGIN_KIND ${kind})
  if(DEFINED CGDA_BUILD_PLUGIN_DIR)
    set_target_properties(${_target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CGDA_BUILD_PLUGIN_DIR})
  endif()
  # Not in the fuzz build (CGDA_FUZZ, clang): the sanitizer and libFuzzer
  # runtimes live in the executable, so a plugin's references to them are
  # resolved only when it is loaded; and a plugin stays loaded (nodelete),
  # since libFuzzer reads its coverage counters after every input.
  if(NOT CGDA_FUZZ)
    target_link_options(${_target} PRIVATE -Wl,--no-undefined)
  else()
    target_link_options(${_target} PRIVATE -Wl,-z,nodelete)
  endif()
  if(DEFINED CGDA_INSTALL_PLUGIN_DIR)
    # Installed in <prefix>/lib/cgda/plugins: the libraries it links
    # (libcgda, libcgda_dds, ...) are two folders up, in <prefix>/lib.
    set_target_properties(${_target} PROPERTIES INSTALL_RPATH "$ORIGIN/../..")
    install(TARGETS ${_target} LIBRARY DESTINATION ${CGDA_INSTALL_PLUGIN_DIR})
  endif()
endfunction()
