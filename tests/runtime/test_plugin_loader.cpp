// Plugin loading: the search path, the checks made before anything virtual is called, and the
// lifetime rule (a library stays loaded while a block made from it exists).

#include <gtest/gtest.h>

#include <string>

#include "plugin_loader.hpp"

using namespace servoflow;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}

const std::string kDir = SERVOFLOW_TEST_PLUGIN_DIR;

TEST(PluginLoader, MissingLibraryNamesTheFileAndThePath) {
  PluginRegistry r({kDir, "/nonexistent/plugins"});
  std::string e = error_of([&] { r.create("motorz.pid"); });
  EXPECT_NE(e.find("no plugin library provides 'motorz.pid': libservoflow_motorz.so is not in " + kDir +
                   ":/nonexistent/plugins"),
            std::string::npos)
      << e;
}

TEST(PluginLoader, LibraryWithoutManifestIsRefused) {
  PluginRegistry r({kDir});
  std::string e = error_of([&] { r.load(kDir + "/libservoflow_nomanifest.so"); });
  EXPECT_NE(e.find("is a shared library but not a servoflow plugin"), std::string::npos) << e;
}

TEST(PluginLoader, AbiMismatchIsRefusedBeforeAnyCall) {
  PluginRegistry r({kDir});
  std::string e = error_of([&] { r.create("wrongabi.nothing"); });
  const std::string file = kDir + "/libservoflow_wrongabi.so";
  EXPECT_NE(e.find("'" + file + "' was built against servoflow SDK 9.9.9 (plugin ABI " + std::to_string(kAbiVersion + 1) +
                   "); this runtime is SDK " + SERVOFLOW_SDK_VERSION + " (ABI " + std::to_string(kAbiVersion) +
                   "): rebuild the plugin against this SDK"),
            std::string::npos)
      << e;
}

TEST(PluginLoader, RecordOfAnSdkBefore01IsRefusedByItsMagic) {
  PluginRegistry r({kDir});
  std::string e = error_of([&] { r.create("oldrecord.nothing"); });
  EXPECT_NE(e.find("libservoflow_oldrecord.so' has an unreadable servoflow plugin record: it was built with an SDK older "
                   "than 0.1 or is corrupt"),
            std::string::npos)
      << e;
}

TEST(PluginLoader, BlockOutsideTheLibrarysFamilyIsRefused) {
  PluginRegistry r({kDir});
  std::string e = error_of([&] { r.create("stray.nothing"); });
  EXPECT_NE(e.find("libservoflow_stray.so' registers block 'other.nothing', outside its family 'stray'"), std::string::npos)
      << e;
}

TEST(PluginLoader, FileThatIsNotALibrary) {
  PluginRegistry r({kDir});
  std::string e = error_of([&] { r.load(SERVOFLOW_SOURCE_DIR "/CMakeLists.txt"); });
  EXPECT_NE(e.find("cannot load plugin library"), std::string::npos) << e;
  EXPECT_NE(e.find("invalid ELF header"), std::string::npos) << "dlerror's own text is kept: " << e;
  EXPECT_NE(error_of([&] { r.load(kDir + "/libservoflow_absent.so"); }).find("does not exist"), std::string::npos);
}

TEST(PluginLoader, UnknownBlockListsTheLibrarysBlocks) {
  PluginRegistry r({kDir});
  std::string e = error_of([&] { r.create("test.sorce"); });
  EXPECT_NE(e.find("unknown block 'test.sorce'"), std::string::npos) << e;
  // The manifest is sorted by name, whatever order the sources register in.
  EXPECT_NE(e.find("did you mean 'test.source'? valid: test.alloc, test.delay, test.driver, test.fault, test.gain, test.nan, "
                   "test.source, "
                   "test.throw"),
            std::string::npos)
      << e;
}

TEST(PluginLoader, LoadAllSkipsAndReportsBadLibraries) {
  PluginRegistry r({kDir});
  std::vector<std::string> errors;
  auto libs = r.load_all(&errors);
  ASSERT_EQ(libs.size(), 1u);
  EXPECT_STREQ(libs[0]->manifest->library, "test");
  EXPECT_EQ(errors.size(), 4u);  // nomanifest, wrongabi, oldrecord, stray
}

TEST(PluginLoader, BlockKeepsItsLibraryLoaded) {
  BlockHandle h;
  {
    PluginRegistry r({kDir});
    h = r.create("test.source");
  }  // the registry and its list of libraries are gone
  ASSERT_TRUE(h.block);
  EXPECT_EQ(h.library.use_count(), 1);
  ParamSchema s;
  h.block->declare_params(s);  // virtual calls into the library still work
  EXPECT_EQ(s.entries().size(), 7u);
  StepContext ctx;
  EXPECT_TRUE(h.block->step(ctx).is_ok());
}

}  // namespace
