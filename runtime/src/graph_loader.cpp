// Graph file loading: includes, variants, --set overrides, then the structure of every node.
// Errors are collected, not thrown one by one, so a user fixes a file in one pass.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "graph_spec.hpp"
#include "dds_address.hpp"
#include "yaml_file.hpp"

namespace fs = std::filesystem;

namespace servoflow {

SourceLocation location_of(const std::string& file, const YAML::Node& node) {
  if (!node.IsDefined()) return {file, 0, 0};
  YAML::Mark m = node.Mark();
  if (m.is_null()) return {"", 0, 0};  // created by an override, not read from a file
  return {file, m.line + 1, m.column + 1};
}

const NodeSpec* GraphSpec::find_node(const std::string& n) const {
  for (const auto& node : nodes)
    if (node.name == n) return &node;
  return nullptr;
}

std::string GraphSpec::process_of(const std::string& node) const {
  for (const auto& [proc, members] : processes)
    for (const auto& m : members)
      if (m == node) return proc;
  return "";
}

namespace {

bool parse_number_with_suffix(std::string text, double& value, std::string& suffix) {
  auto strip = [](std::string& s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
    std::size_t i = 0;
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    s.erase(0, i);
  };
  strip(text);
  if (text.empty()) return false;
  const char* begin = text.c_str();
  char* end = nullptr;
  value = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(value)) return false;
  suffix = end;
  strip(suffix);
  return true;
}

}  // namespace

bool parse_duration_ns(const std::string& text, std::int64_t& ns) {
  double v = 0;
  std::string suffix;
  if (!parse_number_with_suffix(text, v, suffix)) return false;
  double scale = 0;
  if (suffix.empty() || suffix == "s") scale = 1e9;
  else if (suffix == "ms") scale = 1e6;
  else if (suffix == "us") scale = 1e3;
  else if (suffix == "ns") scale = 1;
  else if (suffix == "min") scale = 60e9;
  else return false;
  if (v < 0) return false;
  ns = static_cast<std::int64_t>(std::llround(v * scale));
  return true;
}

bool parse_rate_period_ns(const std::string& text, std::int64_t& ns) {
  double v = 0;
  std::string suffix;
  if (!parse_number_with_suffix(text, v, suffix)) return false;
  double hz = 0;
  if (suffix.empty() || suffix == "Hz") hz = v;
  else if (suffix == "kHz") hz = v * 1e3;
  else if (suffix == "MHz") hz = v * 1e6;
  else return false;
  if (hz <= 0) return false;
  ns = static_cast<std::int64_t>(std::llround(1e9 / hz));
  return ns > 0;
}

bool parse_max_age(const std::string& text, FreshnessSpec& out) {
  double v = 0;
  std::string suffix;
  if (parse_number_with_suffix(text, v, suffix) && (suffix == "periods" || suffix == "period")) {
    if (!(v > 0)) return false;
    out.writer_periods = v;
    out.max_age_ns = 0;
    return true;
  }
  std::int64_t ns = 0;
  if (!parse_duration_ns(text, ns) || ns <= 0) return false;
  out.max_age_ns = ns;
  out.writer_periods = 0;
  return true;
}

