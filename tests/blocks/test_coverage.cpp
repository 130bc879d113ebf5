// Every block registered in plugins/ has a harness test here: a new block's name must appear in a
// plugin_block("...") or board_block("...") call of this folder, so adding a block means adding its test.

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "block_test.hpp"

namespace fs = std::filesystem;

namespace servoflow::test {
namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::set<std::string> names_in(const fs::path& dir, const std::regex& pattern) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".cpp") continue;
    const std::string text = read(e.path());
    for (std::sregex_iterator it(text.begin(), text.end(), pattern), end; it != end; ++it) names.insert((*it)[1]);
  }
  return names;
}

TEST(Coverage, EveryRegisteredBlockHasAHarnessTest) {
  const fs::path src = SERVOFLOW_SOURCE_DIR;
  const auto registered = names_in(src / "plugins", std::regex(R"re(SERVOFLOW_REGISTER_BLOCK\([^,]+,\s*"([a-z_]+\.[a-z_]+)")re"));
  const auto tested = names_in(src / "tests" / "blocks", std::regex(R"re((?:plugin|board)_block\("([a-z_]+\.[a-z_]+)"\))re"));
  EXPECT_EQ(registered.size(), 58u) << "plugins/ registers another set of blocks: update this count";
  for (const auto& name : registered) EXPECT_TRUE(tested.count(name)) << name << " has no test in tests/blocks";
}

}  // namespace
}  // namespace servoflow::test
