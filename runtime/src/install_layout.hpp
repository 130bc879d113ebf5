#pragma once
// Where the runtime finds its plugins, the view's page and the shipped graphs: beside this very
// library. Installed, libservoflow.so is PREFIX/lib/libservoflow.so, so plugins are in
// PREFIX/lib/servoflow/plugins and data in PREFIX/share/servoflow (a moved prefix still works;
// nothing is compiled in). Loaded from the build tree, the build's own folders and the source
// tree's graphs are used instead.

#include <string>

namespace servoflow {

struct InstallLayout {
  bool build_tree = false;
  std::string library;     // this libservoflow.so, canonical
  std::string plugin_dir;  // PREFIX/lib/servoflow/plugins or <build>/plugins
  std::string view_dir;    // PREFIX/share/servoflow/view or <build>/share/servoflow/view
  std::string data_dir;    // PREFIX/share/servoflow or the source tree (graphs/ below both)
};

const InstallLayout& install_layout();

}  // namespace servoflow
