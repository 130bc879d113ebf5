#include "param_binder.hpp"

#include "servoflow/runner.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

namespace servoflow {

namespace {

bool passes(const ParamCheck& c, double x) {
  switch (c.kind) {
    case ParamCheck::Kind::range: return x >= c.lo && x <= c.hi;
    case ParamCheck::Kind::positive: return x > 0;
    case ParamCheck::Kind::non_negative: return x >= 0;
    case ParamCheck::Kind::finite: return std::isfinite(x);
    default: return true;
  }
}

bool check_applies(ParamType t, ParamCheck::Kind k) {
  const bool numeric = t == ParamType::real || t == ParamType::integer || t == ParamType::real_list ||
                       t == ParamType::real_table;
  switch (k) {
    case ParamCheck::Kind::range:
    case ParamCheck::Kind::positive:
    case ParamCheck::Kind::non_negative: return numeric;
    case ParamCheck::Kind::finite: return numeric && t != ParamType::integer;
    case ParamCheck::Kind::non_empty: return t == ParamType::text || t == ParamType::real_list || t == ParamType::real_table;
    case ParamCheck::Kind::size:
    case ParamCheck::Kind::size_of: return t == ParamType::real_list || t == ParamType::real_table;
    case ParamCheck::Kind::columns: return t == ParamType::real_table;
  }
  return false;
}

const char* check_name(ParamCheck::Kind k) {
  switch (k) {
    case ParamCheck::Kind::range: return "range";
    case ParamCheck::Kind::positive: return "positive";
    case ParamCheck::Kind::non_negative: return "non_negative";
    case ParamCheck::Kind::finite: return "finite";
    case ParamCheck::Kind::non_empty: return "non_empty";
    case ParamCheck::Kind::size: return "size";
    case ParamCheck::Kind::size_of: return "size_of";
    case ParamCheck::Kind::columns: return "columns";
  }
  return "?";
}

struct Located {
  YAML::Node node;
  std::string file;
};

class Binder {
 public:
  Binder(const ParamSchema& s, const NodeSpec& n, const GraphSpec& g, Diagnostics& d)
      : schema_(s), node_(n), graph_(g), diag_(d) {
    for (const auto& e : s.entries()) keys_.push_back(e.key);
  }

  void run() {
    if (node_.params && node_.params.IsMap()) walk(Located{node_.params, graph_.file}, "");
    for (const auto& e : schema_.entries())
      if (e.is_required && !bound_.count(e.key))
        diag_.error(node_.where, node_.name, e.key,
                    std::string("required parameter is missing (") + param_type_name(e.type) +
                        (e.unit.empty() ? "" : ", " + e.unit) + ": " + e.description + ")");
    if (!diag_.ok()) return;  // validators see only values that were bound
    for (const auto& e : schema_.entries())
      for (const auto& c : e.checks) validate(e, c);
  }

 private:
  // Resolves a "${a.b.c}" scalar into the definitions of the included files.
  Located resolve(const Located& v, const std::string& key, int depth = 0) {
    if (!v.node.IsScalar()) return v;
    const std::string& s = v.node.Scalar();
    if (s.size() < 4 || s.compare(0, 2, "${") != 0 || s.back() != '}') return v;
    std::string path = s.substr(2, s.size() - 3);
    std::size_t dot = path.find('.');
    std::string head = path.substr(0, dot);
    auto file_it = graph_.definitions.file_of_key.find(head);
    if (file_it == graph_.definitions.file_of_key.end() || depth > 8) {
      std::vector<std::string> names;
      for (const auto& [k, f] : graph_.definitions.file_of_key) names.push_back(k);
      diag_.error(location_of(v.file, v.node), node_.name, key,
                  "reference " + s + " names nothing in the included files; " + valid_list(head, names));
      return {YAML::Node(), v.file};
    }
    YAML::Node cur;
    cur.reset(graph_.definitions.root[head]);
    std::string walked = head;
    while (dot != std::string::npos) {
      std::size_t next = path.find('.', dot + 1);
      std::string part = path.substr(dot + 1, next == std::string::npos ? std::string::npos : next - dot - 1);
      if (cur.IsSequence()) {  // ${geometry.anchors.0}: list elements by index
        const bool index = !part.empty() && part.size() < 10 &&
                           std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; });
        if (!index || std::stoul(part) >= cur.size()) {
          diag_.error(location_of(v.file, v.node), node_.name, key,
                      "reference " + s + ": '" + walked + "' is a list of " + std::to_string(cur.size()) + "; '" + part +
                          "' is not an index of it");
          return {YAML::Node(), v.file};
        }
        cur.reset(cur[std::stoul(part)]);
        walked += "." + part;
        dot = next;
        continue;
      }
      if (!cur.IsMap() || !cur[part]) {
        std::vector<std::string> names;
        if (cur.IsMap())
          for (auto it = cur.begin(); it != cur.end(); ++it) names.push_back(it->first.Scalar());
        diag_.error(location_of(v.file, v.node), node_.name, key,
                    "reference " + s + ": '" + walked + "' has no '" + part + "'; " + valid_list(part, names));
        return {YAML::Node(), v.file};
      }
      cur.reset(cur[part]);  // rebind; YAML::Node::operator= would overwrite the definitions
      walked += "." + part;
      dot = next;
    }
    return resolve(Located{cur, file_it->second}, key, depth + 1);
  }