namespace {

const std::vector<std::string> kGraphKeys = {"graph", "description", "include", "clock", "nodes",
                                             "variants", "processes", "qos", "topics", "domain",
                                             "discovery", "security"};
const std::vector<std::string> kNodeKeys = {"plugin", "params", "inputs", "outputs", "rate",
                                            "period", "description", "max_age", "on_stale", "guards"};
// Node keys that --set addresses directly (node.KEY=value) instead of a parameter.
const std::vector<std::string> kSettableNodeKeys = {"max_age", "on_stale", "guards"};
const std::vector<std::string> kInputKeys = {"topic", "max_age"};
const std::vector<std::string> kGuardKinds = {"saturation", "stall", "following_error"};
const std::vector<std::string> kClockKeys = {"mode", "period", "duration"};
const std::vector<std::string> kQosKeys = {"reliability", "history", "depth"};
const std::vector<std::string> kVariantKeys = {"description", "nodes", "clock", "processes", "qos", "topics"};

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

void parse_discovery(const YAML::Node& d, const std::string& path, GraphSpec& g, Diagnostics& diag) {
  if (!d.IsMap()) {
    diag.error(location_of(path, d), "", "discovery", "expected a map {server: ADDR:PORT}");
    return;
  }
  for (const auto& kv : d) {
    const YAML::Node k = kv.first, v = kv.second;
    if (k.Scalar() != "server") {
      diag.error(location_of(path, k), "", "discovery." + k.Scalar(),
                 "unknown key; " + valid_list(k.Scalar(), std::vector<std::string>{"server"}));
      continue;
    }
    std::vector<YAML::Node> items;
    if (v.IsSequence())
      for (std::size_t i = 0; i < v.size(); ++i) items.push_back(v[i]);
    else items.push_back(v);
    for (const YAML::Node& e : items) {
      if (!e.IsScalar()) {
        diag.error(location_of(path, e), "", "discovery.server", "expected IPv4[:PORT] or a list of them");
        continue;
      }
      try {
        parse_discovery_server(e.Scalar());
        g.discovery_servers.push_back(e.Scalar());
      } catch (const std::invalid_argument& ex) {
        diag.error(location_of(path, e), "", "discovery.server", ex.what());
      }
    }
  }
}

void parse_security(const YAML::Node& s, const std::string& path, GraphSpec& g, Diagnostics& diag) {
  if (!s.IsMap()) {
    diag.error(location_of(path, s), "", "security", "expected a map {dir: FOLDER}");
    return;
  }
  for (const auto& kv : s) {
    const YAML::Node k = kv.first, v = kv.second;
    if (k.Scalar() != "dir") {
      diag.error(location_of(path, k), "", "security." + k.Scalar(),
                 "unknown key; " + valid_list(k.Scalar(), std::vector<std::string>{"dir"}));
    } else if (!v.IsScalar()) {
      diag.error(location_of(path, v), "", "security.dir", "expected a folder made by `servoflow security init`");
    } else {
      std::filesystem::path dir = v.Scalar();
      if (dir.is_relative()) dir = std::filesystem::path(path).parent_path() / dir;
      g.security_dir = dir.lexically_normal().string();
    }
  }
}

// discovery: {server: "10.0.0.1:11811"} (or a list) and security: {dir: FOLDER} (relative to
// the graph file). The addresses are checked here so a typo is reported at its line.
void parse_network(const YAML::Node& root, const std::string& path, GraphSpec& g, Diagnostics& diag) {
  if (const YAML::Node d = root["discovery"]) parse_discovery(d, path, g, diag);
  if (const YAML::Node s = root["security"]) parse_security(s, path, g, diag);
}

// The name an include cycle is detected by. Never throws: a name the file system refuses (too
// long, a loop of symlinks) is kept as written, and reading it then reports the reason.
std::string canonical_name(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(path, ec);
  return ec ? path : p.string();
}

class Loader {
 public:
  explicit Loader(Diagnostics& d) : diag_(d) {}

  YAML::Node load_file(const std::string& path, const SourceLocation& from) {
    YAML::Node doc;
    if (!load_yaml_file(path, from, doc, diag_)) return {};
    return doc;
  }

  // Merges the top-level keys of `path` (and what it includes) into the definitions.
  void load_include(const std::string& path, const SourceLocation& from, Definitions& defs,
                    std::set<std::string>& stack) {
    std::string canonical = canonical_name(path);
    if (stack.count(canonical)) {
      diag_.error(from, "", "include", "include cycle through '" + path + "'");
      return;
    }
    std::size_t errors_before = diag_.errors().size();
    YAML::Node root = load_file(path, from);
    if (diag_.errors().size() != errors_before) return;
    if (!root.IsMap()) {
      diag_.error(location_of(path, root), "", "", "an included file must be a map of definitions");
      return;
    }
    stack.insert(canonical);
    if (root["include"]) includes_of(path, root["include"], defs, stack);
    for (auto it = root.begin(); it != root.end(); ++it) {
      if (!it->first.IsScalar()) {
        diag_.error(location_of(path, it->first), "", "", "a definition's name must be a plain word");
        continue;
      }
      std::string key = it->first.Scalar();
      if (key == "include") continue;
      defs.root[key] = it->second;
      defs.file_of_key[key] = path;
    }
    stack.erase(canonical);
  }

  void includes_of(const std::string& file, const YAML::Node& inc, Definitions& defs,
                   std::set<std::string>& stack) {
    std::vector<YAML::Node> items;
    if (inc.IsScalar()) items.push_back(inc);
    else if (inc.IsSequence()) for (const auto& i : inc) items.push_back(i);
    else {
      diag_.error(location_of(file, inc), "", "include", "expected a file name or a list of file names");
      return;
    }
    fs::path dir = fs::path(file).parent_path();
    for (const auto& i : items) {
      if (!i.IsScalar()) {
        diag_.error(location_of(file, i), "", "include", "expected a file name");
        continue;
      }
      load_include((dir / i.Scalar()).string(), location_of(file, i), defs, stack);
    }
  }

