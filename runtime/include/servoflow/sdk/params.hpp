#pragma once
// A block's parameters, declared once as data and bound strictly from the graph's YAML.
//
// In declare_params() a block points the schema at its own members; a member's current value is
// the default. The runtime binds the node's `params:` map to the schema: an unknown key, a
// missing required key, a value of the wrong type, an enum value that is not a choice or a value
// a validator refuses is an error naming file:line:column, the node, the key, the value found and
// what is valid. Nested YAML maps are addressed with dotted keys ("motor.R" binds
// `params: {motor: {R: 0.1}}`). Values with unit "s" or "Hz" also accept "200ms", "10kHz".
// A string whose entry has unit "file" (`s.add(...).unit = "file"`) is a path: a relative one is
// made relative to the file that gave the value (the graph, or the included file of a ${ref}).
//
//   s.add("channels", &channels_, "number of loops").range(1, kMaxChannels);
//   s.add("kp", &kp_, "proportional gain").finite();
//   s.add("values", &values_, "per-channel commands").size_of("channels").or_empty();
//   s.add_enum("anti_windup", &aw_, {{"clamp", AntiWindup::kClamp}, {"none", AntiWindup::kNone}},
//              "integrator protection under saturation");
//
// Validators are checked after every key is bound, on given values and defaults alike, so a
// block's configure() sees only values that pass them. `servoflow plugins NAME` prints them.

#include <cstdint>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace servoflow {

enum class ParamType { real, integer, boolean, text, real_list, real_table, choice };

inline const char* param_type_name(ParamType t) {
  switch (t) {
    case ParamType::real: return "number";
    case ParamType::integer: return "integer";
    case ParamType::boolean: return "bool";
    case ParamType::text: return "string";
    case ParamType::real_list: return "list of numbers";
    case ParamType::real_table: return "list of lists of numbers";
    case ParamType::choice: return "choice";
  }
  return "?";
}

// One validator, as data. Numeric checks apply to a number, an integer, or every number of a
// list or table; size checks to the length of a list or the rows of a table.
struct ParamCheck {
  enum class Kind {
    range,         ///< lo <= x <= hi
    positive,      ///< x > 0
    non_negative,  ///< x >= 0
    finite,        ///< not NaN or infinite
    non_empty,     ///< a string, list or table with at least one element
    size,          ///< exactly `count` elements (rows)
    size_of,       ///< as many elements (rows) as the integer parameter `other`
    columns,       ///< every row of a table has `count` numbers
  };
  Kind kind = Kind::finite;
  double lo = 0.0, hi = 0.0;
  int count = 0;
  std::string other;
};

// One choice of an enum parameter: its YAML name and the enumerator's value.
struct ParamChoice {
  std::string name;
  long long value = 0;
};

struct ParamEntry {
  std::string key;
  ParamType type = ParamType::real;
  void* target = nullptr;
  std::string description;
  std::string unit;
  std::vector<std::string> choices;  // text: allowed values (empty = any); choice: names
  std::vector<ParamChoice> enum_choices;                    // choice only
  void (*store_choice)(void* target, long long value) = nullptr;  // choice only: writes the enum
  long long (*load_choice)(const void* target) = nullptr;         // choice only: reads it
  bool is_required = false;
  bool empty_allowed = false;        // size checks pass an empty list (or_empty)
  std::string default_text;          // the default, as YAML, for `servoflow plugins`
  std::vector<ParamCheck> checks;

