# Not a block family: the process-wide registry of board connections that driver.serial_board and
# estimator.serial_board share. It is a SHARED library on purpose: the two blocks live in two
# plugin modules (libservoflow_driver.so, libservoflow_estimator.so), and only a library both
# load, rather than a static one copied into each, has ONE registry per process.
add_library(servoflow_board_link SHARED board_link.cpp)
target_include_directories(servoflow_board_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(servoflow_board_link PUBLIC servoflow::board)
set_target_properties(servoflow_board_link PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
  OUTPUT_NAME servoflow_board_link)
add_library(servoflow::board_link ALIAS servoflow_board_link)
install(TARGETS servoflow_board_link LIBRARY DESTINATION lib)
