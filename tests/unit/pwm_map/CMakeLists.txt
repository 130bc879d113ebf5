# The drum motor and cable-robot plant tests live here (they need the PWM map and, for the plant,
# the kinematics library), hence the extra dependency.
servoflow_family_tests(DEPS servoflow::kinematics)
# ../kinematics/alloc_counter.hpp wraps malloc to prove the plant step does not allocate.
if(TARGET test_pwm_map)
  target_link_options(test_pwm_map PRIVATE -Wl,--wrap=malloc)
endif()