  bool is_prefix_of_some_key(const std::string& prefix) const {
    for (const auto& k : keys_)
      if (k.size() > prefix.size() && k.compare(0, prefix.size(), prefix) == 0 && k[prefix.size()] == '.') return true;
    return false;
  }

  void walk(const Located& map, const std::string& prefix) {
    for (auto it = map.node.begin(); it != map.node.end(); ++it) {
      std::string key = prefix + it->first.Scalar();
      Located value = resolve(Located{it->second, map.file}, key);
      if (!value.node) continue;  // reference error already reported
      const ParamEntry* entry = nullptr;
      for (const auto& e : schema_.entries())
        if (e.key == key) entry = &e;
      if (entry) {
        convert(*entry, value, location_of(map.file, it->first));
      } else if (value.node.IsMap() && is_prefix_of_some_key(key)) {
        walk(value, key + ".");
      } else {
        std::vector<std::string> candidates;
        for (const auto& k : keys_)
          if (k.compare(0, prefix.size(), prefix) == 0) candidates.push_back(k);
        diag_.error(location_of(map.file, it->first), node_.name, key,
                    "unknown parameter for " + node_.plugin + "; " + valid_list(key, candidates));
      }
    }
  }

  void mismatch(const ParamEntry& e, const Located& v, const std::string& detail = "") {
    std::string found = v.node.IsScalar() ? "'" + v.node.Scalar() + "'"
                        : v.node.IsSequence() ? "a list"
                        : v.node.IsMap()      ? "a map"
                                              : "nothing";
    diag_.error(location_of(v.file, v.node), node_.name, e.key,
                std::string("expected ") + param_type_name(e.type) + (e.unit.empty() ? "" : " (" + e.unit + ")") +
                    ", found " + found + (detail.empty() ? "" : "; " + detail));
  }

  bool to_real(const ParamEntry& e, const YAML::Node& n, double& out) {
    if (!n.IsScalar()) return false;
    try {
      out = n.as<double>();
      return true;
    } catch (const YAML::Exception&) {
    }
    std::int64_t ns = 0;
    if (e.unit == "s" && parse_duration_ns(n.Scalar(), ns)) {
      out = ns * 1e-9;
      return true;
    }
    if (e.unit == "Hz" && parse_rate_period_ns(n.Scalar(), ns)) {
      out = 1e9 / static_cast<double>(ns);
      return true;
    }
    return false;
  }

  void convert(const ParamEntry& e, const Located& v, const SourceLocation& key_where) {
    (void)key_where;
    bound_.insert(e.key);
    where_[e.key] = location_of(v.file, v.node);
    const YAML::Node& n = v.node;
    switch (e.type) {
      case ParamType::real: {
        double x = 0;
        if (!to_real(e, n, x)) return mismatch(e, v);
        *static_cast<double*>(e.target) = x;
        return;
      }
      case ParamType::integer: {
        try {
          if (!n.IsScalar()) return mismatch(e, v);
          *static_cast<int*>(e.target) = n.as<int>();
        } catch (const YAML::Exception&) {
          mismatch(e, v);
        }
        return;
      }
      case ParamType::boolean: {
        try {
          if (!n.IsScalar()) return mismatch(e, v);
          *static_cast<bool*>(e.target) = n.as<bool>();
        } catch (const YAML::Exception&) {
          mismatch(e, v);
        }
        return;
      }
      case ParamType::text: {
        if (!n.IsScalar()) return mismatch(e, v);
        const std::string& s = n.Scalar();
        if (!e.choices.empty() && std::find(e.choices.begin(), e.choices.end(), s) == e.choices.end()) {
          diag_.error(location_of(v.file, n), node_.name, e.key, "'" + s + "' is not allowed; " + valid_list(s, e.choices));
          return;
        }
        *static_cast<std::string*>(e.target) = resolve_file(e, v, s);
        return;
      }
      case ParamType::choice: {
        if (!n.IsScalar()) return mismatch(e, v);
        const std::string& s = n.Scalar();
        for (const auto& c : e.enum_choices)
          if (c.name == s) return e.store_choice(e.target, c.value);
        diag_.error(location_of(v.file, n), node_.name, e.key, "'" + s + "' is not allowed; " + valid_list(s, e.choices));
        return;
      }
      case ParamType::real_list: {
        std::vector<double> out;
        if (!list_of_reals(e, v, out)) return;
        *static_cast<std::vector<double>*>(e.target) = std::move(out);
        return;
      }
      case ParamType::real_table: {
        if (!n.IsSequence()) return mismatch(e, v);
        std::vector<std::vector<double>> out;
        for (const auto& row : n) {
          std::vector<double> r;
          if (!list_of_reals(e, resolve(Located{row, v.file}, e.key), r)) return;
          out.push_back(std::move(r));
        }
        *static_cast<std::vector<std::vector<double>>*>(e.target) = std::move(out);
        return;
      }
    }
  }

