servoflow_plugin_family(DEPS servoflow::estimation servoflow::kinematics servoflow::board_link)
set_target_properties(servoflow_plugin_estimator PROPERTIES INSTALL_RPATH "$ORIGIN/../..")
