// servoflow/compare.hpp and `servoflow compare`: recordings written here with known offsets, so
// every maximum, RMS and first divergence is known exactly (dyadic values: the sums and
// differences are exact in double), plus missing samples, tolerance rules and bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "servoflow/compare.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace servoflow;

namespace {

fs::path out_dir(const std::string& name) {
  fs::path d = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / "compare" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string stamp(std::int64_t ns) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%lld.%09lld", static_cast<long long>(ns / 1000000000), static_cast<long long>(ns % 1000000000));
  return buf;
}

// One topic file in the recorder's layout: rows k = 0..n-1 at k ms, values from f(k, field).
void write_topic(const fs::path& dir, const std::string& file, const std::vector<std::string>& fields,
                 const std::vector<std::int64_t>& t_ns, const std::function<double(std::size_t, std::size_t)>& f) {
  std::ofstream out(dir / file);
  out << "t,seq";
  for (const auto& name : fields) out << "," << name;
  out << "\n";
  char buf[40];
  for (std::size_t k = 0; k < t_ns.size(); ++k) {
    out << stamp(t_ns[k]) << "," << k + 1;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%.17g", f(k, i));
      out << "," << buf;
    }
    out << "\n";
  }
}

std::vector<std::int64_t> ms(std::size_t n) {
  std::vector<std::int64_t> t;
  for (std::size_t k = 0; k < n; ++k) t.push_back(static_cast<std::int64_t>(k) * 1000000);
  return t;
}

double a_value(std::size_t k, std::size_t field) { return 0.125 * static_cast<double>(k) - 2.0 * static_cast<double>(field); }

const FieldDiff& field(const TopicDiff& d, const std::string& name) {
  for (const auto& f : d.fields)
    if (f.field == name) return f;
  throw std::runtime_error("no field " + name);
}

const TopicDiff& topic(const Comparison& c, const std::string& name) {
  for (const auto& d : c.topics)
    if (d.topic == name) return d;
  throw std::runtime_error("no topic " + name);
}

// A: ten rows; B: position.0 + 0.5 from row 4 on, velocity.0 + k/1024 on row k.
struct KnownOffsets {
  fs::path a, b;
  explicit KnownOffsets(const std::string& name) {
    a = out_dir(name + "/a");
    b = out_dir(name + "/b");
    const std::vector<std::string> fields{"position.0", "velocity.0"};
    write_topic(a, "x.state.csv", fields, ms(10), a_value);
    write_topic(b, "x.state.csv", fields, ms(10), [](std::size_t k, std::size_t i) {
      return a_value(k, i) + (i == 0 ? (k >= 4 ? 0.5 : 0.0) : static_cast<double>(k) / 1024.0);
    });
    write_topic(a, "x.command.csv", {"value.0"}, ms(10), a_value);
    write_topic(b, "x.command.csv", {"value.0"}, ms(10), a_value);
  }
};

}  // namespace

TEST(Compare, KnownOffsetsGiveExactMaximaRmsAndFirstDivergence) {
  KnownOffsets rec("offsets");
  CompareOptions o;
  o.tolerances = {parse_tolerance("position=0.25"), parse_tolerance("velocity.0=0.005")};
  const Comparison c = compare_recordings(open_recording(rec.a.string()), open_recording(rec.b.string()), o);
  ASSERT_EQ(c.topics.size(), 2u);
  EXPECT_TRUE(c.failed());

  const TopicDiff& cmd = topic(c, "/x/command");
  EXPECT_FALSE(cmd.failed());
  EXPECT_EQ(cmd.paired, 10u);
  EXPECT_EQ(field(cmd, "value.0").max_abs, 0.0);
  EXPECT_EQ(field(cmd, "value.0").rms, 0.0);

  const TopicDiff& st = topic(c, "/x/state");
  EXPECT_EQ(st.paired, 10u);
  EXPECT_EQ(st.missing_in_a + st.missing_in_b, 0u);
  const FieldDiff& p = field(st, "position.0");
  EXPECT_EQ(p.max_abs, 0.5);
  EXPECT_EQ(p.max_at_ns, 4000000);  // the first of the equal maxima
  EXPECT_EQ(p.rms, std::sqrt(6 * 0.25 / 10));
  EXPECT_EQ(p.beyond, 6u);
  ASSERT_TRUE(p.first_beyond_ns.has_value());
  EXPECT_EQ(*p.first_beyond_ns, 4000000);
  EXPECT_EQ(p.rule, "position=0.25");

  const FieldDiff& v = field(st, "velocity.0");
  EXPECT_EQ(v.max_abs, 9.0 / 1024);
  EXPECT_EQ(v.max_at_ns, 9000000);
  EXPECT_EQ(v.rms, std::sqrt(285.0 / (1024.0 * 1024.0) / 10));  // sum k^2, k = 0..9
  // k/1024 > 0.005 from k = 6 (6/1024 = 0.00586).
  EXPECT_EQ(v.beyond, 4u);
  EXPECT_EQ(*v.first_beyond_ns, 6000000);
  EXPECT_EQ(*st.first_divergence_ns(), 4000000);
}