  // A text parameter with unit "file" names a file relative to the file that gave the value (the
  // graph, or the robot file a ${ref} points into), so a graph runs from any working directory;
  // a value from --set or the block harness stays relative to the working directory.
  static std::string resolve_file(const ParamEntry& e, const Located& v, const std::string& value) {
    if (e.unit != "file" || value.empty() || std::filesystem::path(value).is_absolute()) return value;
    const std::string from = location_of(v.file, v.node).file;
    std::error_code ec;
    if (from.empty() || !std::filesystem::is_regular_file(from, ec)) return value;
    return (std::filesystem::path(from).parent_path() / value).lexically_normal().string();
  }

  bool list_of_reals(const ParamEntry& e, const Located& v, std::vector<double>& out) {
    if (!v.node.IsSequence()) {
      mismatch(e, v);
      return false;
    }
    for (const auto& item : v.node) {
      double x = 0;
      if (!to_real(e, item, x)) {
        mismatch(e, Located{item, v.file}, "every element must be a number");
        return false;
      }
      out.push_back(x);
    }
    return true;
  }

  // Where a value came from, and how to say it is a default.
  SourceLocation where(const std::string& key) const {
    auto it = where_.find(key);
    return it != where_.end() ? it->second : node_.where;
  }
  std::string suffix(const ParamEntry& e) const {
    return bound_.count(e.key) ? "" : " (the default; set '" + e.key + "' in params)";
  }
  void refuse(const ParamEntry& e, const std::string& message) {
    diag_.error(where(e.key), node_.name, e.key, message + suffix(e));
  }

  // The numbers a numeric check applies to, with their positions for messages.
  void numbers(const ParamEntry& e, std::vector<std::pair<double, std::string>>& out) const {
    switch (e.type) {
      case ParamType::real: out.emplace_back(*static_cast<const double*>(e.target), ""); break;
      case ParamType::integer: out.emplace_back(*static_cast<const int*>(e.target), ""); break;
      case ParamType::real_list: {
        const auto& v = *static_cast<const std::vector<double>*>(e.target);
        for (std::size_t i = 0; i < v.size(); ++i) out.emplace_back(v[i], "[" + std::to_string(i) + "]");
        break;
      }
      case ParamType::real_table: {
        const auto& t = *static_cast<const std::vector<std::vector<double>>*>(e.target);
        for (std::size_t i = 0; i < t.size(); ++i)
          for (std::size_t j = 0; j < t[i].size(); ++j)
            out.emplace_back(t[i][j], "[" + std::to_string(i) + "][" + std::to_string(j) + "]");
        break;
      }
      default: break;
    }
  }

  // Elements of a list, rows of a table, characters of a string; -1 for other types.
  static long length_of(const ParamEntry& e) {
    switch (e.type) {
      case ParamType::real_list: return static_cast<long>(static_cast<const std::vector<double>*>(e.target)->size());
      case ParamType::real_table:
        return static_cast<long>(static_cast<const std::vector<std::vector<double>>*>(e.target)->size());
      case ParamType::text: return static_cast<long>(static_cast<const std::string*>(e.target)->size());
      default: return -1;
    }
  }

  void validate(const ParamEntry& e, const ParamCheck& c) {
    if (!check_applies(e.type, c.kind)) {
      refuse(e, std::string("the block declares a '") + check_name(c.kind) + "' check, which does not apply to a " +
                    param_type_name(e.type) + " (a bug in " + node_.plugin + ")");
      return;
    }
    switch (c.kind) {
      case ParamCheck::Kind::range:
      case ParamCheck::Kind::positive:
      case ParamCheck::Kind::non_negative:
      case ParamCheck::Kind::finite: return validate_numbers(e, c);
      case ParamCheck::Kind::non_empty:
        if (length_of(e) == 0)
          refuse(e, std::string("expected a non-empty ") + param_type_name(e.type) + ", found an empty one");
        return;
      case ParamCheck::Kind::size:
      case ParamCheck::Kind::size_of: return validate_size(e, c);
      case ParamCheck::Kind::columns: {
        const auto& t = *static_cast<const std::vector<std::vector<double>>*>(e.target);
        for (std::size_t i = 0; i < t.size(); ++i)
          if (static_cast<int>(t[i].size()) != c.count) {
            refuse(e, "expected rows of " + std::to_string(c.count) + " numbers, found " + std::to_string(t[i].size()) +
                          " in row " + std::to_string(i));
            return;
          }
        return;
      }
    }
  }

