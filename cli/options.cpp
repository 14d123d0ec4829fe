// The numeric option checks of cli/commands.hpp, and capped().
#include <algorithm>
#include <charconv>
#include <cmath>

#include "cli/commands.hpp"
#include "core/params.hpp"

namespace usv::cli {

namespace {

// A CLI11 validator from a parser that throws InputError: its message, without the leading "value: ".
CLI::Validator from_parser(std::function<void(const std::string&)> parse, std::string description) {
  return CLI::Validator(
      [parse = std::move(parse)](std::string& text) -> std::string {
        try {
          parse(text);
          return {};
        } catch (const InputError& e) {
          std::string m = e.what();
          const std::string prefix = "value: ";
          return m.compare(0, prefix.size(), prefix) == 0 ? m.substr(prefix.size()) : m;
        }
      },
      std::move(description));
}

}  // namespace

std::string capped(const std::string& s) {
  constexpr std::size_t kMax = 200;
  std::string out;
  std::size_t i = 0;
  while (i < s.size()) {
    const std::size_t end = std::min(s.find(' ', i), s.size());
    if (end - i > kMax) {
      std::size_t k = kMax;  // not inside a UTF-8 sequence
      while (k > 0 && (static_cast<unsigned char>(s[i + k]) & 0xC0) == 0x80) --k;
      out.append(s, i, k).append("...(" + std::to_string(end - i) + " bytes)");
    } else {
      out.append(s, i, end - i);
    }
    if (end < s.size()) out += ' ';
    i = end + 1;
  }
  return out;
}

CLI::Validator integer_in(long lo, long hi) {
  return from_parser([lo, hi](const std::string& t) { parse_long(t, lo, hi, "value"); },
                     "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

CLI::Validator seed_value() {
  return from_parser([](const std::string& t) { parse_seed(t, "value"); }, "SEED in [0, 2^64-1]");
}

CLI::Validator positive_real() {
  return from_parser(
      [](const std::string& t) {
        double v = 0;
        const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
        if (t.empty() || res.ec != std::errc() || res.ptr != t.data() + t.size() || !std::isfinite(v) || v <= 0)
          throw InputError("value: must be a finite number > 0 (got \"" + t + "\")");
      },
      "NUMBER > 0");
}

}  // namespace usv::cli
