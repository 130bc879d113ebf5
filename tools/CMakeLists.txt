file(GLOB servoflow_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/servoflow/*.cpp)
add_executable(servoflow ${servoflow_cli_sources})
target_link_libraries(servoflow PRIVATE servoflow::runtime CLI11::CLI11 spdlog::spdlog
                      servoflow::board servoflow::motor servoflow::estimation servoflow::plants servoflow::pwm_map
                      servoflow::kinematics servoflow::dynamics servoflow::control servoflow::statistics yaml-cpp)
target_compile_definitions(servoflow PRIVATE SERVOFLOW_DEFAULT_JOG_GRAPH="${PROJECT_SOURCE_DIR}/graphs/examples/jog.yaml")
set_target_properties(servoflow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS servoflow RUNTIME DESTINATION bin)

# servoflow view's page: tools/view/ plus uPlot, installed by npm into the build tree at build
# time (pinned by tools/view/package-lock.json) and served by the view from there.
find_program(SERVOFLOW_NPM npm)
if(NOT SERVOFLOW_NPM)
  message(FATAL_ERROR "npm not found: 'servoflow view' needs npm at build time to install its plot library (uPlot) "
                      "into the build tree. Run tools/setup.sh (it installs npm), or install npm and re-run cmake.")
endif()
set(view_stamp ${CMAKE_CURRENT_BINARY_DIR}/view_assets.stamp)
add_custom_command(
  OUTPUT ${view_stamp}
  COMMAND ${CMAKE_COMMAND} -DNPM=${SERVOFLOW_NPM} -DSRC_DIR=${CMAKE_CURRENT_SOURCE_DIR}/view
          -DNPM_DIR=${CMAKE_CURRENT_BINARY_DIR}/view_npm -DOUT_DIR=${SERVOFLOW_VIEW_BUILD_DIR} -DSTAMP=${view_stamp}
          -P ${PROJECT_SOURCE_DIR}/cmake/ServoflowViewAssets.cmake
  DEPENDS view/index.html view/view.js view/package.json view/package-lock.json ${PROJECT_SOURCE_DIR}/cmake/ServoflowViewAssets.cmake
  COMMENT "servoflow view: page and uPlot (npm ci) into ${SERVOFLOW_VIEW_BUILD_DIR}"
  VERBATIM)
add_custom_target(servoflow_view_assets ALL DEPENDS ${view_stamp})
add_dependencies(servoflow servoflow_view_assets)
install(DIRECTORY ${SERVOFLOW_VIEW_BUILD_DIR}/ DESTINATION share/servoflow/view)
