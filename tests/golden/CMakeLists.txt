# Golden regressions (docs/replay.md#golden-regressions): each of the papers' main runs is rerun
# and compared with its decimated reference in this folder by `servoflow compare` (golden.sh
# check). DDS domain 157, one run at a time (each takes well under a second).
foreach(spec "motor_pid;157" "two_link_hybrid;157" "icasbot_eq19;157")
  list(GET spec 0 name)
  list(GET spec 1 domain)
  add_test(NAME Golden.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden.sh check ${name} $<TARGET_FILE:servoflow> ${domain})
  set_tests_properties(Golden.${name} PROPERTIES LABELS golden RESOURCE_LOCK servoflow_dds_domain_${domain})
endforeach()
