# Graphs across hosts (network namespaces, discovery server) and DDS Security. The namespace
# tests need root and skip with a message without it; they run one at a time (realtime runs).
add_library(servoflow_test_netns STATIC ${PROJECT_SOURCE_DIR}/tests/support/netns.cpp)
target_include_directories(servoflow_test_netns PUBLIC ${PROJECT_SOURCE_DIR}/tests/support)

add_executable(test_net test_hosts.cpp test_security.cpp)
target_include_directories(test_net PRIVATE ${PROJECT_SOURCE_DIR}/tests/runtime ${PROJECT_SOURCE_DIR}/runtime/src)
target_link_libraries(test_net PRIVATE servoflow_test_netns servoflow::runtime yaml-cpp GTest::gtest GTest::gtest_main)
target_compile_definitions(test_net PRIVATE SERVOFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SERVOFLOW_BINARY="$<TARGET_FILE:servoflow>")
add_dependencies(test_net servoflow)
gtest_discover_tests(test_net PROPERTIES LABELS net RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60)
