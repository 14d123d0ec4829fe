// Reference trajectories (x_d, y_d) with analytic derivatives (Assumption 2 of
// the paper needs continuous first and second derivatives; the exact omega' of
// the yaw law also needs the third). A new reference is one file plus one
// r.add(...) line in reference_registry() (references/registry.cpp), whose
// function-local static registry is built on first use.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "core/params.hpp"
#include "core/registry.hpp"
#include "core/types.hpp"

namespace usv {

class Reference {
 public:
  virtual ~Reference() = default;
  virtual RefPoint eval(double t) const = 0;
  virtual json to_json() const = 0;  // resolved parameters, including "type"
};

// The largest magnitude of a reference's position and derivatives: the
// guidance and the controllers square them (speed^2, tracking distance^2), so
// anything beyond sqrt(DBL_MAX) ~ 1.3e154 overflows; a margin for the sums.
constexpr double kMaxReferenceValue = 1e150;

// |value| at key at most kMaxReferenceValue, else an InputError naming the key.
inline void require_reference_value(const std::string& path, const char* key, double value) {
  if (!(std::fabs(value) <= kMaxReferenceValue))
    fail_key(path, key, format_number(value) + " is out of range: at most " + format_number(kMaxReferenceValue) +
                            " (the guidance and the controllers square the reference's values)");
}

// A size (at size_key, m) whose k-th derivative is at most size * rate^k, k = 1..3
// (rate at rate_key, 1/s): InputError naming the key responsible when one exceeds
// kMaxReferenceValue.
inline void require_reference_rates(const std::string& path, const char* size_key, double size, const char* rate_key,
                                    double rate) {
  require_reference_value(path, size_key, size);
  const double r = std::max(1.0, std::fabs(rate));
  if (!(std::fabs(size) * r * r * r <= kMaxReferenceValue))
    fail_key(path, rate_key, "gives derivatives of the reference beyond " + format_number(kMaxReferenceValue) + " (" +
                                 size_key + " " + format_number(size) + " times the rate " + format_number(rate) +
                                 " 1/s, cubed)");
}

struct NoContext {};
using ReferenceRegistry = Registry<Reference, NoContext>;
const ReferenceRegistry& reference_registry();
// Adds a reference type from outside the library (docs/extending.md): before any run;
// a name already registered is an InputError naming it. `origin` says where it
// came from (shown by `usvbench list`), e.g. the program's or the plug-in's name.
void register_reference(const std::string& name, const std::string& description, ReferenceRegistry::Factory factory,
                 const std::string& origin = "the program");

}  // namespace usv
