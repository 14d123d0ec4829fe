// Reference trajectories (x_d, y_d) with analytic derivatives (Assumption 2 of
// the paper needs continuous first and second derivatives; the exact omega' of
// the yaw law also needs the third). A new reference is one file plus one
// r.add(...) line in reference_registry() (references/registry.cpp), whose
// function-local static registry is built on first use.
#pragma once

#include <memory>
#include <string>

#include "core/registry.hpp"
#include "core/types.hpp"

namespace usv {

class Reference {
 public:
  virtual ~Reference() = default;
  virtual RefPoint eval(double t) const = 0;
  virtual json to_json() const = 0;  // resolved parameters, including "type"
};

struct NoContext {};
using ReferenceRegistry = Registry<Reference, NoContext>;
const ReferenceRegistry& reference_registry();
// Adds a reference type from outside the library (docs/extending.md): before any run;
// a name already registered is an InputError naming it. `origin` says where it
// came from (shown by `usvbench list`), e.g. the program's or the plug-in's name.
void register_reference(const std::string& name, const std::string& description, ReferenceRegistry::Factory factory,
                 const std::string& origin = "the program");

}  // namespace usv
