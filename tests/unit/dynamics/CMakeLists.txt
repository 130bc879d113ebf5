# The Debian liborocos-kdl-dev config exports no imported target: orocos_kdl_LIBRARIES is the
# plain library name "orocos-kdl" and the headers sit in /usr/include.
find_package(orocos_kdl 1.4 REQUIRED)
servoflow_family_tests(DEPS ${orocos_kdl_LIBRARIES})
if(TARGET test_dynamics AND orocos_kdl_INCLUDE_DIRS)
  target_include_directories(test_dynamics SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
endif()
