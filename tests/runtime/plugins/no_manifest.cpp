// A shared library that is not a servoflow plugin (no SERVOFLOW_PLUGIN).
extern "C" __attribute__((visibility("default"))) int servoflow_test_not_a_plugin() { return 42; }
