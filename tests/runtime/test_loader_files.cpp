// The graph and experiment loaders against whatever a user may name as a file: each case gets
// one clear error naming the file (GraphError / ExperimentError), never an abort, a hang or a
// silent exit.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "graph_spec.hpp"
#include "servoflow/experiment.hpp"

namespace fs = std::filesystem;
using namespace servoflow;

namespace {

class LoaderFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/servoflow_loader_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  // The loader's message for `path`, or "" when it loaded.
  static std::string graph_error(const std::string& path) {
    try {
      load_graph(path);
    } catch (const GraphError& e) {
      return e.what();
    }
    return "";
  }
  // A graph including `target` (a path, quoted into YAML).
  std::string graph_including(const std::string& target) {
    return write("g.yaml", "graph: g\ninclude: [\"" + target + "\"]\nnodes: {}\n");
  }

  fs::path dir_;
};

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "missing: " << (part) << "\nin: " << (text)

TEST_F(LoaderFiles, MissingFile) {
  std::string e = graph_error((dir_ / "nope.yaml").string());
  EXPECT_HAS(e, "nope.yaml");
  EXPECT_HAS(e, "no such file");
}

TEST_F(LoaderFiles, DirectoryWhereAFileIsExpected) {
  std::string e = graph_error(dir_.string());
  EXPECT_HAS(e, "it is a directory");
  // The crash of old: `include: [.]` threw std::ios_base::failure out of the loader.
  e = graph_error(graph_including("."));
  EXPECT_HAS(e, "g.yaml:2:");
  EXPECT_HAS(e, "it is a directory");
}

TEST_F(LoaderFiles, EmptyFileSaysSo) {
  std::string e = graph_error(write("empty.yaml", ""));
  EXPECT_HAS(e, "empty.yaml:1:1");
  EXPECT_HAS(e, "empty file");
  e = graph_error(write("blank.yaml", "\n# only a comment\n\n"));
  EXPECT_HAS(e, "empty file");
}

TEST_F(LoaderFiles, BinaryFileIsRefusedBeforeParsing) {
  std::string bytes = "graph: g\n";
  bytes += std::string("\x7f" "ELF\0\0\x01", 7);
  std::string e = graph_error(write("bin.yaml", bytes));
  EXPECT_HAS(e, "binary file");
  EXPECT_HAS(e, "offset 13");
}

TEST_F(LoaderFiles, HugeFileIsRefusedWithoutReadingIt) {
  std::string p = (dir_ / "huge.yaml").string();
  { std::ofstream(p) << "graph: g\n"; }
  ASSERT_EQ(truncate(p.c_str(), 200ll << 20), 0);  // sparse: nothing is written
  std::string e = graph_error(p);
  EXPECT_HAS(e, "huge.yaml");
  EXPECT_HAS(e, "MiB are refused");
}

TEST_F(LoaderFiles, DeeplyNestedDocumentIsASyntaxError) {
  std::string deep = "graph: g\nnodes: " + std::string(100000, '[') + "\n";
  std::string e = graph_error(write("deep.yaml", deep));
  EXPECT_HAS(e, "deep.yaml:");
  EXPECT_HAS(e, "YAML syntax");
}

TEST_F(LoaderFiles, IncludeOfADeviceOrAFifoIsRefusedWithoutOpeningIt) {
  // /dev/zero would be read forever and a fifo would block in open(): both must be refused first.
  std::string e = graph_error(graph_including("/dev/zero"));
  EXPECT_HAS(e, "g.yaml:2:");
  EXPECT_HAS(e, "a character device");
  std::string fifo = (dir_ / "fifo.yaml").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  e = graph_error(graph_including(fifo));
  EXPECT_HAS(e, "a fifo");
}

TEST_F(LoaderFiles, IncludeOfANameTooLongForTheFileSystem) {
  // Found by the loader's fuzz target: std::filesystem threw out of the include-cycle check.
  std::string e = graph_error(graph_including(std::string(5000, 'x') + ".yaml"));
  EXPECT_HAS(e, "g.yaml:2:");
  EXPECT_HAS(e, "File name too long");
}

TEST_F(LoaderFiles, UnreadableFileGivesTheSystemsReason) {
  // Root reads any file whatever its mode; /proc/self/mem is a regular file whose read fails.
  std::string e = graph_error("/proc/self/mem");
  EXPECT_HAS(e, "/proc/self/mem");
  EXPECT_HAS(e, "cannot read");
}

TEST_F(LoaderFiles, ExperimentLoaderSharesTheChecks) {
  auto experiment_error = [](const std::string& path) -> std::string {
    try {
      load_experiment(path);
    } catch (const ExperimentError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_HAS(experiment_error(dir_.string()), "it is a directory");
  EXPECT_HAS(experiment_error(write("e.yaml", "")), "empty file");
}

}  // namespace
