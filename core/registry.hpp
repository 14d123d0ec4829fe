// A small name -> factory registry per plug-in family. Each family's registry
// is a function-local static (e.g. controller_registry() in
// controllers/registry.cpp) built with all its built-in plug-ins on first use:
// thread-safe initialisation, and nothing depends on static self-registration,
// which the linker may drop from a static library.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/params.hpp"

namespace usv {

template <class T, class Context>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<T>(const json& section, const std::string& path,
                                                   const Context& ctx)>;
  struct Entry {
    std::string description;
    Factory factory;
  };

  explicit Registry(std::string family) : family_(std::move(family)) {}

  void add(const std::string& name, std::string description, Factory f) {
    entries_[name] = Entry{std::move(description), std::move(f)};
  }

  // Builds from a section {"type": name, ...}; an unknown name lists the valid ones.
  std::unique_ptr<T> create(const json& section, const std::string& path, const Context& ctx,
                            const std::string& default_type) const {
    if (!section.is_object()) throw InputError(path + ": must be a JSON object");
    std::string type = default_type;
    if (auto it = section.find("type"); it != section.end()) {
      if (!it->is_string()) throw InputError(path + ".type: must be a string");
      type = it->template get<std::string>();
    }
    auto e = entries_.find(type);
    if (e == entries_.end())
      throw InputError(path + ".type: unknown " + family_ + " \"" + type + "\" (known: " + names_joined() + ")");
    return e->second.factory(section, path, ctx);
  }

  std::vector<std::pair<std::string, std::string>> list() const {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& [k, v] : entries_) out.emplace_back(k, v.description);
    return out;
  }

  std::string names_joined() const {
    std::string s;
    for (const auto& [k, v] : entries_) s += (s.empty() ? "" : ", ") + k;
    return s;
  }
  bool contains(const std::string& name) const { return entries_.count(name) > 0; }
  const std::string& family() const { return family_; }

 private:
  std::string family_;
  std::map<std::string, Entry> entries_;
};

}  // namespace usv
