# Tool tests: the recording reader and its time-stamp join, experiment files (good and bad),
# `servoflow experiment` and `servoflow plot` run as child processes, and the two-link ablation
# experiment end to end; the ICaSbot calibration and `servoflow fit`; `servoflow compare` and `servoflow replay`. One binary, test_tools, from every test_*.cpp here. DDS domains 100-119, 133-135 (replay), 180-189 (calibration) and 225-226 (studies, the process executor).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test_tools ${sources})
target_include_directories(test_tools PRIVATE ${PROJECT_SOURCE_DIR}/tests/runtime)  # test_util.hpp
target_link_libraries(test_tools PRIVATE servoflow::runtime servoflow::pwm_map yaml-cpp GTest::gtest GTest::gtest_main)
target_compile_definitions(test_tools PRIVATE
  SERVOFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SERVOFLOW_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output"
  SERVOFLOW_BINARY="$<TARGET_FILE:servoflow>")
add_dependencies(test_tools servoflow)
foreach(family control driver dynamics estimator kinematics plant pwm_map trajectory)
  add_dependencies(test_tools servoflow_plugin_${family})
endforeach()
gtest_discover_tests(test_tools PROPERTIES LABELS tools DISCOVERY_TIMEOUT 60)

# docs/cli.md's option reference is generated from --help-all (tools/update_cli_docs.sh); this
# fails when a verb or option changed and the page was not regenerated.
add_test(NAME CliDocs.MatchHelpAll COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_docs.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:servoflow>)
set_tests_properties(CliDocs.MatchHelpAll PROPERTIES LABELS tools)
# docs/blocks.md, the blocks reference, is generated from the registry the same way.
add_test(NAME BlocksDocs.MatchRegistry COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/blocks_docs.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:servoflow>)
set_tests_properties(BlocksDocs.MatchRegistry PROPERTIES LABELS tools)
