# Benchmarks: built with the project, never run by ctest. Run: build/bin/bench_runtime
add_executable(bench_runtime bench_runtime.cpp)
target_include_directories(bench_runtime PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
target_link_libraries(bench_runtime PRIVATE servoflow::runtime servoflow_msgs)
target_compile_definitions(bench_runtime PRIVATE SERVOFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SERVOFLOW_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/test_plugins")
set_target_properties(bench_runtime PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The hardware path: round trip through the emulator's pty, deadlines met in realtime mode.
# Run: build/bin/bench_board [seconds]
add_executable(bench_board bench_board.cpp)
target_link_libraries(bench_board PRIVATE servoflow::runtime servoflow::board)
target_compile_definitions(bench_board PRIVATE SERVOFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SERVOFLOW_BINARY="$<TARGET_FILE:servoflow>")
set_target_properties(bench_board PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(bench_board servoflow)

# The two-link hybrid model as one hand-written loop, the yardstick of graphs/two_link/hybrid.yaml
# (tests/bench/two_link_vs_monolithic.sh). Plain C++: no framework, no components.
add_executable(bench_two_link_monolithic bench_two_link_monolithic.cpp)
set_target_properties(bench_two_link_monolithic PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Cost per call of the chain components (FK, IK, RNE, dtau/dt, plant step) on graphs/arm6 and
# the two-link URDF. Run: build/bin/bench_chain
find_package(yaml-cpp REQUIRED)
add_executable(bench_chain bench_chain.cpp)
target_link_libraries(bench_chain PRIVATE servoflow::chain yaml-cpp)
target_compile_definitions(bench_chain PRIVATE SERVOFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_chain PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Recording cost: the motor_pid sample stream to CSV and to MCAP, side by side (issue 15).
# Run: build/bin/bench_recording [--repeat N] [--with-run]
add_executable(bench_recording bench_recording.cpp)
target_include_directories(bench_recording PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
target_link_libraries(bench_recording PRIVATE servoflow::runtime)
target_compile_definitions(bench_recording PRIVATE SERVOFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_recording PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
