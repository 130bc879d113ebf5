servoflow_family_tests()
# alloc_counter.hpp wraps malloc to prove the per-step calls do not allocate.
if(TARGET test_kinematics)
  target_link_options(test_kinematics PRIVATE -Wl,--wrap=malloc)
endif()