TEST(Compare, RelativeToleranceScalesWithTheReference) {
  KnownOffsets rec("relative");
  CompareOptions o;
  // |d| = k/1024 against 0 + 0.005 * |A| = 0.005 * |0.125 k - 2|: beyond for k = 7, 8, 9.
  o.tolerances = {parse_tolerance("*=0.5"), parse_tolerance("/x/state:velocity=0,0.005")};
  const Comparison c = compare_recordings(open_recording(rec.a.string()), open_recording(rec.b.string()), o);
  const TopicDiff& st = topic(c, "/x/state");
  EXPECT_EQ(field(st, "position.0").beyond, 0u);  // * = 0.5 and the offset is exactly 0.5: not beyond
  const FieldDiff& v = field(st, "velocity.0");
  std::size_t expected = 0;
  std::int64_t first = -1;
  for (std::size_t k = 0; k < 10; ++k) {
    const double d = static_cast<double>(k) / 1024.0, ref = std::fabs(a_value(k, 1));
    if (d > 0.005 * ref) {
      ++expected;
      if (first < 0) first = static_cast<std::int64_t>(k) * 1000000;
    }
  }
  EXPECT_EQ(expected, 3u);
  EXPECT_EQ(v.beyond, expected);
  EXPECT_EQ(*v.first_beyond_ns, first);
  EXPECT_EQ(v.rule, "/x/state:velocity=0,0.005");
}

TEST(Compare, MissingSamplesOnEitherSideAndDecimatedReferences) {
  fs::path a = out_dir("missing/a"), b = out_dir("missing/b");
  // A: 0..9 ms plus a second sample at 9 ms (a driver's final safe state); B: 0..6 ms and 20 ms.
  std::vector<std::int64_t> ta = ms(10), tb = ms(7);
  ta.push_back(9000000);
  tb.push_back(20000000);
  write_topic(a, "m.t.csv", {"value.0"}, ta, a_value);
  write_topic(b, "m.t.csv", {"value.0"}, tb, a_value);
  const TopicDiff d = compare_topic(read_topic(a.string(), "/m/t"), read_topic(b.string(), "/m/t"), {});
  EXPECT_EQ(d.paired, 7u);
  EXPECT_EQ(d.missing_in_b, 4u);  // 7, 8, 9 and the second 9 ms sample
  EXPECT_EQ(*d.first_missing_in_b_ns, 7000000);
  EXPECT_EQ(d.missing_in_a, 1u);
  EXPECT_EQ(*d.first_missing_in_a_ns, 20000000);
  EXPECT_EQ(field(d, "value.0").max_abs, 0.0);
  EXPECT_TRUE(d.failed());
  EXPECT_EQ(*d.first_divergence_ns(), 7000000);

  // A decimated reference (every third sample of B): nothing missing with subset.
  fs::path g = out_dir("missing/golden"), full = out_dir("missing/full");
  std::vector<std::int64_t> every3;
  for (std::int64_t k = 0; k < 10; k += 3) every3.push_back(k * 1000000);
  write_topic(g, "m.t.csv", {"value.0"}, every3, [](std::size_t k, std::size_t i) { return a_value(3 * k, i); });
  write_topic(full, "m.t.csv", {"value.0"}, ms(10), a_value);
  CompareOptions sub;
  sub.subset = true;
  const TopicDiff s = compare_topic(read_topic(g.string(), "/m/t"), read_topic(full.string(), "/m/t"), sub);
  EXPECT_EQ(s.paired, 4u);
  EXPECT_EQ(s.missing_in_a, 0u);
  EXPECT_FALSE(s.failed());
  const TopicDiff strict = compare_topic(read_topic(g.string(), "/m/t"), read_topic(full.string(), "/m/t"), {});
  EXPECT_EQ(strict.missing_in_a, 6u);
  EXPECT_TRUE(strict.failed());
}

