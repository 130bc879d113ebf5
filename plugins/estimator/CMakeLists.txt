servoflow_add_plugin(estimator SOURCES encoder_estimator.cpp DEPS servoflow::estimation)
