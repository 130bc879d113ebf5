// Graph loading and validation: every file in graphs/bad/ must fail with the messages its
// "# expect:" lines give (file:line:column, node, key, what is valid); good graphs must load with
// variants, overrides and includes applied.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "graph_builder.hpp"
#include "graph_spec.hpp"

namespace fs = std::filesystem;
using namespace servoflow;

namespace {

const fs::path kGraphs = fs::path(SERVOFLOW_SOURCE_DIR) / "tests/runtime/graphs";

// "# expect: TEXT" must appear in the errors; "# expect-not: TEXT" must not (no follow-on noise).
std::vector<std::string> expectations(const fs::path& file, const std::string& tag = "# expect: ") {
  std::vector<std::string> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(tag, 0) == 0) out.push_back(line.substr(tag.size()));
  return out;
}

// Loads and builds; returns the diagnostics text ("" if the graph is valid).
std::string errors_of(const std::string& file, const LoadOptions& opt = {}) {
  PluginRegistry registry({SERVOFLOW_TEST_PLUGIN_DIR});
  try {
    build_graph(load_graph(file, opt), registry);
  } catch (const GraphError& e) {
    return e.what();
  }
  return "";
}

class BadGraph : public ::testing::TestWithParam<std::string> {};

TEST_P(BadGraph, FailsWithTheExpectedMessages) {
  fs::path file = kGraphs / "bad" / GetParam();
  std::vector<std::string> expected = expectations(file);
  ASSERT_FALSE(expected.empty()) << file << " has no '# expect:' line";
  // Paths in messages are as given: relative to the working directory of the test.
  std::string text = errors_of(fs::relative(file).string());
  ASSERT_FALSE(text.empty()) << file << " loaded without an error";
  for (const auto& e : expected) EXPECT_NE(text.find(e), std::string::npos) << "missing: " << e << "\nin:\n" << text;
  for (const auto& e : expectations(file, "# expect-not: "))
    EXPECT_EQ(text.find(e), std::string::npos) << "unexpected: " << e << "\nin:\n" << text;
}

std::vector<std::string> bad_files() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(kGraphs / "bad"))
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Files, BadGraph, ::testing::ValuesIn(bad_files()), [](const auto& info) {
  std::string n = info.param.substr(0, info.param.size() - 5);
  return n;
});

fs::path write_temp(const std::string& name, const std::string& text) {
  fs::path dir = fs::temp_directory_path() / "servoflow_test_graphs";
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

const char* kGood = R"(
graph: good
include: [)" SERVOFLOW_SOURCE_DIR R"(/tests/runtime/graphs/definitions.yaml]
clock: {mode: lockstep, period: 1ms, duration: 0.5s}
nodes:
  src:
    plugin: test.source
    params: {slope: 2.0, offset: "${robot.offset}"}
    outputs: {out: /x}
  g:
    plugin: test.gain
    rate: 500Hz
    params: {gain: "${robot.gain}"}
    inputs: {in: /x}
    outputs: {out: /y}
variants:
  fast:
    clock: {period: 0.5ms}
    nodes:
      g: {params: {gain: 5.0}}
  swap:
    nodes:
      g: {plugin: test.delay}
  remove:
    nodes:
      g: null
)";

TEST(GraphLoader, ParsesClockRatesAndIncludes) {
  fs::path f = write_temp("good.yaml", kGood);
  GraphSpec g = load_graph(f.string());
  EXPECT_EQ(g.name, "good");
  EXPECT_EQ(g.clock.period_ns, 1'000'000);
  EXPECT_EQ(g.clock.duration_ns, 500'000'000);
  ASSERT_EQ(g.nodes.size(), 2u);
  EXPECT_EQ(g.nodes[0].period_ns, 1'000'000);  // the clock period when no rate is given
  EXPECT_EQ(g.nodes[1].period_ns, 2'000'000);  // 500 Hz
  EXPECT_TRUE(g.definitions.root["robot"]);
}