 private:
  Diagnostics& diag_;
};

// "2" -> 2 when a list of `size` has that index, else -1.
long list_index(const std::string& part, std::size_t size) {
  if (part.empty() || part.size() > 9 || !std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return -1;
  long i = std::stol(part);
  return static_cast<std::size_t>(i) < size ? i : -1;
}

// A copy with no source marks, so errors about it say "<command line>" rather than a bogus 1:1.
YAML::Node unmarked_copy(const YAML::Node& n) {
  if (n.IsScalar()) return YAML::Node(n.Scalar());
  if (n.IsSequence()) {
    YAML::Node out(YAML::NodeType::Sequence);
    for (const auto& item : n) out.push_back(unmarked_copy(item));
    return out;
  }
  if (n.IsMap()) {
    YAML::Node out(YAML::NodeType::Map);
    for (auto it = n.begin(); it != n.end(); ++it) out[it->first.Scalar()] = unmarked_copy(it->second);
    return out;
  }
  return YAML::Node(YAML::NodeType::Null);
}

// Overlay `src` onto `dst` (maps merge key by key, null removes, anything else replaces).
void overlay(YAML::Node dst, const YAML::Node& src) {
  for (auto it = src.begin(); it != src.end(); ++it) {
    std::string key = it->first.Scalar();  // complex keys are refused where the maps are checked
    const YAML::Node value = it->second;  // a copy: it-> is a temporary proxy
    if (value.IsNull()) {
      dst.remove(key);
    } else if (value.IsMap() && dst[key] && dst[key].IsMap()) {
      overlay(dst[key], value);
    } else {
      dst[key] = value;  // shared, not cloned: YAML::Clone drops the marks errors need
    }
  }
}

// A variant's node entry: a new plugin means a different block, so its params start afresh.
void overlay_node(YAML::Node nodes, const std::string& name, const YAML::Node& change) {
  if (change.IsNull()) {
    nodes.remove(name);
    return;
  }
  YAML::Node current = nodes[name];
  if (!current || !current.IsMap()) {
    nodes[name] = change;
    return;
  }
  if (change.IsMap() && change["plugin"] && current["plugin"] &&
      change["plugin"].Scalar() != current["plugin"].Scalar()) {
    current.remove("params");
  }
  overlay(current, change);
}

}  // namespace

YAML::Node resolve_reference(const Definitions& defs, const YAML::Node& n, int depth) {
  if (!n.IsScalar() || depth > 8) return n;
  const std::string& s = n.Scalar();
  if (s.size() < 4 || s.compare(0, 2, "${") != 0 || s.back() != '}') return n;
  std::string path = s.substr(2, s.size() - 3);
  YAML::Node cur;
  std::size_t start = 0;
  for (bool first = true;; first = false) {
    std::size_t d = path.find('.', start);
    std::string part = path.substr(start, d == std::string::npos ? std::string::npos : d - start);
    const YAML::Node& c = cur;  // const lookups: they never add entries
    const YAML::Node next = first ? defs.root[part]
                            : c.IsMap() ? c[part]
                            : (c.IsSequence() && list_index(part, c.size()) >= 0)
                                ? c[static_cast<std::size_t>(list_index(part, c.size()))]
                                : YAML::Node(YAML::NodeType::Undefined);
    if (!next.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    cur.reset(next);
    if (d == std::string::npos) break;
    start = d + 1;
  }
  return resolve_reference(defs, cur, depth + 1);
}

Definitions load_definitions(const std::string& path, Diagnostics& diag) {
  Loader loader(diag);
  Definitions defs;
  std::set<std::string> stack;
  loader.load_include(path, {path, 0, 0}, defs, stack);
  return defs;
}

namespace {

// A map or list given by reference (${ref}) as one of references to each of its entries
// (${ref.key}, ${ref.0}): a --set below it then changes this use only, the others still see the
// definition, and every value not set keeps its file and line for the binder's messages.
YAML::Node referring_copy(const std::string& ref, const YAML::Node& target) {
  const std::string base = ref.substr(0, ref.size() - 1);  // "${a.b"
  if (target.IsMap()) {
    YAML::Node out(YAML::NodeType::Map);
    for (auto it = target.begin(); it != target.end(); ++it) out[it->first.Scalar()] = base + "." + it->first.Scalar() + "}";
    return out;
  }
  YAML::Node out(YAML::NodeType::Sequence);
  for (std::size_t i = 0; i < target.size(); ++i) out.push_back(base + "." + std::to_string(i) + "}");
  return out;
}

// `node` with `value` written at parts[i..] below it, as a new container at every level on the
// way (creating maps as needed); everything off the path is shared, not copied, and keeps its
// file position. Nothing is changed in place, so a map that a YAML alias (&a ... *a) or a ${ref}
// also gives to others keeps its value for them: `motors.joint2.Km=0.03` leaves joint1 (the same
// &anchor) as it was, and `plant.arm.m1=1.2` goes through a referring_copy() of ${arm}, so the
// controller's model, which also uses ${arm}, stays nominal. A numeric part indexes an existing
// list (controller.k.0=120).
YAML::Node with_set(const YAML::Node& node, const std::vector<std::string>& parts, std::size_t i, const YAML::Node& value,
                    const Definitions& defs, std::string& error) {
  if (i == parts.size()) return value;
  YAML::Node cur = node;
  const YAML::Node named = resolve_reference(defs, node);
  if (node.IsScalar() && (named.IsMap() || named.IsSequence())) cur = referring_copy(node.Scalar(), named);
  const std::string& part = parts[i];
  if (cur.IsSequence()) {
    const long index = list_index(part, cur.size());
    if (index < 0) {
      error = "'" + parts[i - 1] + "' is a list of " + std::to_string(cur.size()) + "; '" + part + "' is not an index of it";
      return node;
    }
    YAML::Node out(YAML::NodeType::Sequence);
    for (std::size_t k = 0; k < cur.size(); ++k)
      out.push_back(static_cast<long>(k) == index ? with_set(cur[k], parts, i + 1, value, defs, error) : cur[k]);
    return out;
  }
  YAML::Node out(YAML::NodeType::Map);
  bool found = false;
  if (cur.IsMap())
    for (auto it = cur.begin(); it != cur.end(); ++it) {
      const bool here = it->first.Scalar() == part;
      found = found || here;
      out[it->first] = here ? with_set(it->second, parts, i + 1, value, defs, error) : it->second;
    }
  if (!found) out[part] = with_set(YAML::Node(), parts, i + 1, value, defs, error);
  return out;
}

std::vector<std::string> dotted_parts(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    std::size_t d = path.find('.', start);
    parts.push_back(path.substr(start, d == std::string::npos ? std::string::npos : d - start));
    if (d == std::string::npos) return parts;
    start = d + 1;
  }
}

// Writes value at path below target (a node's params, a definition, the clock); "" or why not.
std::string set_at_path(YAML::Node target, const std::string& path, const YAML::Node& value, const Definitions& defs) {
  std::string error;
  YAML::Node updated = with_set(target, dotted_parts(path), 0, value, defs, error);
  if (error.empty()) target = updated;  // rebinds the owner's entry to the new map
  return error;
}

GraphSpec load_graph_checked(const std::string& path, const LoadOptions& options) {
  Diagnostics diag;
  Loader loader(diag);
  GraphSpec g;
  g.file = path;
  YAML::Node root = loader.load_file(path, {path, 0, 0});
  if (!diag.ok()) throw GraphError(diag);
  if (!root.IsMap()) {
    diag.error(location_of(path, root), "", "", "a graph file must be a map with 'nodes', 'clock', ...");
    throw GraphError(diag);
  }

  for (auto it = root.begin(); it != root.end(); ++it) {
    std::string key = it->first.Scalar();
    if (!it->first.IsScalar())
      diag.error(location_of(path, it->first), "", "", "a top-level key must be a plain word; " + valid_list("", kGraphKeys));
    else if (!contains(kGraphKeys, key))
      diag.error(location_of(path, it->first), "", key,
                 "unknown top-level key; " + valid_list(key, kGraphKeys) +
                     " (robot descriptions go in an included file)");
  }

  std::set<std::string> stack{canonical_name(path)};
  if (root["include"]) loader.includes_of(path, root["include"], g.definitions, stack);

  // Variants, in the order given; then overlays (variant bodies given by a program, e.g. the
  // relay `servoflow tune` substitutes for a PID), through the same code.
  const YAML::Node variants = root["variants"];
  auto apply_variant = [&](const YAML::Node& var, const std::string& label) {
    if (!var.IsMap()) {
      diag.error(location_of(path, var), "", label, "a variant must be a map");
      return;
    }
    for (auto it = var.begin(); it != var.end(); ++it) {
      std::string key = it->first.Scalar();
      if (!contains(kVariantKeys, key)) {
        diag.error(location_of(path, it->first), "", label + "." + key,
                   "unknown key in a variant; " + valid_list(key, kVariantKeys));
        continue;
      }
      if (key == "description") continue;
      if (key == "nodes") {
        if (!root["nodes"]) root["nodes"] = YAML::Node(YAML::NodeType::Map);
        YAML::Node nodes = root["nodes"];
        for (auto n = it->second.begin(); n != it->second.end(); ++n)
          overlay_node(nodes, n->first.Scalar(), n->second);
      } else if (it->second.IsMap() && root[key] && root[key].IsMap()) {
        overlay(root[key], it->second);
      } else {
        root[key] = it->second;
      }
    }
  };
  for (const auto& v : options.variants) {
    if (!variants || !variants.IsMap() || !variants[v]) {
      std::vector<std::string> names;
      if (variants && variants.IsMap())
        for (auto it = variants.begin(); it != variants.end(); ++it) names.push_back(it->first.Scalar());
      diag.error({path, 0, 0}, "", "variants", "no variant '" + v + "'; " + valid_list(v, names));
      continue;
    }
    apply_variant(variants[v], "variants." + v);
  }
  for (std::size_t i = 0; i < options.overlays.size(); ++i) {
    YAML::Node var;
    try {
      var = unmarked_copy(YAML::Load(options.overlays[i]));
    } catch (const YAML::Exception& e) {
      diag.error({}, "", "overlay " + std::to_string(i + 1), "not valid YAML: " + e.msg);
      continue;
    }
    apply_variant(var, "overlay " + std::to_string(i + 1));
  }

  // --set overrides: node.param[.sub]=value, clock.key=value, or def.key[.sub]=value for a
  // definition of an included file (e.g. board.device in a robot file, which every node that
  // refers to ${board.device} then sees); values are YAML ("[1, 2]", "true").
  for (const auto& s : options.sets) {
    auto eq = s.find('=');
    auto dot = s.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot > eq) {
      diag.error({}, "", s, "--set expects node.param=value (or clock.key=value, or definition.key=value)");
      continue;
    }
    std::string head = s.substr(0, dot);
    std::string rest = s.substr(dot + 1, eq - dot - 1);
    YAML::Node value;
    try {
      value = unmarked_copy(YAML::Load(s.substr(eq + 1)));
    } catch (const YAML::Exception& e) {
      diag.error({}, "", s, "value is not valid YAML: " + e.msg);
      continue;
    }
    YAML::Node target;
    if (head == "clock") {
      if (!root["clock"]) root["clock"] = YAML::Node(YAML::NodeType::Map);
      if (!root["clock"].IsMap()) {
        diag.error(location_of(path, root["clock"]), "", s, "--set: the graph's clock is not a map {mode, period, duration}");
        continue;
      }
      target.reset(root["clock"]);
    } else {
      const YAML::Node nodes = root["nodes"];
      const bool is_node = nodes && nodes.IsMap() && nodes[head];
      const bool is_definition = g.definitions.file_of_key.count(head) > 0;
      if (is_node && is_definition) {
        diag.error({}, head, s,
                   "--set: '" + head + "' is both a node and a definition of " + g.definitions.file_of_key[head] +
                       "; rename one of them");
        continue;
      }
      if (!is_node && !is_definition) {
        std::vector<std::string> names;
        if (nodes && nodes.IsMap())
          for (auto it = nodes.begin(); it != nodes.end(); ++it) names.push_back(it->first.Scalar());
        for (const auto& [k, f] : g.definitions.file_of_key) names.push_back(k);
        diag.error({}, head, s, "--set names no node or definition '" + head + "'; " + valid_list(head, names));
        continue;
      }
      if (is_definition) {
        target.reset(g.definitions.root[head]);
        if (!target.IsMap()) {
          diag.error({}, head, s, "--set: definition '" + head + "' of " + g.definitions.file_of_key[head] +
                                      " is not a map; set the nodes that use it instead");
          continue;
        }
      } else {
        YAML::Node node;
        node.reset(root["nodes"][head]);
        if (!node.IsMap()) {
          diag.error(location_of(path, node), head, s, "--set: node '" + head + "' is not a map {plugin, params, ...}");
          continue;
        }
        const std::string first = rest.substr(0, rest.find('.'));
        if (contains(kSettableNodeKeys, first)) {
          target.reset(node);  // node.max_age=20ms, node.on_stale=hold_safe, node.guards.stall=null
        } else {
          if (!node["params"] || !node["params"].IsMap()) node["params"] = YAML::Node(YAML::NodeType::Map);
          target.reset(node["params"]);
        }
      }
    }
    std::string error = set_at_path(target, rest, value, g.definitions);
    if (!error.empty()) diag.error({}, head, s, "--set: " + error);
  }

  g.resolved = root;
  g.name = root["graph"] ? root["graph"].as<std::string>("") : fs::path(path).stem().string();

  // clock
  if (const YAML::Node clock = root["clock"]) {
    if (!clock.IsMap()) {
      diag.error(location_of(path, clock), "", "clock", "expected a map {mode, period, duration}");
    } else {
      for (auto it = clock.begin(); it != clock.end(); ++it) {
        std::string key = it->first.Scalar();
        const YAML::Node v = it->second;  // a copy: it-> is a temporary proxy
        SourceLocation where = location_of(path, v);
        if (key == "mode") {
          std::string m = v.IsScalar() ? v.Scalar() : "";
          if (m == "lockstep") g.clock.mode = ClockMode::lockstep;
          else if (m == "realtime") g.clock.mode = ClockMode::realtime;
          else diag.error(where, "", "clock.mode", "expected lockstep or realtime, found '" + m + "'");
        } else if (key == "period" || key == "duration") {
          std::int64_t ns = 0;
          if (!v.IsScalar() || !parse_duration_ns(v.Scalar(), ns) || (key == "period" && ns <= 0))
            diag.error(where, "", "clock." + key,
                       "expected a duration such as 1ms, 0.2s or 10 (seconds), found '" +
                           (v.IsScalar() ? v.Scalar() : std::string("a non-scalar")) + "'");
          else (key == "period" ? g.clock.period_ns : g.clock.duration_ns) = ns;
        } else {
          diag.error(location_of(path, it->first), "", "clock." + key, "unknown key; " + valid_list(key, kClockKeys));
        }
      }
    }
  }

  if (const YAML::Node d = root["domain"]) {
    try {
      g.domain = d.as<int>();
      if (g.domain < 0 || g.domain > kMaxDomainId) throw YAML::Exception(d.Mark(), "range");
    } catch (const YAML::Exception&) {
      diag.error(location_of(path, d), "", "domain",
                 "expected a DDS domain id 0.." + std::to_string(kMaxDomainId) + ", found '" +
                     (d.IsScalar() ? d.Scalar() : std::string("a non-scalar")) + "'");
    }
  }
  parse_network(root, path, g, diag);

  auto parse_qos = [&](const YAML::Node& q, const std::string& ctx, QosSpec& out) {
    if (!q.IsMap()) {
      diag.error(location_of(path, q), "", ctx, "expected a map {reliability, history, depth}");
      return;
    }
    for (auto it = q.begin(); it != q.end(); ++it) {
      std::string key = it->first.Scalar();
      std::string v = it->second.IsScalar() ? it->second.Scalar() : "";
      SourceLocation where = location_of(path, it->second);
      if (key == "reliability") {
        if (v == "reliable") out.reliable = true;
        else if (v == "best_effort") out.reliable = false;
        else diag.error(where, "", ctx + ".reliability", "expected reliable or best_effort, found '" + v + "'");
      } else if (key == "history") {
        if (v == "keep_last") out.keep_all = false;
        else if (v == "keep_all") out.keep_all = true;
        else diag.error(where, "", ctx + ".history", "expected keep_last or keep_all, found '" + v + "'");
      } else if (key == "depth") {
        try {
          out.depth = it->second.as<int>();
          if (out.depth < 1) throw YAML::Exception(it->second.Mark(), "");
        } catch (const YAML::Exception&) {
          diag.error(where, "", ctx + ".depth", "expected a positive integer, found '" + v + "'");
        }
      } else {
        diag.error(location_of(path, it->first), "", ctx + "." + key, "unknown QoS key; " + valid_list(key, kQosKeys));
      }
    }
  };
  if (root["qos"]) parse_qos(root["qos"], "qos", g.default_qos);
  if (const YAML::Node topics = root["topics"]) {
    if (!topics.IsMap()) diag.error(location_of(path, topics), "", "topics", "expected a map topic -> {qos: ...}");
    else
      for (auto it = topics.begin(); it != topics.end(); ++it) {
        QosSpec q = g.default_qos;
        const YAML::Node t = it->second;  // a copy: it-> is a temporary proxy
        if (t.IsMap() && t["qos"]) parse_qos(t["qos"], "topics." + it->first.Scalar() + ".qos", q);
        else diag.error(location_of(path, t), "", "topics." + it->first.Scalar(), "expected {qos: {...}}");
        g.topic_qos[it->first.Scalar()] = q;
      }
  }

  auto parse_freshness = [&](const YAML::Node& v, const std::string& node, const std::string& key, FreshnessSpec& out) {
    out.where = location_of(path, v);
    if (!v.IsScalar() || !parse_max_age(v.Scalar(), out))
      diag.error(out.where, node, key,
                 "expected a duration such as 20ms or 0.5s, or a number of the writer's periods such as '5 periods', "
                 "found '" + (v.IsScalar() ? v.Scalar() : std::string("a non-scalar")) + "'");
  };
  auto parse_input_map = [&](const YAML::Node& v, const std::string& node, const std::string& key, PortMapping& m) {
    for (auto k = v.begin(); k != v.end(); ++k) {
      const std::string sub = k->first.Scalar();
      if (sub == "topic") {
        m.topic = k->second.IsScalar() ? k->second.Scalar() : "";
        m.where = location_of(path, k->second);
      } else if (sub == "max_age") {
        parse_freshness(k->second, node, key + ".max_age", m.freshness);
      } else {
        diag.error(location_of(path, k->first), node, key + "." + sub, "unknown input key; " + valid_list(sub, kInputKeys));
      }
    }
    if (!v["topic"]) diag.error(location_of(path, v), node, key, "an input map needs 'topic'");
  };
  // A guard's number, duration or topic: reported at its own position when wrong.
  auto guard_number = [&](const YAML::Node& g, const std::string& node, const std::string& key, const char* name,
                          double& out, bool required) {
    const YAML::Node v = g[name];
    if (!v || v.IsNull()) {
      if (required) diag.error(location_of(path, g), node, key + "." + name, "missing: this guard needs it");
      return;
    }
    try {
      out = v.as<double>();
      if (!std::isfinite(out) || out <= 0) throw YAML::Exception(v.Mark(), "range");
    } catch (const YAML::Exception&) {
      diag.error(location_of(path, v), node, key + "." + name,
                 "expected a number > 0, found '" + (v.IsScalar() ? v.Scalar() : std::string("a non-scalar")) + "'");
    }
  };
  auto guard_duration = [&](const YAML::Node& g, const std::string& node, const std::string& key, const char* name,
                            std::int64_t& out) {
    const YAML::Node v = g[name];
    if (!v || v.IsNull()) {
      diag.error(location_of(path, g), node, key + "." + name, "missing: this guard needs it");
      return;
    }
    if (!v.IsScalar() || !parse_duration_ns(v.Scalar(), out) || out <= 0)
      diag.error(location_of(path, v), node, key + "." + name,
                 "expected a duration such as 0.5s or 200ms, found '" + (v.IsScalar() ? v.Scalar() : std::string("?")) + "'");
  };
  auto guard_topic = [&](const YAML::Node& g, const std::string& node, const std::string& key, const char* name,
                         std::string& out, SourceLocation& where) {
    const YAML::Node v = g[name];
    where = location_of(path, v ? v : g);
    out = v && v.IsScalar() ? v.Scalar() : "";
    if (out.empty() || out[0] != '/')
      diag.error(where, node, key + "." + name, "expected a JointState topic starting with '/', found '" + out + "'");
  };
  auto check_guard_keys = [&](const YAML::Node& g, const std::string& node, const std::string& key,
                              const std::vector<std::string>& valid) {
    for (auto k = g.begin(); k != g.end(); ++k)
      if (!contains(valid, k->first.Scalar()))
        diag.error(location_of(path, k->first), node, key + "." + k->first.Scalar(),
                   "unknown key of this guard; " + valid_list(k->first.Scalar(), valid));
  };
  auto parse_guards = [&](const YAML::Node& gd, const std::string& node, GuardsSpec& out) {
    out.where = location_of(path, gd);
    if (!gd.IsMap()) {
      diag.error(out.where, node, "guards", "expected a map {saturation: {...}, stall: {...}, following_error: {...}}");
      return;
    }
    for (auto it = gd.begin(); it != gd.end(); ++it) {
      const std::string kind = it->first.Scalar();
      const std::string key = "guards." + kind;
      const YAML::Node g = it->second;  // a copy: it-> is a temporary proxy
      if (!contains(kGuardKinds, kind)) {
        diag.error(location_of(path, it->first), node, key, "unknown guard; " + valid_list(kind, kGuardKinds));
        continue;
      }
      if (g.IsNull()) continue;  // a variant or --set turned it off
      if (!g.IsMap()) {
        diag.error(location_of(path, g), node, key, "expected a map of the guard's settings, or null (off)");
        continue;
      }
      if (kind == "saturation") {
        SaturationGuardSpec& s = out.saturation;
        s.on = true;
        s.where = location_of(path, it->first);
        check_guard_keys(g, node, key, {"level", "window", "fraction"});
        guard_number(g, node, key, "level", s.level, true);
        guard_duration(g, node, key, "window", s.window_ns);
        guard_number(g, node, key, "fraction", s.fraction, false);
        if (s.fraction > 1.0)
          diag.error(location_of(path, g["fraction"]), node, key + ".fraction", "expected a fraction in (0, 1]");
      } else if (kind == "stall") {
        StallGuardSpec& s = out.stall;
        s.on = true;
        s.where = location_of(path, it->first);
        check_guard_keys(g, node, key, {"measured", "min_command", "min_motion", "for"});
        guard_topic(g, node, key, "measured", s.measured, s.measured_where);
        guard_number(g, node, key, "min_command", s.min_command, true);
        guard_number(g, node, key, "min_motion", s.min_motion, true);
        guard_duration(g, node, key, "for", s.for_ns);
      } else {
        FollowingErrorGuardSpec& s = out.following_error;
        s.on = true;
        s.where = location_of(path, it->first);
        check_guard_keys(g, node, key, {"reference", "measured", "max", "for"});
        guard_topic(g, node, key, "reference", s.reference, s.reference_where);
        guard_topic(g, node, key, "measured", s.measured, s.measured_where);
        guard_number(g, node, key, "max", s.max, true);
        guard_duration(g, node, key, "for", s.for_ns);
      }
    }
  };

  // nodes
  const YAML::Node nodes = root["nodes"];
  if (!nodes || !nodes.IsMap() || nodes.size() == 0) {
    diag.error(location_of(path, nodes ? nodes : root), "", "nodes", "a graph needs a non-empty 'nodes' map");
  } else {
    for (auto it = nodes.begin(); it != nodes.end(); ++it) {
      NodeSpec n;
      n.name = it->first.Scalar();
      n.where = location_of(path, it->first);
      const YAML::Node body = it->second;  // a copy: it-> is a temporary proxy
      if (!body.IsMap()) {
        diag.error(n.where, n.name, "", "a node must be a map with at least 'plugin'");
        continue;
      }
      for (auto k = body.begin(); k != body.end(); ++k) {
        std::string key = k->first.Scalar();
        if (!contains(kNodeKeys, key))
          diag.error(location_of(path, k->first), n.name, key, "unknown node key; " + valid_list(key, kNodeKeys));
      }
      if (!body["plugin"] || !body["plugin"].IsScalar() || body["plugin"].Scalar().empty())
        diag.error(n.where, n.name, "plugin", "missing: every node names the block it runs (see `servoflow plugins`)");
      else
        n.plugin = body["plugin"].Scalar();
      if (body["params"] && !body["params"].IsNull()) {
        if (!body["params"].IsMap()) diag.error(location_of(path, body["params"]), n.name, "params", "expected a map");
        else n.params = body["params"];
      }
      for (const char* dir : {"inputs", "outputs"}) {
        const YAML::Node ports = body[dir];
        if (!ports || ports.IsNull()) continue;
        if (!ports.IsMap()) {
          diag.error(location_of(path, ports), n.name, dir, "expected a map port -> topic");
          continue;
        }
        const bool inputs = std::string(dir) == "inputs";
        for (auto p = ports.begin(); p != ports.end(); ++p) {
          const std::string key = std::string(dir) + "." + p->first.Scalar();
          PortMapping m{p->first.Scalar(), p->second.IsScalar() ? p->second.Scalar() : "", location_of(path, p->second), {}};
          if (inputs && p->second.IsMap()) parse_input_map(p->second, n.name, key, m);
          if (m.topic.empty() || m.topic[0] != '/')
            diag.error(m.where, n.name, key,
                       "a topic name is a string starting with '/', found '" + m.topic + "'" +
                           (inputs ? " (or a map {topic: /t, max_age: 20ms})" : ""));
          (inputs ? n.inputs : n.outputs).push_back(m);
        }
      }
      if (body["rate"] && body["period"])
        diag.error(location_of(path, body["period"]), n.name, "period", "give either rate or period, not both");
      if (const YAML::Node r = body["rate"]) {
        if (!r.IsScalar() || !parse_rate_period_ns(r.Scalar(), n.period_ns))
          diag.error(location_of(path, r), n.name, "rate", "expected a rate such as 1kHz, 100Hz or 1000, found '" +
                                                              (r.IsScalar() ? r.Scalar() : std::string("?")) + "'");
      } else if (const YAML::Node p = body["period"]) {
        if (!p.IsScalar() || !parse_duration_ns(p.Scalar(), n.period_ns) || n.period_ns <= 0)
          diag.error(location_of(path, p), n.name, "period", "expected a duration such as 1ms or 0.2s");
      }
      if (n.period_ns == 0) n.period_ns = g.clock.period_ns;
      if (const YAML::Node a = body["max_age"]; a && !a.IsNull()) parse_freshness(a, n.name, "max_age", n.freshness);
      if (const YAML::Node o = body["on_stale"]; o && !o.IsNull()) {
        n.on_stale_where = location_of(path, o);
        const std::string v = o.IsScalar() ? o.Scalar() : "";
        if (v == "fault") n.on_stale = OnStale::fault;
        else if (v == "hold_safe") n.on_stale = OnStale::hold_safe;
        else diag.error(n.on_stale_where, n.name, "on_stale", "expected fault or hold_safe, found '" + v + "'");
      }
      if (const YAML::Node gd = body["guards"]; gd && !gd.IsNull()) parse_guards(gd, n.name, n.guards);
      if (g.clock.period_ns > 0 && n.period_ns % 1000 != 0)
        diag.error(location_of(path, body["rate"] ? body["rate"] : body["period"]), n.name, "rate",
                   "the period must be a whole number of microseconds");
      g.nodes.push_back(std::move(n));
    }
  }

  // processes
  if (const YAML::Node procs = root["processes"]) {
    if (!procs.IsMap()) {
      diag.error(location_of(path, procs), "", "processes", "expected a map process -> [node, ...]");
    } else {
      std::map<std::string, std::string> owner;
      for (auto it = procs.begin(); it != procs.end(); ++it) {
        std::string proc = it->first.Scalar();
        std::vector<std::string> members;
        const YAML::Node list = it->second;  // a copy: it-> is a temporary proxy
        if (!list.IsSequence()) {
          diag.error(location_of(path, list), "", "processes." + proc, "expected a list of node names");
          continue;
        }
        for (const auto& m : list) {
          std::string node = m.Scalar();
          if (!g.find_node(node)) {
            std::vector<std::string> names;
            for (const auto& n : g.nodes) names.push_back(n.name);
            diag.error(location_of(path, m), "", "processes." + proc, "no node '" + node + "'; " + valid_list(node, names));
          } else if (owner.count(node)) {
            diag.error(location_of(path, m), node, "processes." + proc, "node is already in process '" + owner[node] + "'");
          } else {
            owner[node] = proc;
          }
          members.push_back(node);
        }
        g.processes.emplace_back(proc, members);
      }
      for (const auto& n : g.nodes)
        if (!owner.count(n.name))
          diag.error(n.where, n.name, "processes", "node is in no process; with a processes map every node needs one");
    }
  }

  if (!diag.ok()) throw GraphError(diag);
  return g;
}

}  // namespace

GraphSpec load_graph(const std::string& path, const LoadOptions& options) {
  try {
    return load_graph_checked(path, options);
  } catch (const YAML::Exception& e) {
    // A shape the checks above missed (what the loader's fuzz target hunts for) is still one
    // error naming the file, never an escaped exception.
    Diagnostics diag;
    diag.error({path, e.mark.line + 1, e.mark.column + 1}, "", "", kUnexpectedStructure + e.msg);
    throw GraphError(diag);
  }
}

}  // namespace servoflow
