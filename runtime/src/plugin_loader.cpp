#include "plugin_loader.hpp"

#include <boost/dll/shared_library.hpp>
#include <boost/system/system_error.hpp>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "diagnostics.hpp"
#include "install_layout.hpp"

namespace fs = std::filesystem;

namespace servoflow {

PluginLibrary::~PluginLibrary() = default;

namespace {

std::vector<std::string> default_search_path() {
  std::vector<std::string> path;
  if (const char* env = std::getenv("SERVOFLOW_PLUGIN_PATH")) {
    std::stringstream s(env);
    std::string item;
    while (std::getline(s, item, ':'))
      if (!item.empty()) path.push_back(item);
  }
  path.push_back(install_layout().plugin_dir);
  return path;
}

// A string from a plugin's record, bounded: the record of another ABI is trusted no further.
std::string printable(const char* s) {
  if (s == nullptr) return "?";
  std::string out;
  for (std::size_t i = 0; s[i] != '\0' && i < 32; ++i) out += (s[i] >= 0x20 && s[i] < 0x7f) ? s[i] : '?';
  return out;
}

}  // namespace

PluginRegistry::PluginRegistry() : search_path_(default_search_path()) {}
PluginRegistry::PluginRegistry(std::vector<std::string> p) : search_path_(std::move(p)) {}

std::shared_ptr<PluginLibrary> PluginRegistry::load(const std::string& path) {
  std::string canonical = fs::weakly_canonical(path).string();
  for (const auto& l : loaded_)
    if (l->path == canonical) return l;
  auto lib = std::make_shared<PluginLibrary>();
  lib->path = canonical;
  try {
    lib->lib = std::make_unique<boost::dll::shared_library>(canonical, boost::dll::load_mode::rtld_now |
                                                                           boost::dll::load_mode::rtld_local);
  } catch (const boost::system::system_error& e) {
    if (!fs::exists(canonical)) throw PluginError("plugin library '" + path + "' does not exist");
    // Boost appends errno text that has nothing to do with dlopen; keep dlerror's part only.
    std::string what = e.what();
    std::size_t p = what.find("dlerror system message: ");
    std::size_t q = what.rfind(')');
    std::string detail = (p != std::string::npos && q != std::string::npos && q > p) ? what.substr(p + 24, q - p - 24) : what;
    throw PluginError("cannot load plugin library '" + path + "': " + detail);
  }
  if (!lib->lib->has("servoflow_plugin_info") || !lib->lib->has("servoflow_plugin_manifest"))
    throw PluginError("'" + path + "' is a shared library but not a servoflow plugin: it exports no "
                      "servoflow manifest (does a source include servoflow/sdk/plugin.hpp?)");
  const auto& info = lib->lib->get<const PluginInfo>("servoflow_plugin_info");
  if (info.magic != kPluginMagic)
    throw PluginError("'" + path + "' has an unreadable servoflow plugin record: it was built with an SDK older than "
                      "0.1 or is corrupt; rebuild it against servoflow SDK " + std::string(kSdkVersion) + " (ABI " +
                      std::to_string(kAbiVersion) + ")");
  if (info.abi_version != kAbiVersion)
    throw PluginError("'" + path + "' was built against servoflow SDK " + printable(info.sdk_version) + " (plugin ABI " +
                      std::to_string(info.abi_version) + "); this runtime is SDK " + kSdkVersion + " (ABI " +
                      std::to_string(kAbiVersion) + "): rebuild the plugin against this SDK");
  auto manifest_fn = lib->lib->get<const PluginManifest*()>("servoflow_plugin_manifest");
  lib->manifest = manifest_fn();
  if (lib->manifest == nullptr || lib->manifest->blocks == nullptr || lib->manifest->count == 0)
    throw PluginError("'" + path + "' registers no blocks (SERVOFLOW_REGISTER_BLOCK)");
  // Blocks are found by their family prefix: a block outside the file's family could never be made.
  const std::string file = fs::path(canonical).filename().string();
  const std::string family = file.rfind("libservoflow_", 0) == 0 && file.size() > 16 && file.compare(file.size() - 3, 3, ".so") == 0
                                 ? file.substr(13, file.size() - 16)
                                 : std::string(lib->manifest->library);
  for (std::size_t i = 0; i < lib->manifest->count; ++i) {
    const std::string name = lib->manifest->blocks[i].name;
    if (name.compare(0, family.size() + 1, family + ".") != 0)
      throw PluginError("'" + path + "' registers block '" + name + "', outside its family '" + family +
                        "' (a block FAMILY.NAME lives in libservoflow_FAMILY.so)");
  }
  loaded_.push_back(lib);
  return lib;
}

std::shared_ptr<PluginLibrary> PluginRegistry::library_for(const std::string& block_name) {
  std::string family = block_name.substr(0, block_name.find('.'));
  std::string file = "libservoflow_" + family + ".so";
  for (const auto& dir : search_path_) {
    fs::path candidate = fs::path(dir) / file;
    if (fs::exists(candidate)) return load(candidate.string());
  }
  std::vector<std::string> names = all_block_names();
  throw PluginError("no plugin library provides '" + block_name + "': " + file + " is not in " +
                    join(search_path_, ":") + " (set SERVOFLOW_PLUGIN_PATH); " + valid_list(block_name, names));
}

std::vector<std::shared_ptr<PluginLibrary>> PluginRegistry::load_all(std::vector<std::string>* errors) {
  std::vector<std::shared_ptr<PluginLibrary>> out;
  std::set<std::string> seen;
  for (const auto& dir : search_path_) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      std::string name = entry.path().filename().string();
      if (name.rfind("libservoflow_", 0) == 0 && entry.path().extension() == ".so") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      if (!seen.insert(f.filename().string()).second) continue;
      try {
        out.push_back(load(f.string()));
      } catch (const PluginError& e) {
        if (errors) errors->push_back(e.what());
      }
    }
  }
  return out;
}

std::vector<std::string> PluginRegistry::all_block_names() {
  std::vector<std::string> names;
  for (const auto& lib : load_all())
    for (std::size_t i = 0; i < lib->manifest->count; ++i) names.push_back(lib->manifest->blocks[i].name);
  std::sort(names.begin(), names.end());
  return names;
}

BlockHandle PluginRegistry::create(const std::string& block_name) {
  auto lib = library_for(block_name);
  std::vector<std::string> names;
  for (std::size_t i = 0; i < lib->manifest->count; ++i) {
    const BlockFactory& f = lib->manifest->blocks[i];
    if (block_name == f.name) {
      BlockHandle h;
      h.library = lib;
      h.factory = &f;
      h.block.reset(f.create());
      return h;
    }
    names.push_back(f.name);
  }
  throw PluginError("unknown block '" + block_name + "' in " + lib->path + "; " + valid_list(block_name, names));
}

}  // namespace servoflow
