// Dotted keys, printable messages, number parsing and formatting (core/params.hpp).
#include "core/params.hpp"

#include <cmath>
#include <limits>
#include <cstdint>
#include <cstdlib>
#include <charconv>

#include "core/math.hpp"

namespace usv {

std::string join_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::vector<std::string> split_dotted(const std::string& dotted) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : dotted) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

bool safe_path_name(const std::string& n) {
  if (n.empty() || n.size() > 64 || n == "." || n == "..") return false;
  for (char c : n)
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
          c == '-'))
      return false;
  return true;
}

std::string printable(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  auto hex = [&out](unsigned c) {
    static const char* d = "0123456789abcdef";
    out += "\\x";
    out += d[c >> 4];
    out += d[c & 15];
  };
  for (std::size_t i = 0; i < n;) {
    const unsigned c = p[i];
    if (c < 0x80) {
      if (c < 0x20 || c == 0x7f) hex(c);
      else out += static_cast<char>(c);
      ++i;
      continue;
    }
    // Copy a valid UTF-8 sequence as is; escape anything else byte by byte.
    int len = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
    bool ok = len > 0 && i + len <= n;
    unsigned cp = len == 2 ? c & 0x1F : len == 3 ? c & 0x0F : c & 0x07;
    for (int k = 1; ok && k < len; ++k) {
      ok = (p[i + k] & 0xC0) == 0x80;
      cp = (cp << 6) | (p[i + k] & 0x3F);
    }
    const unsigned min = len == 2 ? 0x80 : len == 3 ? 0x800 : 0x10000;
    ok = ok && cp >= min && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
    if (ok) {
      out.append(s, i, len);
      i += len;
    } else {
      hex(c);
      ++i;
    }
  }
  return out;
}

bool parse_index(const std::string& s, std::size_t& out) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) return false;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), out);
  return res.ec == std::errc() && res.ptr == s.data() + s.size();
}

const json* json_at(const json& j, const std::string& dotted) {
  const json* node = &j;
  for (const auto& p : split_dotted(dotted)) {
    if (node->is_array()) {
      std::size_t k = 0;
      if (!parse_index(p, k) || k >= node->size()) return nullptr;
      node = &(*node)[k];
    } else if (node->is_object()) {
      auto it = node->find(p);
      if (it == node->end()) return nullptr;
      node = &*it;
    } else {
      return nullptr;
    }
  }
  return node;
}

void json_set(json& j, const std::string& dotted, const json& value, const std::string& what) {
  const auto parts = split_dotted(dotted);
  json* node = &j;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    const bool last = i + 1 == parts.size();
    if (node->is_array()) {
      std::size_t k = 0;
      const bool digits = !p.empty() && p.find_first_not_of("0123456789") == std::string::npos;
      if (!digits)
        throw InputError(what + ": index \"" + p + "\" of " + dotted +
                         " must be a non-negative integer written in digits (0, 1, ...; the array has " +
                         std::to_string(node->size()) + " entries)");
      if (!parse_index(p, k) || k >= node->size())  // digits beyond size_t, or past the end
        throw InputError(what + ": index " + p + " of " + dotted + " out of range (the array has " +
                         std::to_string(node->size()) + " entries)");
      node = &(*node)[k];
    } else {
      if (node->is_null()) *node = json::object();
      if (!node->is_object()) throw InputError(what + ": " + dotted + " does not name an object member");
      node = &(*node)[p];
    }
    if (last) *node = value;
  }
}

std::uint64_t parse_seed(const std::string& text, const std::string& what) {
  std::uint64_t v = 0;
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (!digits || res.ec != std::errc() || res.ptr != text.data() + text.size())
    throw InputError(what + ": must be an integer in [0, 18446744073709551615] (got \"" + text + "\")");
  return v;
}

long parse_long(const std::string& text, long lo, long hi, const std::string& what) {
  long v = 0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || res.ec != std::errc() || res.ptr != text.data() + text.size() || v < lo || v > hi)
    throw InputError(what + ": must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     "] (got \"" + text + "\")");
  return v;
}

std::uint64_t seed_from_json(const json& j, const std::string& what) {
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  if (j.is_number_integer() && j.get<long long>() >= 0) return static_cast<std::uint64_t>(j.get<long long>());
  if (j.is_string()) return parse_seed(j.get<std::string>(), what);
  throw InputError(what + ": must be an integer in [0, 18446744073709551615] (got " + j.dump() + ")");
}

std::string format_number(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  return std::string(buf, res.ptr);
}

}  // namespace usv
