# The installed package, used with no build tree on any path: `cmake --install` of this build into
# a prefix (fixture servoflow_installed) and the installed CLI running the installed graphs.
set(prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
add_test(NAME install_prefix
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_prefix.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR} ${prefix})
add_test(NAME installed_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_installed_cli.sh ${prefix} ${CMAKE_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(install_prefix PROPERTIES FIXTURES_SETUP servoflow_installed LABELS install)
set_tests_properties(installed_cli PROPERTIES FIXTURES_REQUIRED servoflow_installed LABELS install
                     RESOURCE_LOCK servoflow_install_prefix)