TEST(Compare, NanAndInfinityRules) {
  TopicRecording a, b;
  a.topic = b.topic = "/n";
  a.fields = b.fields = {"value.0"};
  a.t_ns = b.t_ns = {0, 1, 2, 3};
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  a.values = {{nan, inf, 1.0, nan}};
  b.values = {{nan, inf, nan, 1.0}};
  const TopicDiff d = compare_topic(a, b, {});
  const FieldDiff& f = field(d, "value.0");
  EXPECT_EQ(f.beyond, 2u);  // NaN = NaN and inf = inf; NaN against a number differs
  EXPECT_EQ(*f.first_beyond_ns, 2);
  EXPECT_EQ(f.max_abs, inf);
}

TEST(Compare, FieldsAndTopicsOnOneSideOnlyAreDifferences) {
  fs::path a = out_dir("shape/a"), b = out_dir("shape/b");
  write_topic(a, "s.q.csv", {"position.0", "position.1"}, ms(3), a_value);
  write_topic(b, "s.q.csv", {"position.0"}, ms(3), a_value);
  write_topic(a, "s.only_a.csv", {"value.0"}, ms(3), a_value);
  const Comparison c = compare_recordings(open_recording(a.string()), open_recording(b.string()), {});
  ASSERT_EQ(c.topics.size(), 2u);
  EXPECT_FALSE(topic(c, "/s/only_a").in_b);
  EXPECT_EQ(topic(c, "/s/q").fields_only_a, std::vector<std::string>{"position.1"});
  EXPECT_EQ(field(topic(c, "/s/q"), "position.0").max_abs, 0.0);
  EXPECT_TRUE(c.failed());
  // Restricted to the common topic, only the missing channel fails it.
  CompareOptions o;
  o.topics = {"/s/q"};
  EXPECT_EQ(compare_recordings(open_recording(a.string()), open_recording(b.string()), o).topics.size(), 1u);
  o.topics = {"/s/nope"};
  EXPECT_THROW(compare_recordings(open_recording(a.string()), open_recording(b.string()), o), RecordingError);
}

TEST(Compare, ToleranceRulesParseAndTheMostSpecificWins) {
  EXPECT_THROW(parse_tolerance("position"), std::invalid_argument);
  EXPECT_THROW(parse_tolerance("position="), std::invalid_argument);
  EXPECT_THROW(parse_tolerance("position=-1"), std::invalid_argument);
  EXPECT_THROW(parse_tolerance("position=1,"), std::invalid_argument);
  EXPECT_THROW(parse_tolerance("position=1,x"), std::invalid_argument);
  EXPECT_THROW(parse_tolerance("motor:position=1"), std::invalid_argument);  // a topic starts with '/'
  const ToleranceRule r = parse_tolerance("/m/s:velocity.1=1e-9,2e-6");
  EXPECT_EQ(r.topic, "/m/s");
  EXPECT_EQ(r.field, "velocity.1");
  EXPECT_EQ(r.tol.abs, 1e-9);
  EXPECT_EQ(r.tol.rel, 2e-6);
  EXPECT_TRUE(parse_tolerance("position=1").matches("/a", "position.12"));
  EXPECT_FALSE(parse_tolerance("position=1").matches("/a", "positionx.1"));
  EXPECT_FALSE(parse_tolerance("pos=1").matches("/a", "position.0"));

  TopicRecording a;
  a.topic = "/m/s";
  a.fields = {"velocity.0", "velocity.1", "position.0"};
  a.t_ns = {0};
  a.values = {{0}, {0}, {0}};
  CompareOptions o;
  o.tolerances = {parse_tolerance("/m/s:velocity.1=3"), parse_tolerance("velocity=2"), parse_tolerance("*=1")};
  const TopicDiff d = compare_topic(a, a, o);
  EXPECT_EQ(field(d, "velocity.0").tol.abs, 2);
  EXPECT_EQ(field(d, "velocity.1").tol.abs, 3);
  EXPECT_EQ(field(d, "position.0").tol.abs, 1);
}

