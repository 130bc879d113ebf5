# A servoflow plugin built outside servoflow's source tree, against the installed package only:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/servoflow/prefix && cmake --build build
#   (cd build && ctest)
#   SERVOFLOW_PLUGIN_PATH=build/plugins servoflow run graphs/motor_lead_lag.yaml
# The family "mylib" becomes build/plugins/libservoflow_mylib.so with the blocks mylib.lead_lag and
# mylib.lowpass (one source file each); `cmake --install build` puts it in lib/servoflow/plugins.
cmake_minimum_required(VERSION 3.20)
project(mylib VERSION 0.1.0 LANGUAGES CXX)

find_package(servoflow 0.1 REQUIRED)

# The maths, free of the SDK (std only): what the unit tests check and the blocks adapt.
add_library(mylib_filters INTERFACE)
target_include_directories(mylib_filters INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(mylib_filters INTERFACE cxx_std_17)

servoflow_add_plugin(mylib SOURCES src/lead_lag.cpp src/lowpass.cpp DEPS mylib_filters)

option(MYLIB_BUILD_TESTS "Build the block tests (needs GoogleTest)" ON)
if(MYLIB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(test_mylib test/test_lead_lag.cpp test/test_lowpass.cpp)
  target_link_libraries(test_mylib PRIVATE servoflow::testing mylib_filters GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_mylib PRIVATE MYLIB_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins")
  add_dependencies(test_mylib servoflow_plugin_mylib)
  gtest_discover_tests(test_mylib DISCOVERY_TIMEOUT 60)
endif()
