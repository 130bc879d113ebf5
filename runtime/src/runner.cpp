// check, plugins and graph --dot: the read-only entry points of the CLI.

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "graph_builder.hpp"
#include "install_layout.hpp"
#include "node_logger.hpp"
#include "param_binder.hpp"
#include "servoflow/runner.hpp"

namespace servoflow {

extern const char* const kGitRevision;  // build_info.cpp, generated
extern const char* const kVersion;

GraphSpec load_for_run(const GraphOptions& opt) {
  LoadOptions lo;
  lo.variants = opt.variants;
  lo.sets = opt.sets;
  lo.overlays = opt.overlays;
  return load_graph(opt.graph_file, lo);
}

int check_graph(const GraphOptions& opt) {
  PluginRegistry registry;
  try {
    BuiltGraph g = build_graph(load_for_run(opt), registry);
    std::printf("%s: graph '%s' is valid: %zu nodes, %zu topics, base tick %g ms, %s, %g s\n", opt.graph_file.c_str(),
                g.spec.name.c_str(), g.nodes.size(), g.topics.size(), g.base_period_ns * 1e-6,
                g.spec.clock.mode == ClockMode::lockstep ? "lockstep" : "realtime", g.spec.clock.duration_ns * 1e-9);
    std::printf("schedule:");
    for (int i : g.schedule) std::printf(" %s", g.nodes[static_cast<std::size_t>(i)].spec->name.c_str());
    std::printf("\n");
    return kExitOk;
  } catch (const GraphError& e) {
    std::fputs(e.what(), stderr);
    return kExitError;
  }
}

std::vector<NodeParameters> graph_parameters(const GraphOptions& opt) {
  PluginRegistry registry;
  BuiltGraph g = build_graph(load_for_run(opt), registry);
  std::vector<NodeParameters> out;
  for (const BuiltNode& n : g.nodes) {
    NodeParameters p;
    p.name = n.spec->name;
    p.plugin = n.spec->plugin;
    p.role = role_name(n.role);
    // Declaring again reads the bound members: each entry's default text is its current value.
    ParamSchema schema;
    n.handle.block->declare_params(schema);
    for (const ParamEntry& e : schema.entries()) p.values.emplace_back(e.key, e.default_text);
    out.push_back(std::move(p));
  }
  return out;
}

namespace {

std::string port_line(const PortSpec& p) {
  std::string s = "    " + p.name + ": " + message_type_name(p.type) + "[" + std::to_string(p.size) + "]";
  if (message_has_aux(p.type)) s += " + " + std::to_string(p.aux_size) + " load cells";
  s += "  (" + canonical_unit(p.unit) + ")";
  if (!p.required) s += " optional";
  return s + "  " + p.description;
}

// A parameter as `servoflow plugins` shows it, one field per column (data, so that other
// printers, e.g. a Markdown table, can be written over the same rows).
struct ParamRow {
  std::string key, type, unit, default_value, valid, description;
};

ParamRow param_row(const ParamEntry& p) {
  ParamRow r{p.key, param_type_name(p.type), p.unit, p.is_required ? "required" : p.default_text, "", p.description};
  std::vector<std::string> valid;
  if (!p.choices.empty()) valid.push_back("one of: " + join(p.choices, " | "));
  const bool elements = p.type == ParamType::real_list || p.type == ParamType::real_table;
  for (const auto& c : p.checks) {
    const bool numeric = c.kind == ParamCheck::Kind::range || c.kind == ParamCheck::Kind::positive ||
                         c.kind == ParamCheck::Kind::non_negative || c.kind == ParamCheck::Kind::finite;
    valid.push_back((elements && numeric ? "each " : "") + describe_check(p, c));
  }
  if (p.empty_allowed) valid.push_back("or empty");
  r.valid = join(valid, ", ");
  return r;
}

void print_param_text(const ParamRow& r) {
  std::string unit = r.unit.empty() ? "" : " [" + r.unit + "]";
  std::string def = r.default_value == "required" ? "required" : "default " + r.default_value;
  std::string valid = r.valid.empty() ? "" : "; " + r.valid;
  std::printf("    %s: %s%s, %s%s  %s\n", r.key.c_str(), r.type.c_str(), unit.c_str(), def.c_str(), valid.c_str(),
              r.description.c_str());
}

// Why the library of `name`'s family (the part before '.') was refused, when its file is on the
// path but did not load (another ABI, not a plugin); "" when there is no such file.
std::string refusal_of_family(PluginRegistry& registry, const std::string& name) {
  const std::string family = name.substr(0, name.find('.'));
  bool present = false;
  for (const auto& dir : registry.search_path())
    present = present || std::filesystem::exists(std::filesystem::path(dir) / ("libservoflow_" + family + ".so"));
  if (!present) return "";
  try {
    registry.library_for(family + ".");
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

int print_plugins(const std::string& name) {
  PluginRegistry registry;
  std::vector<std::string> errors;
  auto libs = registry.load_all(&errors);
  for (const auto& e : errors) std::fprintf(stderr, "warning: %s\n", e.c_str());
  if (name.empty()) {
    std::printf("search path: %s\n", join(registry.search_path(), ":").c_str());
    for (const auto& lib : libs) {
      std::printf("\n%s  (%s)\n", lib->manifest->library, lib->path.c_str());
      for (std::size_t i = 0; i < lib->manifest->count; ++i)
        std::printf("  %-28s %s\n", lib->manifest->blocks[i].name, lib->manifest->blocks[i].description);
    }
    return kExitOk;
  }
  std::vector<std::string> all;
  bool shown = false;
  for (const auto& lib : libs) {
    for (std::size_t i = 0; i < lib->manifest->count; ++i) {
      const BlockFactory& f = lib->manifest->blocks[i];
      all.push_back(f.name);
      if (name != f.name && name != lib->manifest->library) continue;
      shown = true;
      BlockDescription d = describe_block(f);
      std::printf("%s — %s\n  library: %s\n  role: %s, direct feedthrough: %s\n", f.name, f.description, lib->path.c_str(),
                  role_name(d.role), d.feedthrough ? "yes" : "no (may close a feedback loop)");
      if (!d.configure_error.empty())
        std::printf("  (ports depend on parameters; with defaults: %s)\n", d.configure_error.c_str());
      std::printf("  inputs:%s\n", d.inputs.empty() ? " none" : "");
      for (const auto& p : d.inputs) std::printf("%s\n", port_line(p).c_str());
      std::printf("  outputs:%s\n", d.outputs.empty() ? " none" : "");
      for (const auto& p : d.outputs) std::printf("%s\n", port_line(p).c_str());
      std::printf("  parameters:%s\n", d.params.empty() ? " none" : "");
      for (const auto& p : d.params) print_param_text(param_row(p));
      std::printf("\n");
    }
  }
  if (!shown) {
    if (std::string refused = refusal_of_family(registry, name); !refused.empty()) {
      std::fprintf(stderr, "error: %s\n", refused.c_str());
      return kExitError;
    }
    std::fprintf(stderr, "error: no plugin or block named '%s'; %s\n", name.c_str(), valid_list(name, all).c_str());
    return kExitError;
  }
  return kExitOk;
}

namespace {

// GitHub's heading anchor of "`control.pid`": lower case, '.' and '`' dropped.
std::string anchor_of(const std::string& name) {
  std::string a;
  for (char c : name)
    if (c != '.') a += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return a;
}

// A Markdown table cell: no line breaks, '|' escaped.
std::string md(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else out += (c == '\n' ? ' ' : c);
  }
  return out;
}

void print_ports_markdown(const char* what, const std::vector<PortSpec>& ports) {
  if (ports.empty()) {
    std::printf("%s: none.\n\n", what);
    return;
  }
  std::printf("| %s | type | size | unit | |\n|---|---|---|---|---|\n", what);
  for (const auto& p : ports) {
    std::string size = std::to_string(p.size);
    if (message_has_aux(p.type)) size += " + " + std::to_string(p.aux_size) + " load cells";
    std::printf("| `%s` | %s | %s | %s | %s%s |\n", p.name.c_str(), message_type_name(p.type), size.c_str(),
                md(canonical_unit(p.unit)).c_str(), p.required ? "" : "optional; ", md(p.description).c_str());
  }
  std::printf("\n");
}

void print_block_markdown(const BlockFactory& f) {
  const BlockDescription d = describe_block(f);
  std::printf("### `%s`\n\n%s. Role %s, direct feedthrough %s.\n\n", f.name, md(f.description).c_str(),
              role_name(d.role), d.feedthrough ? "yes" : "no (may close a feedback loop)");
  if (!d.configure_error.empty()) std::printf("Ports depend on parameters; with the defaults: %s\n\n", md(d.configure_error).c_str());
  print_ports_markdown("input", d.inputs);
  print_ports_markdown("output", d.outputs);
  if (d.params.empty()) {
    std::printf("Parameters: none.\n\n");
    return;
  }
  std::printf("| parameter | type | unit | default | valid | |\n|---|---|---|---|---|---|\n");
  for (const auto& p : d.params) {
    const ParamRow r = param_row(p);
    std::printf("| `%s` | %s | %s | %s | %s | %s |\n", r.key.c_str(), r.type.c_str(), md(r.unit).c_str(),
                md(r.default_value).c_str(), md(r.valid).c_str(), md(r.description).c_str());
  }
  std::printf("\n");
}

}  // namespace

int print_plugins_markdown() {
  PluginRegistry registry;
  std::vector<std::string> errors;
  auto libs = registry.load_all(&errors);
  for (const auto& e : errors) std::fprintf(stderr, "warning: %s\n", e.c_str());
  std::sort(libs.begin(), libs.end(), [](const auto& a, const auto& b) {
    return std::string(a->manifest->library) < std::string(b->manifest->library);
  });
  std::printf("# Blocks\n\n<!-- generated by `servoflow plugins --markdown` (tools/update_blocks_docs.sh); a ctest "
              "checks it is current -->\n\nEvery block the plugin libraries register: ports (message type, size, "
              "unit) and parameters (type, unit, default, valid values). Sizes are those the defaults give.\n\n");
  for (const auto& lib : libs) {
    std::printf("- **%s**:", lib->manifest->library);
    for (std::size_t i = 0; i < lib->manifest->count; ++i) std::printf(" [`%s`](#%s)", lib->manifest->blocks[i].name,
                                                                       anchor_of(lib->manifest->blocks[i].name).c_str());
    std::printf("\n");
  }
  for (const auto& lib : libs) {
    std::printf("\n## %s\n\n", lib->manifest->library);
    for (std::size_t i = 0; i < lib->manifest->count; ++i) print_block_markdown(lib->manifest->blocks[i]);
  }
  return errors.empty() ? kExitOk : kExitError;
}

RuntimeInfo runtime_info() {
  const InstallLayout& l = install_layout();
  RuntimeInfo i;
  i.version = kVersion;
  i.git_revision = kGitRevision;
  i.sdk_version = kSdkVersion;
  i.abi_version = kAbiVersion;
  i.build_tree = l.build_tree;
  i.library = l.library;
  i.view_dir = l.view_dir;
  i.data_dir = l.data_dir;
  i.plugin_path = PluginRegistry().search_path();
  return i;
}

int print_version() {
  const RuntimeInfo i = runtime_info();
  std::printf("servoflow %s (%s), plugin SDK %s, ABI %u\n", i.version.c_str(), i.git_revision.c_str(),
              i.sdk_version.c_str(), i.abi_version);
  std::printf("library:     %s%s\n", i.library.c_str(), i.build_tree ? " (build tree)" : "");
  std::printf("plugin path: %s\n", join(i.plugin_path, ":").c_str());
  std::printf("view page:   %s\n", i.view_dir.c_str());
  std::printf("graphs:      %s/graphs\n", i.data_dir.c_str());
  return kExitOk;
}

int print_graph_dot(const GraphOptions& opt, const std::string& out_file) {
  PluginRegistry registry;
  BuiltGraph g;
  try {
    g = build_graph(load_for_run(opt), registry);
  } catch (const GraphError& e) {
    std::fputs(e.what(), stderr);
    return kExitError;
  }
  std::string dot = "digraph \"" + g.spec.name + "\" {\n  rankdir=LR;\n  node [fontname=\"Helvetica\"];\n";
  std::map<std::string, std::vector<int>> by_process;
  for (std::size_t i = 0; i < g.nodes.size(); ++i) by_process[g.nodes[i].process].push_back(static_cast<int>(i));
  for (const auto& [proc, members] : by_process) {
    if (!proc.empty()) dot += "  subgraph \"cluster_" + proc + "\" {\n    label=\"process " + proc + "\";\n";
    for (int i : members) {
      const BuiltNode& n = g.nodes[static_cast<std::size_t>(i)];
      char rate[64];
      std::snprintf(rate, sizeof rate, "%g Hz", 1e9 / static_cast<double>(n.spec->period_ns));
      dot += "    \"" + n.spec->name + "\" [shape=box, style=\"rounded,filled\", fillcolor=\"" +
             (n.feedthrough ? "#dfe9f7" : "#f7e6d0") + "\", label=\"" + n.spec->name + "\\n" + n.spec->plugin + "\\n" +
             rate + "\"];\n";
    }
    if (!proc.empty()) dot += "  }\n";
  }
  for (const auto& t : g.topics) {
    dot += "  \"" + t.name + "\" [shape=ellipse, fontsize=10, label=\"" + t.name + "\\n" + message_type_name(t.spec.type) +
           " (" + canonical_unit(t.spec.unit) + ")\"];\n";
    if (t.writer >= 0) dot += "  \"" + g.nodes[static_cast<std::size_t>(t.writer)].spec->name + "\" -> \"" + t.name + "\";\n";
    for (const auto& [ni, pi] : t.readers) {
      (void)pi;
      dot += "  \"" + t.name + "\" -> \"" + g.nodes[static_cast<std::size_t>(ni)].spec->name + "\";\n";
    }
  }
  dot += "}\n";
  if (out_file.empty() || out_file == "-") {
    std::fputs(dot.c_str(), stdout);
  } else {
    std::ofstream f(out_file);
    if (!f) {
      std::fprintf(stderr, "error: cannot write %s\n", out_file.c_str());
      return kExitError;
    }
    f << dot;
  }
  return kExitOk;
}

}  // namespace servoflow
