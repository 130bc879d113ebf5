# The installed package, used with no build tree on any path: `cmake --install` of this build into
# a prefix (fixture servoflow_installed), the installed CLI running the installed graphs, and the
# plugin template (examples/plugin_template) configured, built and tested against that prefix
# from a folder of its own, its graph run by the installed CLI with SERVOFLOW_PLUGIN_PATH.
set(prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
set(launcher "")
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(launcher ${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
add_test(NAME install_prefix
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_prefix.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR} ${prefix})
add_test(NAME installed_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_installed_cli.sh ${prefix} ${CMAKE_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/cli)
add_test(NAME plugin_template
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_plugin_template.sh ${prefix} ${PROJECT_SOURCE_DIR}/examples/plugin_template
          ${CMAKE_CURRENT_BINARY_DIR}/template ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER} "${launcher}")
set_tests_properties(install_prefix PROPERTIES FIXTURES_SETUP servoflow_installed LABELS install)
set_tests_properties(installed_cli plugin_template PROPERTIES FIXTURES_REQUIRED servoflow_installed LABELS install
                     RESOURCE_LOCK servoflow_install_prefix)
set_tests_properties(plugin_template PROPERTIES TIMEOUT 300)
