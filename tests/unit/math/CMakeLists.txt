servoflow_family_tests()
# ../kinematics/alloc_counter.hpp wraps malloc to prove the per-step calls do not allocate.
if(TARGET test_math)
  target_link_options(test_math PRIVATE -Wl,--wrap=malloc)
endif()