TEST(GraphLoader, VariantsOverlayInOrder) {
  fs::path f = write_temp("good.yaml", kGood);
  GraphSpec g = load_graph(f.string(), LoadOptions{{"fast"}, {}, {}});
  EXPECT_EQ(g.clock.period_ns, 500'000);
  EXPECT_EQ(g.clock.duration_ns, 500'000'000);  // untouched keys survive the overlay
  EXPECT_EQ(g.nodes[1].params["gain"].as<double>(), 5.0);
  EXPECT_EQ(g.nodes[1].plugin, "test.gain");

  GraphSpec s = load_graph(f.string(), LoadOptions{{"swap"}, {}, {}});
  EXPECT_EQ(s.nodes[1].plugin, "test.delay");
  EXPECT_TRUE(s.nodes[1].params.IsNull()) << "a new plugin starts with fresh params";

  GraphSpec r = load_graph(f.string(), LoadOptions{{"remove"}, {}, {}});
  EXPECT_EQ(r.nodes.size(), 1u);
}

TEST(GraphLoader, OverlaysApplyLikeVariantsAfterThemAndBeforeSets) {
  // What `servoflow tune` does to substitute a relay or a step for a PID node.
  fs::path f = write_temp("good.yaml", kGood);
  LoadOptions o;
  o.variants = {"fast"};
  o.overlays = {"{nodes: {g: {plugin: test.delay, params: {steps: 3}, inputs: {in: null, other: /x}}}}"};
  o.sets = {"g.steps=4"};
  GraphSpec g = load_graph(f.string(), o);
  EXPECT_EQ(g.clock.period_ns, 500'000);  // the variant still applies
  ASSERT_EQ(g.nodes.size(), 2u);
  EXPECT_EQ(g.nodes[1].plugin, "test.delay");
  EXPECT_FALSE(g.nodes[1].params["gain"]) << "a new plugin starts with fresh params";
  EXPECT_EQ(g.nodes[1].params["steps"].as<int>(), 4);  // --set comes last
  ASSERT_EQ(g.nodes[1].inputs.size(), 1u);             // null removed 'in'
  EXPECT_EQ(g.nodes[1].inputs[0].port, "other");
  LoadOptions bad;
  bad.overlays = {"{nodes: {g: {plugin: [unclosed"};
  try {
    load_graph(f.string(), bad);
    FAIL() << "a malformed overlay loaded";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("overlay 1"), std::string::npos) << e.what();
  }
}

TEST(GraphLoader, UnknownVariantListsTheValidOnes) {
  fs::path f = write_temp("good.yaml", kGood);
  try {
    load_graph(f.string(), LoadOptions{{"fsat"}, {}, {}});
    FAIL() << "expected an error";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("no variant 'fsat'; did you mean 'fast'? valid: fast, swap, remove"),
              std::string::npos)
        << e.what();
  }
}

TEST(GraphLoader, SetOverridesAreYamlTyped) {
  fs::path f = write_temp("good.yaml", kGood);
  GraphSpec g = load_graph(f.string(), LoadOptions{{}, {"g.gain=7", "src.nested.deep=[1, 2]", "clock.duration=2s"}, {}});
  EXPECT_EQ(g.nodes[1].params["gain"].as<double>(), 7.0);
  EXPECT_EQ(g.nodes[0].params["nested"]["deep"].size(), 2u);
  EXPECT_EQ(g.clock.duration_ns, 2'000'000'000);
  EXPECT_EQ(g.nodes[0].params["slope"].as<double>(), 2.0) << "siblings of an override survive";

  try {
    load_graph(f.string(), LoadOptions{{}, {"gg.gain=1"}, {}});
    FAIL();
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("--set names no node or definition 'gg'; did you mean 'g'?"), std::string::npos)
        << e.what();
  }
  // An override that is the wrong type is reported as coming from the command line.
  std::string text = errors_of(f.string(), LoadOptions{{}, {"g.gain=high"}, {}});
  EXPECT_NE(text.find("<command line>: error: node 'g': key 'gain': expected number, found 'high'"), std::string::npos)
      << text;
}

// --set on a definition of an included file (robot.gain): every node that refers to it sees the
// new value; a node and a definition of the same name, or a definition that is not a map, are
// refused with a message saying so.
TEST(GraphLoader, SetOverridesADefinitionForEveryNodeThatUsesIt) {
  fs::path f = write_temp("good.yaml", kGood);
  GraphSpec g = load_graph(f.string(), LoadOptions{{}, {"robot.gain=9", "robot.extra.deep=1"}, {}});
  EXPECT_EQ(g.definitions.root["robot"]["gain"].as<double>(), 9.0);
  EXPECT_EQ(g.definitions.root["robot"]["extra"]["deep"].as<int>(), 1);
  EXPECT_EQ(g.definitions.root["robot"]["offset"].as<double>(), 0.25) << "siblings survive";
  EXPECT_EQ(errors_of(f.string(), LoadOptions{{}, {"robot.gain=9"}, {}}), "");
  // The node binds the overridden definition: a wrong type there is an error of node g.
  std::string text = errors_of(f.string(), LoadOptions{{}, {"robot.gain=high"}, {}});
  EXPECT_NE(text.find("node 'g'"), std::string::npos) << text;
  EXPECT_NE(text.find("'high'"), std::string::npos) << text;

  fs::path clash = write_temp("clash.yaml", std::string(kGood) + R"(
  robot:
    nodes:
      robot: {plugin: test.source, outputs: {out: /r}}
)");
  try {
    load_graph(clash.string(), LoadOptions{{"robot"}, {"robot.gain=2"}, {}});
    FAIL() << "expected an error";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("'robot' is both a node and a definition of"), std::string::npos) << e.what();
  }
}

