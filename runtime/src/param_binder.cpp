#include "param_binder.hpp"

#include "servoflow/runner.hpp"

#include <algorithm>
#include <set>

namespace servoflow {

namespace {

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
        *static_cast<std::string*>(e.target) = s;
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

  const ParamSchema& schema_;
  const NodeSpec& node_;
  const GraphSpec& graph_;
  Diagnostics& diag_;
  std::vector<std::string> keys_;
  std::set<std::string> bound_;
};

}  // namespace

void bind_params(const ParamSchema& schema, const NodeSpec& node, const GraphSpec& graph, Diagnostics& diag) {
  Binder(schema, node, graph, diag).run();
}

void bind_params_from_yaml(const ParamSchema& schema, const std::string& params_yaml, const std::string& definitions_file,
                           const std::string& who) {
  Diagnostics diag;
  GraphSpec g;
  g.file = who;
  g.definitions = load_definitions(definitions_file, diag);
  if (!diag.ok()) throw GraphError(diag);
  NodeSpec n;
  n.name = who;
  n.plugin = who;
  n.where = {definitions_file, 0, 0};
  try {
    n.params = YAML::Load(params_yaml);
  } catch (const YAML::Exception& e) {
    diag.error({who, 0, 0}, who, "", "bad parameter map: " + e.msg);
    throw GraphError(diag);
  }
  bind_params(schema, n, g, diag);
  if (!diag.ok()) throw GraphError(diag);
}

}  // namespace servoflow
