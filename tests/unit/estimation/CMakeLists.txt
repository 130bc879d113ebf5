# The Kalman filter tests drive a simulated plant with the sources' seeded Gaussian noise, and
# ../kinematics/alloc_counter.hpp (malloc wrapped) proves predict/update do not allocate.
servoflow_family_tests(DEPS servoflow::sources)
if(TARGET test_estimation)
  target_link_options(test_estimation PRIVATE -Wl,--wrap=malloc)
endif()
