servoflow_family_tests()
# ../kinematics/alloc_counter.hpp wraps malloc to prove that step() does not allocate.
if(TARGET test_filters)
  target_link_options(test_filters PRIVATE -Wl,--wrap=malloc)
endif()
