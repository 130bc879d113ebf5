file(GLOB servoflow_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/servoflow/*.cpp)
add_executable(servoflow ${servoflow_cli_sources})
target_link_libraries(servoflow PRIVATE servoflow::runtime CLI11::CLI11 spdlog::spdlog
                      servoflow::board servoflow::motor servoflow::estimation)
set_target_properties(servoflow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS servoflow RUNTIME DESTINATION bin)
