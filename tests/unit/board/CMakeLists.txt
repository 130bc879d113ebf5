servoflow_family_tests()
# ../kinematics/alloc_counter.hpp wraps malloc to prove the parser and the per-step client calls
# do not allocate.
if(TARGET test_board)
  target_link_options(test_board PRIVATE -Wl,--wrap=malloc)
endif()
