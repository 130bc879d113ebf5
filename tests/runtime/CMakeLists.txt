# Runtime tests: graph loader, parameter binding, plugin loader, validator, executor, CLI.
# Test plugins go to <build>/test_plugins so they never show up in a user's plugin listing.
set(test_plugin_dir ${CMAKE_BINARY_DIR}/test_plugins)

servoflow_add_plugin(test SOURCES plugins/test_blocks.cpp OUTPUT_DIRECTORY ${test_plugin_dir} NO_INSTALL)

add_library(servoflow_plugin_nomanifest MODULE plugins/no_manifest.cpp)
set_target_properties(servoflow_plugin_nomanifest PROPERTIES OUTPUT_NAME servoflow_nomanifest
                      LIBRARY_OUTPUT_DIRECTORY ${test_plugin_dir})

# Built as if against another SDK (another ABI number), and as the SDK before 0.1 built plugins.
add_library(servoflow_plugin_wrongabi MODULE plugins/wrong_abi.cpp)
target_link_libraries(servoflow_plugin_wrongabi PRIVATE servoflow::sdk)
set_target_properties(servoflow_plugin_wrongabi PROPERTIES OUTPUT_NAME servoflow_wrongabi
                      LIBRARY_OUTPUT_DIRECTORY ${test_plugin_dir})
add_library(servoflow_plugin_oldrecord MODULE plugins/old_record.cpp)
set_target_properties(servoflow_plugin_oldrecord PROPERTIES OUTPUT_NAME servoflow_oldrecord
                      LIBRARY_OUTPUT_DIRECTORY ${test_plugin_dir})

servoflow_add_plugin(stray SOURCES plugins/stray_family.cpp OUTPUT_DIRECTORY ${test_plugin_dir} NO_INSTALL)

file(GLOB runtime_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test_runtime ${runtime_tests})
target_include_directories(test_runtime PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
target_link_libraries(test_runtime PRIVATE servoflow::runtime yaml-cpp GTest::gtest GTest::gtest_main)
target_compile_definitions(test_runtime PRIVATE
  SERVOFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SERVOFLOW_TEST_PLUGIN_DIR="${test_plugin_dir}"
  SERVOFLOW_BINARY="$<TARGET_FILE:servoflow>")
add_dependencies(test_runtime servoflow servoflow_plugin_test servoflow_plugin_nomanifest servoflow_plugin_wrongabi
                 servoflow_plugin_oldrecord servoflow_plugin_stray)
gtest_discover_tests(test_runtime
  PROPERTIES LABELS runtime ENVIRONMENT "SERVOFLOW_PLUGIN_PATH=${test_plugin_dir}"
  DISCOVERY_TIMEOUT 60)

# The monitoring tests watch realtime graphs: one at a time, so the rate checks see an unloaded clock.
add_executable(test_monitor monitor/test_monitor.cpp)
target_include_directories(test_monitor PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_monitor PRIVATE GTest::gtest GTest::gtest_main)
target_compile_definitions(test_monitor PRIVATE SERVOFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SERVOFLOW_BINARY="$<TARGET_FILE:servoflow>")
add_dependencies(test_monitor servoflow servoflow_plugin_test)
gtest_discover_tests(test_monitor
  PROPERTIES LABELS monitor RUN_SERIAL TRUE ENVIRONMENT "SERVOFLOW_PLUGIN_PATH=${test_plugin_dir}"
  DISCOVERY_TIMEOUT 60)