  void validate_numbers(const ParamEntry& e, const ParamCheck& c) {
    std::vector<std::pair<double, std::string>> xs;
    numbers(e, xs);
    for (const auto& [x, at] : xs) {
      if (passes(c, x)) continue;
      std::string what = e.type == ParamType::real || e.type == ParamType::integer ? param_type_name(e.type) : "numbers";
      std::string expected = c.kind == ParamCheck::Kind::finite ? "finite " + what : what + " " + describe_check(e, c);
      const bool unit = !e.unit.empty() && e.unit != "1";
      refuse(e, "expected " + expected + (unit ? " (" + e.unit + ")" : "") + ", found " + format_number(x) +
                    (at.empty() ? "" : " at " + at));
      return;  // one message per check
    }
  }

  void validate_size(const ParamEntry& e, const ParamCheck& c) {
    const long n = length_of(e);
    if (n == 0 && e.empty_allowed) return;
    long want = c.count;
    std::string expected = std::to_string(c.count);
    if (c.kind == ParamCheck::Kind::size_of) {
      const ParamEntry* other = nullptr;
      for (const auto& x : schema_.entries())
        if (x.key == c.other) other = &x;
      if (other == nullptr || other->type != ParamType::integer) {
        refuse(e, "the block sizes this parameter by '" + c.other + "', which is not an integer parameter (a bug in " +
                      node_.plugin + ")");
        return;
      }
      want = *static_cast<const int*>(other->target);
      expected = std::to_string(want) + " (" + c.other + ")";
    }
    if (n == want) return;
    const char* unit = e.type == ParamType::real_table ? " rows" : " numbers";
    refuse(e, "expected " + expected + unit + (e.empty_allowed ? " or none" : "") + ", found " + std::to_string(n));
  }

  const ParamSchema& schema_;
  const NodeSpec& node_;

  const GraphSpec& graph_;
  Diagnostics& diag_;
  std::vector<std::string> keys_;
  std::set<std::string> bound_;
  std::map<std::string, SourceLocation> where_;
};

}  // namespace

std::string format_number(double x) {
  std::ostringstream s;
  s.precision(12);
  s << x;
  return s.str();
}

std::string describe_check(const ParamEntry& e, const ParamCheck& c) {
  (void)e;
  switch (c.kind) {
    case ParamCheck::Kind::range: return "in [" + format_number(c.lo) + ", " + format_number(c.hi) + "]";
    case ParamCheck::Kind::positive: return "> 0";
    case ParamCheck::Kind::non_negative: return ">= 0";
    case ParamCheck::Kind::finite: return "finite";
    case ParamCheck::Kind::non_empty: return "not empty";
    case ParamCheck::Kind::size: return "length " + std::to_string(c.count);
    case ParamCheck::Kind::size_of: return "length = " + c.other;
    case ParamCheck::Kind::columns: return "rows of " + std::to_string(c.count);
  }
  return "?";
}

void bind_params(const ParamSchema& schema, const NodeSpec& node, const GraphSpec& graph, Diagnostics& diag) {
  Binder(schema, node, graph, diag).run();
}

void bind_params_text(const ParamSchema& schema, const std::string& params_yaml, const ParamsSource& source,
                      Diagnostics& diag) {
  GraphSpec g;
  g.file = source.file;
  if (!source.definitions_file.empty()) {
    g.definitions = load_definitions(source.definitions_file, diag);
    if (!diag.ok()) return;
  }
  NodeSpec n;
  n.name = source.node;
  n.plugin = source.plugin;
  n.where = source.where;
  try {
    n.params = YAML::Load(params_yaml);
  } catch (const YAML::Exception& e) {
    diag.error({source.file, e.mark.line + 1, e.mark.column + 1}, source.node, "", "bad parameter map: " + e.msg);
    return;
  }
  if (n.params && !n.params.IsMap() && !n.params.IsNull()) {
    diag.error(location_of(source.file, n.params), source.node, "", "parameters must be a map of key: value");
    return;
  }
  bind_params(schema, n, g, diag);
}

void bind_params_from_yaml(const ParamSchema& schema, const std::string& params_yaml, const std::string& definitions_file,
                           const std::string& who) {
  Diagnostics diag;
  bind_params_text(schema, params_yaml, ParamsSource{who, who, who, definitions_file, {definitions_file, 0, 0}}, diag);
  if (!diag.ok()) throw GraphError(diag);
}

}  // namespace servoflow
