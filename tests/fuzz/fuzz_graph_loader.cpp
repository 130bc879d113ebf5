// libFuzzer target of the graph loader: any bytes, as a graph file with the project's robot files
// beside it (so includes resolve), must load or fail with a GraphError; any other exception, an
// abort, a hang, a sanitizer report or an error only the loader's safety net caught is a bug.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "graph_spec.hpp"

namespace fs = std::filesystem;

namespace {

// A private folder holding copies of graphs/*/*.yaml (flattened; the later of two equal names
// wins, which is fine: both are valid robot files) where each input is written as fuzz.yaml.
std::string work_file() {
  char tmpl[] = "/tmp/servoflow_fuzz_graph_XXXXXX";
  if (!mkdtemp(tmpl)) std::abort();
  const fs::path dir = tmpl;
  for (const auto& family : fs::directory_iterator(fs::path(SERVOFLOW_SOURCE_DIR) / "graphs"))
    if (family.is_directory())
      for (const auto& f : fs::directory_iterator(family.path()))
        if (f.path().extension() == ".yaml")
          fs::copy_file(f.path(), dir / f.path().filename(), fs::copy_options::overwrite_existing);
  return (dir / "fuzz.yaml").string();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = work_file();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    servoflow::LoadOptions options;
    // The overlay and --set paths go through the same merge code as the file's own variants.
    options.sets = {"clock.duration=1s"};
    servoflow::load_graph(path, options);
  } catch (const servoflow::GraphError& e) {
    // The loader's safety net caught a shape its checks missed: a finding, so fail loudly.
    for (const auto& d : e.diagnostics().errors())
      if (d.node.empty() && d.message.rfind(servoflow::kUnexpectedStructure, 0) == 0) {
        std::fprintf(stderr, "%s\n", e.what());
        std::abort();
      }
  }
  return 0;
}