  ParamEntry& required() { is_required = true; default_text.clear(); return *this; }
  ParamEntry& one_of(std::vector<std::string> allowed) { choices = std::move(allowed); return *this; }
  ParamEntry& range(double lo, double hi) { return check({ParamCheck::Kind::range, lo, hi, 0, {}}); }
  ParamEntry& positive() { return check({ParamCheck::Kind::positive, 0, 0, 0, {}}); }
  ParamEntry& non_negative() { return check({ParamCheck::Kind::non_negative, 0, 0, 0, {}}); }
  ParamEntry& finite() { return check({ParamCheck::Kind::finite, 0, 0, 0, {}}); }
  ParamEntry& non_empty() { return check({ParamCheck::Kind::non_empty, 0, 0, 0, {}}); }
  ParamEntry& size(int n) { return check({ParamCheck::Kind::size, 0, 0, n, {}}); }
  ParamEntry& size_of(std::string integer_key) { return check({ParamCheck::Kind::size_of, 0, 0, 0, std::move(integer_key)}); }
  ParamEntry& columns(int n) { return check({ParamCheck::Kind::columns, 0, 0, n, {}}); }
  // An empty list passes the size checks: "not given" for an optional list.
  ParamEntry& or_empty() { empty_allowed = true; return *this; }

 private:
  ParamEntry& check(ParamCheck c) { checks.push_back(std::move(c)); return *this; }
};

class ParamSchema {
 public:
  ParamEntry& add(const std::string& key, double* v, const std::string& desc, const std::string& unit = "") {
    return push(key, ParamType::real, v, desc, unit, format(*v));
  }
  ParamEntry& add(const std::string& key, int* v, const std::string& desc, const std::string& unit = "") {
    return push(key, ParamType::integer, v, desc, unit, std::to_string(*v));
  }
  ParamEntry& add(const std::string& key, bool* v, const std::string& desc) {
    return push(key, ParamType::boolean, v, desc, "", *v ? "true" : "false");
  }
  ParamEntry& add(const std::string& key, std::string* v, const std::string& desc) {
    return push(key, ParamType::text, v, desc, "", *v);
  }
  ParamEntry& add(const std::string& key, std::vector<double>* v, const std::string& desc,
                  const std::string& unit = "") {
    return push(key, ParamType::real_list, v, desc, unit, format(*v));
  }
  ParamEntry& add(const std::string& key, std::vector<std::vector<double>>* v, const std::string& desc,
                  const std::string& unit = "") {
    std::string text = "[";
    for (std::size_t i = 0; i < v->size(); ++i) text += (i ? ", " : "") + format((*v)[i]);
    return push(key, ParamType::real_table, v, desc, unit, text + "]");
  }

  // A choice among names, bound to any enum (or integer) type E: the binder stores the chosen
  // enumerator, so the block never compares strings.
  template <class E>
  ParamEntry& add_enum(const std::string& key, E* v, std::initializer_list<std::pair<const char*, E>> choices,
                       const std::string& desc) {
    ParamEntry& e = push(key, ParamType::choice, v, desc, "", "");
    for (const auto& [name, value] : choices) {
      e.choices.emplace_back(name);
      e.enum_choices.push_back(ParamChoice{name, static_cast<long long>(value)});
      if (value == *v) e.default_text = name;
    }
    e.store_choice = [](void* t, long long x) { *static_cast<E*>(t) = static_cast<E>(x); };
    e.load_choice = [](const void* t) { return static_cast<long long>(*static_cast<const E*>(t)); };
    return e;
  }

  const std::vector<ParamEntry>& entries() const { return entries_; }

 private:
  ParamEntry& push(const std::string& key, ParamType type, void* target, const std::string& desc,
                   const std::string& unit, std::string default_text) {
    ParamEntry e;
    e.key = key;
    e.type = type;
    e.target = target;
    e.description = desc;
    e.unit = unit;
    e.default_text = std::move(default_text);
    entries_.push_back(std::move(e));
    return entries_.back();
  }
  static std::string format(double x) {
    std::ostringstream s;
    s.precision(12);
    s << x;
    return s.str();
  }
  static std::string format(const std::vector<double>& v) {
    std::string text = "[";
    for (std::size_t i = 0; i < v.size(); ++i) text += (i ? ", " : "") + format(v[i]);
    return text + "]";
  }

  std::vector<ParamEntry> entries_;
};

}  // namespace servoflow
