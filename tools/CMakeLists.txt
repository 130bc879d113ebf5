add_executable(servoflow servoflow/main.cpp servoflow/board_emu.cpp)
target_link_libraries(servoflow PRIVATE servoflow::runtime CLI11::CLI11 spdlog::spdlog
                      servoflow::board servoflow::motor servoflow::estimation)
set_target_properties(servoflow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS servoflow RUNTIME DESTINATION bin)