// --set never changes a value for anyone but the path it names: a map reached through a ${ref}
// becomes a map of references to the definition's entries (the plant's arm changes, the model
// that also uses ${arm} does not), a map shared by a YAML alias is copied on the way (joint2's Km
// changes, joint1's stays), and a numeric part indexes a list.
TEST(GraphLoader, SetChangesOnlyThePathItNames) {
  fs::path defs = write_temp("study_defs.yaml", R"(
arm: {m1: 1.0, m2: 2.0}
motors:
  joint1: &motor {Km: 0.02, R: 0.1}
  joint2: *motor
slopes: [1.0, 2.0, 3.0]
)");
  fs::path f = write_temp("study.yaml", "include: [" + defs.string() + R"(]
nodes:
  plant: {plugin: test.source, params: {arm: "${arm}", slopes: "${slopes}", k: [1, 2, 3]}, outputs: {out: /x}}
  model: {plugin: test.source, params: {arm: "${arm}"}, outputs: {out: /y}}
)");
  GraphSpec g = load_graph(f.string(), LoadOptions{{}, {"plant.arm.m1=1.5", "motors.joint2.Km=0.03", "plant.k.1=5",
                                                        "plant.slopes.2=7"}, {}});
  const YAML::Node arm = g.nodes[0].params["arm"];
  EXPECT_EQ(arm["m1"].as<double>(), 1.5);
  EXPECT_EQ(arm["m2"].as<std::string>(), "${arm.m2}") << "the rest still refers to the definition";
  EXPECT_EQ(g.nodes[1].params["arm"].as<std::string>(), "${arm}") << "the model keeps the nominal arm";
  EXPECT_EQ(g.definitions.root["arm"]["m1"].as<double>(), 1.0);
  EXPECT_EQ(g.definitions.root["motors"]["joint2"]["Km"].as<double>(), 0.03);
  EXPECT_EQ(g.definitions.root["motors"]["joint2"]["R"].as<double>(), 0.1);
  EXPECT_EQ(g.definitions.root["motors"]["joint1"]["Km"].as<double>(), 0.02) << "the &motor alias is not shared";
  const YAML::Node k = g.nodes[0].params["k"];
  ASSERT_TRUE(k.IsSequence());
  EXPECT_EQ(k[0].as<int>() * 100 + k[1].as<int>() * 10 + k[2].as<int>(), 153);
  const YAML::Node slopes = g.nodes[0].params["slopes"];
  ASSERT_TRUE(slopes.IsSequence());
  EXPECT_EQ(slopes[0].as<std::string>(), "${slopes.0}");
  EXPECT_EQ(slopes[2].as<double>(), 7.0);
  EXPECT_EQ(g.definitions.root["slopes"][2].as<double>(), 3.0);

  try {
    load_graph(f.string(), LoadOptions{{}, {"plant.k.3=1"}, {}});
    FAIL() << "an index past the list's end loaded";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("--set: 'k' is a list of 3; '3' is not an index of it"), std::string::npos)
        << e.what();
  }
}

