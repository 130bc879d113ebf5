servoflow_plugin_family(DEPS servoflow::motor servoflow::board_link)
# libservoflow_board_link.so sits in <build>/lib (installed to lib/): plugins are installed to
# lib/servoflow/plugins.
set_target_properties(servoflow_plugin_driver PROPERTIES INSTALL_RPATH "$ORIGIN/../..")
