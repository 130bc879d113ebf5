#pragma once
// Finds plugin libraries (libservoflow_<family>.so) along the search path, checks their plain-data
// info record before anything virtual is called, and creates blocks. A block handle keeps its
// library loaded for as long as the block exists (the block is destroyed first).

#include <memory>
#include <string>
#include <vector>

#include "servoflow/sdk/block.hpp"
#include "servoflow/sdk/plugin_abi.hpp"

namespace boost::dll {
class shared_library;
}

namespace servoflow {

class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PluginLibrary {
  std::string path;
  std::unique_ptr<boost::dll::shared_library> lib;
  const PluginManifest* manifest = nullptr;
  ~PluginLibrary();
};

struct BlockHandle {
  std::shared_ptr<PluginLibrary> library;
  std::unique_ptr<Block> block;
  const BlockFactory* factory = nullptr;
  BlockHandle() = default;
  BlockHandle(BlockHandle&&) = default;
  BlockHandle& operator=(BlockHandle&& o) noexcept {
    block.reset();  // destroy the old block while its library is still loaded
    block = std::move(o.block);
    library = std::move(o.library);
    factory = o.factory;
    return *this;
  }
  ~BlockHandle() { block.reset(); }  // before `library` is released
};

class PluginRegistry {
 public:
  // SERVOFLOW_PLUGIN_PATH (colon-separated), then the plugin folder beside this library
  // (PREFIX/lib/servoflow/plugins installed, <build>/plugins in the build tree).
  PluginRegistry();
  explicit PluginRegistry(std::vector<std::string> search_path);

  const std::vector<std::string>& search_path() const { return search_path_; }

  // Loads one library file, checking it is a servoflow plugin of this ABI. Throws PluginError.
  std::shared_ptr<PluginLibrary> load(const std::string& path);
  // The library for block "family.name": libservoflow_family.so, first found on the path.
  std::shared_ptr<PluginLibrary> library_for(const std::string& block_name);
  // Every plugin library on the path (first occurrence of each file name); bad ones are reported in `errors`.
  std::vector<std::shared_ptr<PluginLibrary>> load_all(std::vector<std::string>* errors = nullptr);
  // All block names on the path, for "did you mean" lists.
  std::vector<std::string> all_block_names();

  BlockHandle create(const std::string& block_name);

 private:
  std::vector<std::string> search_path_;
  std::vector<std::shared_ptr<PluginLibrary>> loaded_;
};

}  // namespace servoflow
