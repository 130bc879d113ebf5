#pragma once
// Strict binding of a node's `params:` YAML onto a block's ParamSchema.

#include "graph_spec.hpp"
#include "servoflow/sdk/params.hpp"

namespace servoflow {

// Writes every given value into the schema's targets; unknown keys, missing required keys and
// values of the wrong type become errors in `diag` (file:line:col, node, key, expected, found).
// Validators run after every key is bound, on given values and defaults alike.
void bind_params(const ParamSchema& schema, const NodeSpec& node, const GraphSpec& graph, Diagnostics& diag);

// Where a parameter snippet comes from, for its messages: `file` names the snippet (its line and
// column are the snippet's own), `where` the node itself (for missing keys and defaults).
struct ParamsSource {
  std::string file;
  std::string node;
  std::string plugin;
  std::string definitions_file;  // "" = none; else ${a.b} resolves into its top-level keys
  SourceLocation where;
};
// Binds a YAML map written like a node's `params:` (the block harness, bind_params_from_yaml).
void bind_params_text(const ParamSchema& schema, const std::string& params_yaml, const ParamsSource& source,
                      Diagnostics& diag);

// What a check accepts, as `servoflow plugins` prints it: "in [1, 16]", "> 0", "length = channels".
std::string describe_check(const ParamEntry& entry, const ParamCheck& check);
std::string format_number(double x);

}  // namespace servoflow
