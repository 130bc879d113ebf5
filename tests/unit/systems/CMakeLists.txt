servoflow_family_tests()
# ../kinematics/alloc_counter.hpp wraps malloc to prove that step() does not allocate.
if(TARGET test_systems)
  target_link_options(test_systems PRIVATE -Wl,--wrap=malloc)
endif()