TEST(CompareCli, ExitCodesReportAndPlot) {
  KnownOffsets rec("cli");
  const fs::path plot = rec.a.parent_path() / "diff.png";
  {
    test::Child c({"compare", rec.a.string(), rec.a.string()}, (rec.a.parent_path() / "same.txt").string());
    EXPECT_EQ(c.wait(), 0) << c.err();
    EXPECT_NE(test::slurp(rec.a.parent_path() / "same.txt").find("compare: within tolerance: 2 topics, 3 fields, 20 samples paired"),
              std::string::npos);
  }
  {
    const fs::path out = rec.a.parent_path() / "diff.txt";
    test::Child c({"compare", rec.a.string(), rec.b.string(), "--tol", "position=0.25", "--tol", "velocity=0.01", "--plot",
                   plot.string()},
                  out.string());
    EXPECT_EQ(c.wait(), 1) << c.err();
    const std::string text = test::slurp(out);
    EXPECT_NE(text.find("first divergence: /x/state position.0 at t = 0.004 s"), std::string::npos) << text;
    EXPECT_NE(text.find("DIFFERENT: 1 of 2 topics"), std::string::npos) << text;
    EXPECT_GT(fs::file_size(plot), 1000u);
  }
  {
    test::Child c({"compare", rec.a.string(), rec.b.string(), "--tol", "position=0.5", "--tol", "velocity=0.01"});
    EXPECT_EQ(c.wait(), 0) << c.err();  // 0.5 is not beyond 0.5
  }
}

TEST(CompareCli, BadInputSaysWhatIsWrong) {
  KnownOffsets rec("bad");
  {
    test::Child c({"compare", rec.a.string(), rec.b.string(), "--tol", "positon=1"});
    EXPECT_EQ(c.wait(), 2);
    EXPECT_NE(c.err().find("--tol positon=1: matches no compared field"), std::string::npos) << c.err();
    EXPECT_NE(c.err().find("position.0"), std::string::npos) << c.err();
  }
  {
    test::Child c({"compare", rec.a.string(), rec.b.string(), "--tol", "position=abc"});
    EXPECT_EQ(c.wait(), 2);
    EXPECT_NE(c.err().find("ABS 'abc' is not a number >= 0"), std::string::npos) << c.err();
  }
  {
    test::Child c({"compare", rec.a.string(), (rec.a.parent_path() / "nothing").string()});
    EXPECT_EQ(c.wait(), 2);  // CLI11: the path does not exist
  }
  {
    fs::path empty = out_dir("bad/empty");
    test::Child c({"compare", rec.a.string(), empty.string()});
    EXPECT_EQ(c.wait(), 1);
    EXPECT_NE(c.err().find("no recording in this folder"), std::string::npos) << c.err();
  }
  {
    std::ofstream(rec.b / "x.state.csv", std::ios::app) << "0.010000000,11,zz,1\n";
    test::Child c({"compare", rec.a.string(), rec.b.string()});
    EXPECT_EQ(c.wait(), 1);
    EXPECT_NE(c.err().find("x.state.csv:12: column position.0 is not a number: 'zz'"), std::string::npos) << c.err();
  }
  {
    test::Child c({"compare", rec.a.string(), rec.a.string(), "--topics", "/x/stat"});
    EXPECT_EQ(c.wait(), 1);
    EXPECT_NE(c.err().find("did you mean '/x/state'?"), std::string::npos) << c.err();
  }
}
