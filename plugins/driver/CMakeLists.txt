servoflow_add_plugin(driver SOURCES sim_driver.cpp DEPS servoflow::motor)
