# Helper functions shared by components/, plugins/ and tests/.

# servoflow_add_subdirectories()
# Adds every immediate subfolder that has a CMakeLists.txt, in name order: a new component family,
# plugin family or test folder needs no edit of its parent.
function(servoflow_add_subdirectories)
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child IN LISTS children)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()

# servoflow_add_component(NAME [SOURCES ...] [DEPS ...])
# A pure-maths library (Eigen + std only) at components/NAME, included as <NAME/file.hpp>.
# Header-only when no SOURCES are given. Installed and exported as servoflow::NAME (headers in
# include/servoflow/components/NAME, found as <NAME/file.hpp> there too).
function(servoflow_add_component name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  set(target servoflow_${name})
  set(includes $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/components> $<INSTALL_INTERFACE:include/servoflow/components>)
  if(ARG_SOURCES)
    add_library(${target} STATIC ${ARG_SOURCES})
    target_include_directories(${target} PUBLIC ${includes})
    target_link_libraries(${target} PUBLIC Eigen3::Eigen ${ARG_DEPS})
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${includes})
    target_link_libraries(${target} INTERFACE Eigen3::Eigen ${ARG_DEPS})
  endif()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  add_library(servoflow::${name} ALIAS ${target})
  install(TARGETS ${target} EXPORT servoflowTargets ARCHIVE DESTINATION lib/servoflow)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/components/${name}/ DESTINATION include/servoflow/components/${name}
          FILES_MATCHING PATTERN "*.hpp")
endfunction()

# servoflow_add_unit_test(NAME SOURCES ... DEPS ...)
# One gtest executable; every TEST in it becomes a ctest case.
function(servoflow_add_unit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main ${ARG_DEPS})
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endfunction()

# servoflow_component_family([DEPS ...])
# Called from components/<family>/CMakeLists.txt: every .cpp in the folder goes into
# servoflow_<family> (header-only INTERFACE library when there is none).
function(servoflow_component_family)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  get_filename_component(family ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  servoflow_add_component(${family} SOURCES ${sources} DEPS ${ARG_DEPS})
endfunction()

# servoflow_family_tests([DEPS ...])
# Called from tests/unit/<family>/CMakeLists.txt: all test_*.cpp there form test_<family>.
function(servoflow_family_tests)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  get_filename_component(family ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
  if(sources)
    servoflow_add_unit_test(test_${family} SOURCES ${sources} DEPS servoflow::${family} ${ARG_DEPS})
  endif()
endfunction()

include(${CMAKE_CURRENT_LIST_DIR}/ServoflowPlugin.cmake)  # servoflow_add_plugin(), also installed

# servoflow_plugin_family([DEPS ...])
# Called from plugins/<family>/CMakeLists.txt: every .cpp there goes into libservoflow_<family>.so,
# the library the loader opens for block names "<family>.*".
function(servoflow_plugin_family)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  get_filename_component(family ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  servoflow_add_plugin(${family} SOURCES ${sources} DEPS ${ARG_DEPS})
endfunction()