// The binder follows references into lists (${robot.slopes.1}), as --set's copies write them.
TEST(GraphLoader, ReferencesIndexLists) {
  fs::path f = write_temp("list_ref.yaml", "include: [" SERVOFLOW_SOURCE_DIR R"(/tests/runtime/graphs/definitions.yaml]
nodes:
  src: {plugin: test.source, params: {slope: "${robot.slopes.1}", offset: "${robot.slopes.5}"}, outputs: {out: /x}}
)");
  const std::string text = errors_of(f.string());
  EXPECT_NE(text.find("reference ${robot.slopes.5}: 'robot.slopes' is a list of 2; '5' is not an index of it"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("slopes.1"), std::string::npos) << text;
}

TEST(GraphLoader, DurationsAndRates) {
  std::int64_t ns = 0;
  EXPECT_TRUE(parse_duration_ns("200ms", ns));
  EXPECT_EQ(ns, 200'000'000);
  EXPECT_TRUE(parse_duration_ns("0.2 s", ns));
  EXPECT_EQ(ns, 200'000'000);
  EXPECT_TRUE(parse_duration_ns("5", ns));
  EXPECT_EQ(ns, 5'000'000'000);
  EXPECT_FALSE(parse_duration_ns("5 parsecs", ns));
  EXPECT_FALSE(parse_duration_ns("-1s", ns));
  EXPECT_TRUE(parse_rate_period_ns("10kHz", ns));
  EXPECT_EQ(ns, 100'000);
  EXPECT_TRUE(parse_rate_period_ns("100 Hz", ns));
  EXPECT_EQ(ns, 10'000'000);
  EXPECT_FALSE(parse_rate_period_ns("0Hz", ns));
}

TEST(Validator, ScheduleRunsBlocksWithoutFeedthroughFirstInALoop) {
  fs::path f = write_temp("loop.yaml", R"(
nodes:
  g: {plugin: test.gain, inputs: {in: /d}, outputs: {out: /g}}
  d: {plugin: test.delay, inputs: {in: /g}, outputs: {out: /d}}
)");
  PluginRegistry registry({SERVOFLOW_TEST_PLUGIN_DIR});
  BuiltGraph b = build_graph(load_graph(f.string()), registry);
  ASSERT_EQ(b.schedule.size(), 2u);
  EXPECT_EQ(b.nodes[static_cast<std::size_t>(b.schedule[0])].spec->name, "d");
  EXPECT_EQ(b.nodes[static_cast<std::size_t>(b.schedule[1])].spec->name, "g");
}

TEST(Validator, CanonicalUnits) {
  EXPECT_EQ(canonical_unit("N m"), "N*m");
  EXPECT_EQ(canonical_unit("Nm"), "N*m");
  EXPECT_EQ(canonical_unit("N\xC2\xB7m"), "N*m");
  EXPECT_EQ(canonical_unit(""), "1");
  EXPECT_NE(canonical_unit("rad"), canonical_unit("rad/s"));
}

}  // namespace

namespace {

const char* kFreshness = R"(
clock: {period: 1ms}
nodes:
  src: {plugin: test.source, outputs: {out: /x}}
  slow: {plugin: test.source, rate: 10Hz, outputs: {out: /s}}
  d: {plugin: test.driver, inputs: {in: /x}, outputs: {out: /y}}
  e: {plugin: test.driver, inputs: {in: /s}, outputs: {out: /z}}
  f:
    plugin: test.gain
    max_age: 3 periods
    inputs: {in: {topic: /x, max_age: 4ms}}
    outputs: {out: /w}
  h: {plugin: test.gain, max_age: 3 periods, inputs: {in: /s}, outputs: {out: /v}}
  n: {plugin: test.gain, inputs: {in: /x}, outputs: {out: /u}}
)";

const DeclaredPort& input_of(const BuiltGraph& g, const std::string& node) {
  for (const auto& n : g.nodes)
    if (n.spec->name == node) return n.inputs.front();
  throw std::runtime_error("no node " + node);
}

}  // namespace

TEST(GraphLoader, FreshnessBoundsDefaultForDriversAndResolveWritersPeriods) {
  fs::path f = write_temp("freshness.yaml", kFreshness);
  PluginRegistry registry({SERVOFLOW_TEST_PLUGIN_DIR});
  BuiltGraph g = build_graph(load_graph(f.string()), registry);
  // A driver's input without a bound: 5 of its writer's periods, at least 20 ms.
  EXPECT_EQ(input_of(g, "d").max_age_ns, 20'000'000);
  EXPECT_TRUE(input_of(g, "d").max_age_default);
  EXPECT_EQ(input_of(g, "e").max_age_ns, 500'000'000);
  // The input's own bound wins over the node's; "N periods" is of the writer.
  EXPECT_EQ(input_of(g, "f").max_age_ns, 4'000'000);
  EXPECT_FALSE(input_of(g, "f").max_age_default);
  EXPECT_EQ(input_of(g, "h").max_age_ns, 300'000'000);
  EXPECT_EQ(input_of(g, "n").max_age_ns, 0) << "only drivers get a default";
  EXPECT_EQ(g.spec.find_node("d")->on_stale, OnStale::fault);
}

TEST(GraphLoader, SetReachesANodesSafetyKeys) {
  fs::path f = write_temp("freshness.yaml", kFreshness);
  LoadOptions o;
  o.sets = {"d.max_age=50ms", "d.on_stale=hold_safe", "d.guards.saturation={level: 0.9, window: 0.2s}", "d.gain=2"};
  PluginRegistry registry({SERVOFLOW_TEST_PLUGIN_DIR});
  BuiltGraph g = build_graph(load_graph(f.string(), o), registry);
  EXPECT_EQ(input_of(g, "d").max_age_ns, 50'000'000);
  EXPECT_FALSE(input_of(g, "d").max_age_default);
  const NodeSpec& d = *g.spec.find_node("d");
  EXPECT_EQ(d.on_stale, OnStale::hold_safe);
  EXPECT_TRUE(d.guards.saturation.on);
  EXPECT_DOUBLE_EQ(d.guards.saturation.level, 0.9);
  EXPECT_EQ(d.guards.saturation.window_ns, 200'000'000);
  EXPECT_DOUBLE_EQ(d.params["gain"].as<double>(), 2.0) << "other keys are still parameters";
  o.sets = {"d.guards.saturation=null"};
  EXPECT_FALSE(load_graph(f.string(), o).find_node("d")->guards.any()) << "null turns a guard off";
}
