// servoflow view against a realtime graph in another process: the HTTP API returns the samples
// the graph itself recorded (same stamps, same values), decimated to the asked-for bound, and a
// headless Chromium loading the page plots them (the page's status element counts the points it
// received). A screenshot of the page is kept in the test's output folder.

#include <gtest/gtest.h>
#include <httplib.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace fs = std::filesystem;
using servoflow::test::Child;
using servoflow::test::read_csv;
using servoflow::test::slurp;

namespace {

const std::string kGraph = SERVOFLOW_SOURCE_DIR "/graphs/examples/motor_pid.yaml";
const std::string kDomain = "161";
const std::string kTopic = "/motor/plant_state";

std::string find_on_path(const std::vector<std::string>& names) {
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/bin:/bin";
  for (const auto& name : names) {
    std::size_t start = 0;
    while (start <= p.size()) {
      std::size_t end = p.find(':', start);
      if (end == std::string::npos) end = p.size();
      fs::path candidate = fs::path(p.substr(start, end - start)) / name;
      if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
      start = end + 1;
    }
  }
  return "";
}

// The numbers of the JSON array that follows `"key":[` at or after `from` (null -> NaN).
std::vector<double> json_array(const std::string& json, const std::string& key, std::size_t from = 0) {
  std::vector<double> out;
  std::size_t p = json.find("\"" + key + "\":[", from);
  if (p == std::string::npos) return out;
  p = json.find('[', p) + 1;
  std::size_t end = json.find(']', p);
  std::string body = json.substr(p, end - p);
  std::size_t q = 0;
  while (q < body.size()) {
    std::size_t c = body.find(',', q);
    if (c == std::string::npos) c = body.size();
    std::string item = body.substr(q, c - q);
    out.push_back(item == "null" ? std::nan("") : std::stod(item));
    q = c + 1;
  }
  return out;
}

// The arrays of numbers inside `"key":[[...],[...]]`.
std::vector<std::vector<double>> json_arrays(const std::string& json, const std::string& key) {
  std::vector<std::vector<double>> out;
  std::size_t p = json.find("\"" + key + "\":[");
  if (p == std::string::npos) return out;
  p = json.find('[', p) + 1;
  while (p < json.size() && json[p] == '[') {
    std::size_t end = json.find(']', p);
    out.push_back(json_array("\"a\":" + json.substr(p, end - p + 1), "a"));
    p = end + 1;
    if (p < json.size() && json[p] == ',') ++p;
  }
  return out;
}

long long json_int(const std::string& json, const std::string& key) {
  std::size_t p = json.find("\"" + key + "\":");
  return p == std::string::npos ? -1 : std::stoll(json.substr(p + key.size() + 3));
}

struct Fixture {
  fs::path out = fs::path(SERVOFLOW_TEST_OUTPUT_DIR);
  fs::path tmp = fs::temp_directory_path() / ("servoflow_view_" + std::to_string(getpid()));
  Fixture() {
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    fs::create_directories(out);
  }
  ~Fixture() { fs::remove_all(tmp); }
};

// headless Chromium with a fresh profile; `extra` chooses --dump-dom or --screenshot.
std::vector<std::string> chromium_args(const fs::path& profile, const std::vector<std::string>& extra,
                                       const std::string& url) {
  // --run-all-compositor-stages-before-draw: without it a --screenshot under a virtual-time
  // budget sometimes never finished here (1 run in 3).
  std::vector<std::string> a{"--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                             "--disable-background-networking", "--disable-component-update", "--disable-sync",
                             "--hide-scrollbars", "--window-size=1280,1150", "--run-all-compositor-stages-before-draw",
                             "--virtual-time-budget=4000", "--user-data-dir=" + profile.string()};
  a.insert(a.end(), extra.begin(), extra.end());
  a.push_back(url);
  return a;
}

// Runs headless Chromium; one that has not finished within a minute is killed and started once
// more (a hung browser is not what this test is about; a second hang fails the test).
int run_chromium(const std::string& chromium, const fs::path& profile, const std::vector<std::string>& extra,
                 const std::string& url, const std::string& stdout_file, std::string& log) {
  int rc = -1;
  for (int attempt = 0; attempt < 2 && rc != 0; ++attempt) {
    fs::remove_all(profile);
    Child c(Child::Program{chromium}, chromium_args(profile, extra, url), stdout_file);
    rc = c.wait(std::chrono::seconds(60));
    log += "attempt " + std::to_string(attempt + 1) + ": exit " + std::to_string(rc) + "\n" + c.err();
  }
  return rc;
}

TEST(View, PagePlotsTheSamplesOfARunningGraph) {
  const std::string chromium = find_on_path({"chromium", "chromium-browser"});
  ASSERT_FALSE(chromium.empty()) << "chromium not found on PATH: this test drives Debian's headless Chromium; "
                                    "install it with tools/setup.sh (apt-get install chromium)";
  Fixture f;

  // The page is under test, not the loop: a stall of the loaded machine past the driver's 20 ms
  // bound (docs/safety.md) must not end the run the page is plotting.
  Child graph({"run", kGraph, "--mode", "realtime", "--duration", "60", "--domain", kDomain, "--no-progress",
               "--record", (f.tmp / "run").string(), "--record-topic", kTopic, "--set", "driver.max_age=5s"});
  ASSERT_TRUE(graph.wait_for("running 'motor_pid'")) << graph.err();

  Child view({"view", "--domain", kDomain, "--port", "0", "--window", "30"});  // the move at 0.5-1.5 s stays in view
  ASSERT_TRUE(view.wait_for("Ctrl-C to stop)")) << view.err();
  std::smatch m;
  std::string banner = view.err();
  ASSERT_TRUE(std::regex_search(banner, m, std::regex("http://127\\.0\\.0\\.1:([0-9]+)/"))) << banner;
  const int port = std::stoi(m[1]);
  httplib::Client http("127.0.0.1", port);
  http.set_read_timeout(15, 0);

  // Long poll (the server answers as soon as the topic has samples, at most 10 s): no sleeps.
  std::string data;
  for (int attempt = 0; attempt < 3; ++attempt) {
    auto r = http.Get(("/api/data?topic=" + kTopic + "&fields=position.0,velocity.0&since=0&wait_ms=10000").c_str());
    ASSERT_TRUE(r) << "no answer from the view: " << httplib::to_string(r.error()) << "\n" << view.err();
    ASSERT_EQ(r->status, 200);
    data = r->body;
    if (!json_array(data, "t").empty()) break;
  }
  std::vector<double> t = json_array(data, "t");
  ASSERT_FALSE(t.empty()) << data;
  EXPECT_NE(data.find("\"columns\":[\"position.0\",\"velocity.0\"]"), std::string::npos) << data.substr(0, 400);
  EXPECT_NE(data.find("\"node\":\"plant\""), std::string::npos) << data.substr(0, 400);

  // Decimation: at most max_points per window (one more point per bucket with lost samples).
  auto dec = http.Get(("/api/data?topic=" + kTopic + "&fields=position.0&since=0&max_points=50&wait_ms=0").c_str());
  ASSERT_TRUE(dec);
  std::vector<double> td = json_array(dec->body, "t");
  ASSERT_FALSE(td.empty());
  EXPECT_LE(td.size(), 2 * 50u + 2) << dec->body.substr(0, 300);  // twice where samples were lost
  EXPECT_LE(td.back() - td.front(), 30.0 + 1e-9);
  for (std::size_t i = 1; i < td.size(); ++i) EXPECT_GT(td[i], td[i - 1]);

  // Every topic of motor_pid: its writer node (from the samples' headers; a long poll returns
  // once the topic's first samples are in), then the table with types and writer participants.
  const std::map<std::string, std::string> writers{{"/motor/reference", "trajectory"}, {"/motor/command", "pid"},
                                                   {"/motor/voltage", "driver"},       {"/motor/plant_state", "plant"},
                                                   {"/motor/sensors", "plant"},        {"/motor/estimate", "estimator"}};
  for (const auto& [topic, node] : writers) {
    auto r = http.Get(("/api/data?topic=" + topic + "&since=0&wait_ms=10000").c_str());
    ASSERT_TRUE(r);
    EXPECT_NE(r->body.find("\"node\":\"" + node + "\""), std::string::npos) << r->body.substr(0, 300);
  }
  auto g = http.Get("/api/graph");
  ASSERT_TRUE(g);
  for (const auto& [topic, node] : writers) {
    std::size_t p = g->body.find("{\"name\":\"" + topic + "\"");
    ASSERT_NE(p, std::string::npos) << topic << " missing in " << g->body;
    std::string entry = g->body.substr(p, g->body.find('}', p) - p);
    EXPECT_NE(entry.find("\"node\":\"" + node + "\""), std::string::npos) << entry;
    EXPECT_NE(entry.find("\"state\":\"alive\""), std::string::npos) << entry;
    EXPECT_NE(entry.find("\"writers\":[\"servoflow/motor_pid\"]"), std::string::npos) << entry;
  }
  EXPECT_NE(g->body.find("{\"name\":\"plant\",\"participant\":\"servoflow/motor_pid\",\"state\":\"alive\","
                         "\"writes\":[\"/motor/plant_state\",\"/motor/sensors\"]}"),
            std::string::npos)
      << g->body;
  EXPECT_NE(g->body.find("\"type\":\"SensorFrame\""), std::string::npos);

  // The browser: the page must have received and plotted samples of both fields.
  const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/?topics=" + kTopic +
                          "&fields=position.0,velocity.0";
  std::string log;
  ASSERT_EQ(run_chromium(chromium, f.tmp / "profile1", {"--dump-dom"}, url, (f.tmp / "dom.html").string(), log), 0) << log;
  std::string html = slurp(f.tmp / "dom.html");
  fs::copy_file(f.tmp / "dom.html", f.out / "view_dom.html", fs::copy_options::overwrite_existing);
  ASSERT_TRUE(std::regex_search(html, m, std::regex("id=\"status\"[^>]*data-samples=\"([0-9]+)\""))) << html.substr(0, 2000);
  EXPECT_GT(std::stol(m[1]), 100) << "points the page received";
  ASSERT_TRUE(std::regex_search(html, m, std::regex("data-topic=\"/motor/plant_state\" data-points=\"([0-9]+)\""))) << html;
  EXPECT_GT(std::stol(m[1]), 100) << "points in the plot's window";
  EXPECT_NE(html.find("data-state=\"running\""), std::string::npos);
  EXPECT_NE(html.find("uplot"), std::string::npos) << "no uPlot chart in the page";
  EXPECT_NE(html.find("position.0"), std::string::npos);
  EXPECT_NE(html.find("velocity.0"), std::string::npos);

  const fs::path png = f.out / "view.png";
  fs::remove(png);
  ASSERT_EQ(run_chromium(chromium, f.tmp / "profile2", {"--screenshot=" + png.string()}, url, "", log), 0) << log;
  ASSERT_TRUE(fs::exists(png)) << "no screenshot";
  EXPECT_GT(fs::file_size(png), 20000u) << "screenshot looks empty";

  // The values the view served are the graph's own samples: same stamps, same numbers.
  graph.signal(SIGINT);
  ASSERT_EQ(graph.wait(std::chrono::seconds(30)), 0) << graph.err();
  view.signal(SIGINT);
  EXPECT_EQ(view.wait(std::chrono::seconds(30)), 0) << view.err();
  auto csv = read_csv(f.tmp / "run" / "motor.plant_state.csv");
  ASSERT_GT(csv.rows.size(), 1000u);
  const int tc = csv.column("t"), pc = csv.column("position.0"), vc = csv.column("velocity.0");
  std::map<long long, std::pair<double, double>> recorded;
  for (const auto& row : csv.rows) recorded[std::llround(row[tc] * 1e9)] = {row[pc], row[vc]};
  std::vector<std::vector<double>> ys = json_arrays(data, "y");
  ASSERT_EQ(ys.size(), 2u) << data.substr(0, 400);
  const std::vector<double>& pos = ys[0];
  const std::vector<double>& vel = ys[1];
  ASSERT_EQ(pos.size(), t.size());
  ASSERT_EQ(vel.size(), t.size());
  std::size_t matched = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (std::isnan(pos[i])) continue;  // a gap marker: the observer lost samples before the next one
    auto it = recorded.find(std::llround(t[i] * 1e9));
    ASSERT_NE(it, recorded.end()) << "t = " << t[i] << " is no sample of the run";
    EXPECT_EQ(pos[i], it->second.first) << "t = " << t[i];
    EXPECT_EQ(vel[i], it->second.second) << "t = " << t[i];
    ++matched;
  }
  EXPECT_GT(matched, 0u);
  EXPECT_GE(json_int(data, "next"), 1);
}

}  // namespace
