cmake_minimum_required(VERSION 3.20)
project(servoflow VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(SERVOFLOW_BUILD_TESTS "Build the unit, plugin and graph tests" ${PROJECT_IS_TOP_LEVEL})
option(SERVOFLOW_BUILD_BENCH "Build the benchmarks under tests/bench" ${PROJECT_IS_TOP_LEVEL})
# The board protocol's libFuzzer target (tests/fuzz), built with clang++ and run by ctest for a
# bounded number of inputs. Needs clang and libclang-rt-14-dev (tools/setup.sh installs them).
option(SERVOFLOW_FUZZ "Build and test the libFuzzer target of the board protocol (needs clang++)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Everything below the pure components needs the middleware stack.
option(SERVOFLOW_COMPONENTS_ONLY "Build only components/ and their unit tests (no DDS, no runtime)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ServoflowHelpers)

add_compile_options(-Wall -Wextra)

add_subdirectory(components)
if(NOT SERVOFLOW_COMPONENTS_ONLY)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps 2.9 REQUIRED)
  find_package(yaml-cpp REQUIRED)
  find_package(spdlog REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
  find_package(Threads REQUIRED)
  find_package(OpenSSL 3 REQUIRED)   # servoflow security: credentials made and checked with libcrypto
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)  # servoflow view (Debian's split build)
  pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)  # MCAP chunk compression
  find_package(ZLIB REQUIRED)  # MCAP's CRC-32
  # servoflow view's page (tools/view/ plus uPlot from npm) is assembled here at build time.
  set(SERVOFLOW_VIEW_BUILD_DIR ${CMAKE_BINARY_DIR}/share/servoflow/view)
  add_subdirectory(runtime)
  add_subdirectory(plugins)
  add_subdirectory(tools)
endif()

if(SERVOFLOW_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
