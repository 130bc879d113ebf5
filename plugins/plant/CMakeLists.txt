servoflow_add_plugin(plant SOURCES dc_motor_plant.cpp DEPS servoflow::motor servoflow::estimation)
