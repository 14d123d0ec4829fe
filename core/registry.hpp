// A small name -> factory registry per plug-in family. Each family's registry
// is a function-local static (e.g. controller_registry() in
// controllers/registry.cpp) built with all its built-in plug-ins on first use:
// thread-safe initialisation, and nothing depends on static self-registration,
// which the linker may drop from a static library. Code outside the library
// adds its own types through the family's register_* function
// (register_controller in controllers/controller.hpp, ...; docs/extending.md):
// add_external refuses a name that is already taken and records where the
// type came from. Registration happens before any run: it is serialised by a
// mutex, but create() and list() do not lock, so no run may build a scenario
// while a type is being registered.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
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
    std::string origin;  // "built-in", or who registered it (a plug-in's path, a program)
  };
  static constexpr const char* kBuiltIn = "built-in";

  explicit Registry(std::string family) : family_(std::move(family)) {}

  // A built-in type (the family's registry.cpp).
  void add(const std::string& name, std::string description, Factory f) {
    entries_[name] = Entry{std::move(description), std::move(f), kBuiltIn};
  }

  // A type from outside the library; a name already registered is an InputError naming it
  // and where the first one came from. `origin` is shown by `usvbench list`.
  void add_external(const std::string& name, std::string description, Factory f, std::string origin) {
    static std::mutex mutex;  // one per family type; a registry itself stays movable
    const std::lock_guard<std::mutex> lock(mutex);
    if (name.empty()) throw InputError(family_ + " type name: must not be empty");
    if (!f) throw InputError(family_ + " type \"" + name + "\": no factory given");
    if (auto it = entries_.find(name); it != entries_.end())
      throw InputError("duplicate " + family_ + " type \"" + name + "\" (already registered by " + it->second.origin + ")");
    entries_[name] = Entry{std::move(description), std::move(f), std::move(origin)};
  }

  // Removes a type added by add_external (a built-in one stays); false if there is none.
  // Like registration, only while no run builds a scenario.
  bool remove_external(const std::string& name) {
    auto it = entries_.find(name);
    if (it == entries_.end() || it->second.origin == kBuiltIn) return false;
    entries_.erase(it);
    return true;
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
  // Where a registered type came from (kBuiltIn for the library's own); "" if unknown.
  std::string origin(const std::string& name) const {
    auto e = entries_.find(name);
    return e == entries_.end() ? std::string() : e->second.origin;
  }
  const std::string& family() const { return family_; }

 private:
  std::string family_;
  std::map<std::string, Entry> entries_;
};

}  // namespace usv
