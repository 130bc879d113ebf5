# servoflow_add_plugin(NAME SOURCES ... [DEPS ...] [OUTPUT_DIRECTORY DIR] [NO_INSTALL])
# A plugin library libservoflow_NAME.so (a MODULE the runtime dlopens), holding the blocks
# "NAME.*" whose sources each end with SERVOFLOW_REGISTER_BLOCK. Built into DIR (default
# <build>/plugins) and installed to lib/servoflow/plugins. Used by servoflow's own build and, from
# the installed package (find_package(servoflow)), by plugins built outside it.
# Plugins see only the SDK and what DEPS adds; --no-undefined catches a missing link at build time
# rather than at dlopen, and hidden visibility keeps the plugin's own symbols out of the process.
function(servoflow_add_plugin name)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "servoflow_add_plugin(${name}): no SOURCES")
  endif()
  if(NOT ARG_OUTPUT_DIRECTORY)
    set(ARG_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)
  endif()
  set(target servoflow_plugin_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME servoflow_${name}
    LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_compile_features(${target} PRIVATE cxx_std_17)
  target_link_libraries(${target} PRIVATE servoflow::sdk ${ARG_DEPS})
  target_link_options(${target} PRIVATE -Wl,--no-undefined)
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION lib/servoflow/plugins)
  endif()
endfunction()
