#pragma once
// Registration of a plugin library's blocks. One SERVOFLOW_PLUGIN per library:
//
//   SERVOFLOW_PLUGIN("control",
//       SERVOFLOW_BLOCK("control.pid", PidBlock, "PID with limits and anti-windup"),
//       SERVOFLOW_BLOCK("control.hybrid", HybridBlock, "..."))
//
// It exports two C symbols the loader reads before touching anything virtual:
//   servoflow_plugin_info      plain data: magic, ABI version (a hash of the SDK headers, computed
//                              by CMake), compiler; checked first
//   servoflow_plugin_manifest  the block names, descriptions and factories
// Ports and parameter schemas are read from a block made with default parameters.

#include <cstddef>
#include <cstdint>

#include "servoflow/block.hpp"

#ifndef SERVOFLOW_ABI_VERSION
#error "SERVOFLOW_ABI_VERSION must be defined by the build (link servoflow::sdk)"
#endif

namespace servoflow {

constexpr std::uint32_t kPluginMagic = 0x5346504Cu;  // "SFPL"

struct PluginInfo {
  std::uint32_t magic;
  std::uint64_t abi_version;
  const char* compiler;
};

struct BlockFactory {
  const char* name;
  const char* description;
  Block* (*create)();
};

struct PluginManifest {
  const char* library;
  const BlockFactory* blocks;
  std::size_t count;
};

constexpr std::uint64_t kAbiVersion = SERVOFLOW_ABI_VERSION;

}  // namespace servoflow

#define SERVOFLOW_STRINGIFY_(x) #x
#define SERVOFLOW_STRINGIFY(x) SERVOFLOW_STRINGIFY_(x)

#define SERVOFLOW_BLOCK(name, Class, description) \
  ::servoflow::BlockFactory { name, description, +[]() -> ::servoflow::Block* { return new Class(); } }

#define SERVOFLOW_PLUGIN(library_name, ...)                                                      \
  extern "C" __attribute__((visibility("default"))) const ::servoflow::PluginInfo               \
      servoflow_plugin_info = {::servoflow::kPluginMagic, ::servoflow::kAbiVersion,             \
                               "gcc " __VERSION__};                                             \
  namespace {                                                                                    \
  const ::servoflow::BlockFactory servoflow_block_factories_[] = {__VA_ARGS__};                 \
  const ::servoflow::PluginManifest servoflow_manifest_ = {                                      \
      library_name, servoflow_block_factories_,                                                  \
      sizeof(servoflow_block_factories_) / sizeof(servoflow_block_factories_[0])};              \
  }                                                                                              \
  extern "C" __attribute__((visibility("default"))) const ::servoflow::PluginManifest*          \
  servoflow_plugin_manifest() {                                                                  \
    return &servoflow_manifest_;                                                                 \
  }
