#pragma once
// Module registry, after libpointmatcher's: every module has a name, one line of documentation and
// typed parameters with defaults and valid ranges, so a YAML config can name it and `robicp list` can show it.
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "robicp/error.hpp"

namespace robicp {

enum class ParamKind { Int, Double, Bool, String, Choice };

struct ParamSpec {
  std::string name;
  ParamKind kind = ParamKind::Double;
  std::string default_value;
  std::string doc;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true, max_inclusive = true;
  std::vector<std::string> choices;  // for Choice

  // "a number in (0, 1]", "one of: mad, berg, none", ...
  std::string valid_text() const;
};

// Builders that keep module declarations one line per parameter.
ParamSpec int_param(std::string name, long def, std::string doc, double min = -std::numeric_limits<double>::infinity(),
                    double max = std::numeric_limits<double>::infinity());
// Bounds are inclusive unless marked open: double_param("ratio", 0.85, "...", 0, 1, /*min_open=*/true).
ParamSpec double_param(std::string name, double def, std::string doc, double min = -std::numeric_limits<double>::infinity(),
                       double max = std::numeric_limits<double>::infinity(), bool min_open = false, bool max_open = false);
ParamSpec bool_param(std::string name, bool def, std::string doc);
ParamSpec string_param(std::string name, std::string def, std::string doc);
ParamSpec choice_param(std::string name, std::string def, std::vector<std::string> choices, std::string doc);

// The validated parameter values of one module instance (every declared parameter present).
class Params {
 public:
  Params() = default;
  Params(std::string module, std::map<std::string, std::string> values)
      : module_(std::move(module)), values_(std::move(values)) {}
  const std::string& module() const { return module_; }
  const std::string& raw(const std::string& name) const;
  double get_double(const std::string& name) const;
  long get_int(const std::string& name) const;
  bool get_bool(const std::string& name) const;
  const std::string& get_string(const std::string& name) const { return raw(name); }
  const std::map<std::string, std::string>& values() const { return values_; }

 private:
  std::string module_;
  std::map<std::string, std::string> values_;
};

struct ModuleSpec {
  std::string name;  // libpointmatcher's name, e.g. "SurfaceNormalDataPointsFilter"
  std::string doc;   // one line
  std::vector<ParamSpec> params;

  // Checks names, kinds and ranges; fills defaults. Throws ConfigError naming the module, the parameter
  // and what is valid.
  Params validate(const std::map<std::string, std::string>& raw) const;
};

// One stage's modules. Each module class declares, beside its code,
//   static ModuleSpec spec();                                   // name, doc, parameters
//   static std::unique_ptr<Base> create(const Params& params);  // params validated against spec()
// and its stage's register file adds it: registry.add(X::spec(), X::create);
template <class Base>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Base>(const Params&)>;

  explicit Registry(std::string stage) : stage_(std::move(stage)) {}

  void add(ModuleSpec spec, Factory factory) {
    entries_.push_back({std::move(spec), std::move(factory)});
  }
  const ModuleSpec* find(const std::string& name) const {
    for (const auto& e : entries_)
      if (e.spec.name == name) return &e.spec;
    return nullptr;
  }
  std::unique_ptr<Base> create(const std::string& name, const std::map<std::string, std::string>& raw = {}) const {
    for (const auto& e : entries_)
      if (e.spec.name == name) return e.factory(e.spec.validate(raw));
    std::string valid;
    for (const auto& e : entries_) valid += (valid.empty() ? "" : ", ") + e.spec.name;
    throw ConfigError("unknown " + stage_ + " '" + name + "'; valid: " + valid);
  }
  std::vector<ModuleSpec> modules() const {
    std::vector<ModuleSpec> out;
    for (const auto& e : entries_) out.push_back(e.spec);
    return out;
  }
  const std::string& stage() const { return stage_; }

 private:
  struct Entry {
    ModuleSpec spec;
    Factory factory;
  };
  std::string stage_;
  std::vector<Entry> entries_;
};

}  // namespace robicp
