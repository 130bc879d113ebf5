#include "install_layout.hpp"

#include <dlfcn.h>

#include <filesystem>

namespace servoflow {

namespace {

namespace fs = std::filesystem;

InstallLayout find_layout() {
  InstallLayout l;
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&install_layout), &info) != 0 && info.dli_fname != nullptr) {
    std::error_code ec;
    l.library = fs::canonical(info.dli_fname, ec).string();
  }
  const fs::path dir = fs::path(l.library).parent_path();
  std::error_code ec;
  l.build_tree = !l.library.empty() && fs::equivalent(dir, SERVOFLOW_BUILD_RUNTIME_DIR, ec);
  if (l.build_tree || l.library.empty()) {
    l.plugin_dir = SERVOFLOW_BUILD_PLUGIN_DIR;
    l.view_dir = SERVOFLOW_BUILD_VIEW_DIR;
    l.data_dir = SERVOFLOW_SOURCE_DIR;
  } else {
    const fs::path prefix = dir.parent_path();
    l.plugin_dir = (dir / "servoflow" / "plugins").string();
    l.view_dir = (prefix / "share" / "servoflow" / "view").string();
    l.data_dir = (prefix / "share" / "servoflow").string();
  }
  return l;
}

}  // namespace

const InstallLayout& install_layout() {
  static const InstallLayout layout = find_layout();
  return layout;
}

}  // namespace servoflow
