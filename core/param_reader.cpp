// The reader of parameter objects (ParamReader: defaults, type checks, unknown
// keys) and the value checks of validate() (require_*), core/params.hpp.
#include <cmath>
#include <limits>

#include "core/math.hpp"
#include "core/params.hpp"

namespace usv {

ParamReader::ParamReader(const json& object, std::string path) : obj_(object), path_(std::move(path)) {}

const json* ParamReader::find(const char* key) {
  used_.insert(key);
  auto it = obj_.find(key);
  if (it == obj_.end()) return nullptr;
  return &*it;
}

namespace {
std::string type_name(const json& j) { return j.type_name(); }
}  // namespace

void ParamReader::operator()(const char* key, double& v) {
  const json* j = find(key);
  if (!j) return;
  if (!j->is_number()) fail_key(path_, key, std::string("must be a number, not ") + type_name(*j));
  v = j->get<double>();
  require_finite(path_, key, v);
}

void ParamReader::operator()(const char* key, int& v) {
  const json* j = find(key);
  if (!j) return;
  if (j->is_number_integer()) {
    // Compare without negating: -LLONG_MIN would overflow.
    const bool fits = j->is_number_unsigned() ? j->get<std::uint64_t>() <= 1000000000ULL
                                              : j->get<long long>() >= -1000000000LL &&
                                                    j->get<long long>() <= 1000000000LL;
    if (!fits) fail_key(path_, key, "must be an integer with magnitude <= 1e9");
    v = static_cast<int>(j->get<long long>());
    return;
  }
  if (j->is_number_float()) {
    const double d = j->get<double>();
    if (std::floor(d) == d && std::fabs(d) <= 1e9) {  // the bound of the integer branch
      v = static_cast<int>(d);
      return;
    }
  }
  fail_key(path_, key, std::string("must be an integer, not ") +
                           (j->is_number() ? format_number(j->get<double>()) : type_name(*j)));
}

void ParamReader::operator()(const char* key, bool& v) {
  const json* j = find(key);
  if (!j) return;
  if (!j->is_boolean()) fail_key(path_, key, std::string("must be true or false, not ") + type_name(*j));
  v = j->get<bool>();
}

void ParamReader::operator()(const char* key, std::string& v) {
  const json* j = find(key);
  if (!j) return;
  if (!j->is_string()) fail_key(path_, key, std::string("must be a string, not ") + type_name(*j));
  v = j->get<std::string>();
}

void ParamReader::operator()(const char* key, Vec3& v) {
  const json* j = find(key);
  if (!j) return;
  if (!j->is_array() || j->size() != 3)
    fail_key(path_, key, "must be an array of 3 numbers");
  for (int i = 0; i < 3; ++i) {
    if (!(*j)[i].is_number())
      fail_key(path_, key, "must be an array of 3 numbers (entry " + std::to_string(i) + " is " +
                               type_name((*j)[i]) + ")");
    v[i] = (*j)[i].get<double>();
    if (!std::isfinite(v[i])) fail_key(path_, key, "entries must be finite");
  }
}

void ParamReader::operator()(const char* key, std::optional<double>& v) {
  const json* j = find(key);
  if (!j) return;
  if (j->is_null()) {
    v.reset();
    return;
  }
  if (!j->is_number()) fail_key(path_, key, std::string("must be a number or null, not ") + type_name(*j));
  v = j->get<double>();
  require_finite(path_, key, *v);
}

void ParamReader::operator()(const char* key, std::vector<double>& v) {
  const json* j = find(key);
  if (!j) return;
  if (!j->is_array()) fail_key(path_, key, std::string("must be an array of numbers, not ") + type_name(*j));
  v.clear();
  for (const auto& e : *j) {
    if (!e.is_number()) fail_key(path_, key, "must be an array of numbers");
    v.push_back(e.get<double>());
  }
}

void ParamReader::finish() const {
  if (!obj_.is_object()) return;
  for (auto it = obj_.begin(); it != obj_.end(); ++it) {
    if (!used_.count(it.key())) {
      std::string known;
      for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
      throw InputError(join_path(path_, it.key()) + ": unknown key (known keys here: " + known + ")");
    }
  }
}

void fail_key(const std::string& path, const char* key, const std::string& what) {
  throw InputError(join_path(path, key) + ": " + what);
}

void require_positive(const std::string& path, const char* key, double v) {
  if (!(v > 0)) fail_key(path, key, "must be > 0 (got " + format_number(v) + ")");
}

void require_normal_positive(const std::string& path, const char* key, double v) {
  require_positive(path, key, v);
  if (v < std::numeric_limits<double>::min())
    fail_key(path, key, "must be >= 2.2250738585072014e-308, the smallest normal double, so that its reciprocal is "
                        "finite (got " + format_number(v) + ")");
}

void require_nonnegative(const std::string& path, const char* key, double v) {
  if (!(v >= 0)) fail_key(path, key, "must be >= 0 (got " + format_number(v) + ")");
}

void require_positive(const std::string& path, const char* key, const Vec3& v) {
  for (int i = 0; i < 3; ++i)
    if (!(v[i] > 0))
      fail_key(path, key, "entries must be > 0 (entry " + std::to_string(i) + " is " + format_number(v[i]) + ")");
}

void require_finite(const std::string& path, const char* key, double v) {
  if (!std::isfinite(v)) fail_key(path, key, "must be finite");
}

void require_one_of(const std::string& path, const char* key, const std::string& v,
                    std::initializer_list<const char*> allowed) {
  std::string list;
  for (const char* a : allowed) {
    if (v == a) return;
    list += (list.empty() ? "" : ", ") + std::string("\"") + a + "\"";
  }
  fail_key(path, key, "must be one of " + list + " (got \"" + v + "\")");
}

void require_odd_ratio(const std::string& path, const char* pkey, int p, const char* qkey, int q) {
  if (!is_odd_positive(p)) fail_key(path, pkey, "must be an odd positive integer (got " + std::to_string(p) + ")");
  if (!is_odd_positive(q)) fail_key(path, qkey, "must be an odd positive integer (got " + std::to_string(q) + ")");
  if (!(p > q))
    fail_key(path, pkey, "must be greater than " + std::string(qkey) + " (got " + std::to_string(p) +
                             " <= " + std::to_string(q) + ")");
}

}  // namespace usv
