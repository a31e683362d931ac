// A registry of things created by name from typed parameters: the gaits and the controllers
// (and controllers from plugins) are all found the same way. Registration is explicit (a
// function that adds the built-ins, and a plugin's entry point), never static initializers
// that a linker may drop.
#pragma once

#include "biped/support/name_suggestion.hpp"
#include "biped/support/parameters.hpp"

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace biped {

template <class Product>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Product>(const ParameterSet&)>;
  struct Entry {
    std::string name;
    std::string summary;
    std::vector<ParameterSpec> parameters;
    Factory make;
  };

  // `kind` names the products in messages ("gait", "controller").
  explicit Registry(std::string kind) : kind_(std::move(kind)) {}

  void add(Entry entry) {
    if (entry.name.empty()) throw std::invalid_argument(kind_ + " registered with an empty name");
    if (contains(entry.name)) throw std::invalid_argument(kind_ + " '" + entry.name + "' is registered twice");
    entries_.push_back(std::move(entry));
  }

  bool contains(const std::string& name) const {
    for (const auto& e : entries_)
      if (e.name == name) return true;
    return false;
  }

  const Entry& find(const std::string& name) const {
    for (const auto& e : entries_)
      if (e.name == name) return e;
    std::vector<std::string> valid;
    for (const auto& e : entries_) valid.push_back(e.name);
    throw std::invalid_argument("unknown " + kind_ + " '" + name + "'; valid: " + validNamesText(name, valid));
  }

  ParameterSet resolve(const std::string& name, const std::map<std::string, std::string>& overrides) const {
    return resolveParameters(find(name).parameters, overrides, kind_ + " '" + name + "'");
  }

  std::unique_ptr<Product> create(const std::string& name, const std::map<std::string, std::string>& overrides) const {
    return find(name).make(resolve(name, overrides));
  }

  const std::vector<Entry>& entries() const { return entries_; }
  const std::string& kind() const { return kind_; }

 private:
  std::string kind_;
  std::vector<Entry> entries_;
};

}  // namespace biped
