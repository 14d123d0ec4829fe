// Parameters are data: each plug-in declares its fields once in a
// `template <class Self, class V> static void visit(Self& self, V& v)` and the
// same list serves reading a JSON object (Self = P: defaults, type checks and
// unknown-key rejection) and writing the fully resolved object back
// (Self = const P). A parameter struct holds what the file says; validate() is a
// const check, and enums or other derived values are computed by the plug-in
// that uses them (in its constructor), never stored twice in the struct.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/types.hpp"

namespace usv {

using json = nlohmann::json;

// `s` with control characters, DEL and bytes that are not valid UTF-8 written
// as \xNN, so that a NUL or an escape sequence in a key cannot cut or garble a message.
// A name used as a folder name (configurations, compared controllers): 1 to 64
// characters from A-Z a-z 0-9 _ . -, not "." or "..".
bool safe_path_name(const std::string& n);
std::string printable(const std::string& s);

// Bad user input: the message names the offending key (non-printable bytes escaped).
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(printable(what)) {}
  explicit InputError(const char* what) : InputError(std::string(what)) {}
};

std::string join_path(const std::string& path, const std::string& key);

// Parses a whole string as a decimal array index (no sign, no spaces); false if it
// is not one or does not fit in std::size_t.
bool parse_index(const std::string& s, std::size_t& out);

// Dotted paths into a JSON tree ("controller.lambda2", "initial.eta.0"; array indices allowed).
std::vector<std::string> split_dotted(const std::string& dotted);
const json* json_at(const json& j, const std::string& dotted);
// Sets the value at a dotted path, creating objects on the way; `what` prefixes errors.
void json_set(json& j, const std::string& dotted, const json& value, const std::string& what);

// A key that may be absent, e.g. a controller's override of a scenario-level
// value: absent reads as "not given" and is not written back (unlike
// std::optional<double>, whose "no value" is the JSON null, e.g. "no limit").
template <class T>
struct OptionalKey : std::optional<T> {
  using std::optional<T>::optional;
};

// Reads the keys of one JSON object; remembers which were used so that
// finish() can reject the rest.
class ParamReader {
 public:
  ParamReader(const json& object, std::string path);

  void operator()(const char* key, double& v);
  void operator()(const char* key, int& v);
  void operator()(const char* key, bool& v);
  void operator()(const char* key, std::string& v);
  void operator()(const char* key, Vec3& v);
  void operator()(const char* key, std::optional<double>& v);
  void operator()(const char* key, std::vector<double>& v);
  template <class T>
  void operator()(const char* key, OptionalKey<T>& v) {
    if (obj_.is_object() && obj_.contains(key)) {
      T given{};
      (*this)(key, given);
      v.emplace(given);
    } else {
      used_.insert(key);
    }
  }

  // Marks a key as handled elsewhere (e.g. "type").
  void accept(const char* key) { used_.insert(key); }
  const json* find(const char* key);
  const std::string& path() const { return path_; }
  std::string key_path(const char* key) const { return join_path(path_, key); }
  // Throws InputError naming the first key that no field consumed.
  void finish() const;

 private:
  const json& obj_;
  std::string path_;
  std::set<std::string> used_;
};

class ParamWriter {
 public:
  explicit ParamWriter(json& out) : out_(out) {}
  template <class T>
  void operator()(const char* key, const T& v) { out_[key] = v; }
  void operator()(const char* key, const Vec3& v) { out_[key] = {v[0], v[1], v[2]}; }
  void operator()(const char* key, const std::optional<double>& v) {
    out_[key] = v ? json(*v) : json(nullptr);
  }
  template <class T>
  void operator()(const char* key, const OptionalKey<T>& v) {
    if (v) (*this)(key, *v);
  }

 private:
  json& out_;
};

// Reads P from `object` (defaults for missing keys), validates, rejects unknown keys.
template <class P>
P read_params(const json& object, const std::string& path, bool has_type_key = true) {
  if (!object.is_object()) throw InputError(path + ": must be a JSON object");
  P p;
  ParamReader r(object, path);
  if (has_type_key) r.accept("type");
  P::visit(p, r);
  r.finish();
  p.validate(path);
  return p;
}

template <class P>
json write_params(const P& p) {
  json out = json::object();
  ParamWriter w(out);
  P::visit(p, w);  // Self = const P: the writer only reads
  return out;
}

// Validation helpers: each throws InputError "<path.key>: <what> (got <value>)".
[[noreturn]] void fail_key(const std::string& path, const char* key, const std::string& what);
void require_positive(const std::string& path, const char* key, double v);
// v >= the smallest normal double (2.2250738585072014e-308): a divisor whose
// reciprocal the hot path forms once must have a finite one.
void require_normal_positive(const std::string& path, const char* key, double v);
void require_nonnegative(const std::string& path, const char* key, double v);
void require_positive(const std::string& path, const char* key, const Vec3& v);
void require_finite(const std::string& path, const char* key, double v);
void require_one_of(const std::string& path, const char* key, const std::string& v,
                    std::initializer_list<const char*> allowed);
// p, q odd positive integers with p > q (NTSM surfaces, eq. 27, 36).
void require_odd_ratio(const std::string& path, const char* pkey, int p, const char* qkey, int q);

// Checked parsing of user text (CLI options, --set indices, seeds): the whole
// string must be a decimal integer in range; otherwise InputError "<what>: ...".
// Seeds take the full unsigned 64-bit range [0, 18446744073709551615].
std::uint64_t parse_seed(const std::string& text, const std::string& what);
long parse_long(const std::string& text, long lo, long hi, const std::string& what);
// A seed in a JSON file: a non-negative integer or a string of decimal digits
// (for values beyond 2^53 that other tools would round), same range as parse_seed.
std::uint64_t seed_from_json(const json& j, const std::string& what);

// Shortest representation that reads back to the same double.
std::string format_number(double v);

}  // namespace usv
