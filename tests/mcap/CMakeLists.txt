# MCAP recording format: the CDR encoder, the writer, the reader, run --format mcap, and the
# Foxglove WebSocket bridge (the same CDR, live); checked
# against independent readers: eProsima Fast CDR (the C++ CDR library ROS 2's rmw_fastrtps uses)
# and Foxglove's @mcap/core, @foxglove/rosmsg and @foxglove/rosmsg2-serialization in Node.js,
# installed by npm into the build tree at build time from tests/mcap/package-lock.json.
find_program(SERVOFLOW_NODE NAMES node nodejs)
if(NOT SERVOFLOW_NODE)
  message(FATAL_ERROR "node not found: the MCAP tests read recordings back with Foxglove's Node.js libraries. "
                      "Run tools/setup.sh (it installs npm, which brings Node.js).")
endif()
set(mcap_npm_dir ${CMAKE_CURRENT_BINARY_DIR}/node_tools)
set(mcap_npm_stamp ${CMAKE_CURRENT_BINARY_DIR}/node_tools.stamp)
add_custom_command(
  OUTPUT ${mcap_npm_stamp}
  COMMAND ${CMAKE_COMMAND} -DNPM=${SERVOFLOW_NPM} -DSRC_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DNPM_DIR=${mcap_npm_dir}
          -DCHECK=@mcap/core/package.json -DSTAMP=${mcap_npm_stamp} -DWHAT=test_mcap
          -P ${PROJECT_SOURCE_DIR}/cmake/ServoflowNodeModules.cmake
  DEPENDS package.json package-lock.json ${PROJECT_SOURCE_DIR}/cmake/ServoflowNodeModules.cmake
  COMMENT "test_mcap: @mcap/core and Foxglove's ROS 2 decoders (npm ci) into ${mcap_npm_dir}"
  VERBATIM)
add_custom_target(servoflow_mcap_node_tools ALL DEPENDS ${mcap_npm_stamp})

file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test_mcap ${sources})
target_include_directories(test_mcap PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src ${PROJECT_SOURCE_DIR}/tests/runtime)
target_link_libraries(test_mcap PRIVATE servoflow::runtime fastcdr yaml-cpp GTest::gtest GTest::gtest_main)
target_compile_definitions(test_mcap PRIVATE
  SERVOFLOW_NODE="${SERVOFLOW_NODE}"
  SERVOFLOW_MCAP_NODE_PATH="${mcap_npm_dir}/node_modules"
  SERVOFLOW_MCAP_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/read_mcap.cjs"
  SERVOFLOW_FOXGLOVE_CLIENT="${CMAKE_CURRENT_SOURCE_DIR}/foxglove_client.cjs"
  SERVOFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SERVOFLOW_BINARY="$<TARGET_FILE:servoflow>"
  SERVOFLOW_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
add_dependencies(test_mcap servoflow_mcap_node_tools servoflow)
gtest_discover_tests(test_mcap PROPERTIES LABELS mcap DISCOVERY_TIMEOUT 60)
