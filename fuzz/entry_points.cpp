#include "fuzz/entry_points.hpp"

#include <typeinfo>
#include <vector>

#include "core/data_dir.hpp"
#include "core/json_file.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/sweep/sweep.hpp"
#include "experiments/tune/tune.hpp"

namespace usv::fuzz {

namespace {

std::string source(const std::string& rel) { return usv::data_path(rel); }

// A valid scenario must survive resolved() -> build -> resolved() unchanged, and dump to valid JSON text.
std::string check_valid(const json& j) {
  const Scenario s = build_scenario(j);
  const json r = s.resolved();
  const std::string text = r.dump();
  const json again = build_scenario(parse_json_strict(text, "resolved")).resolved();
  if (again.dump() != text) return "resolved() is not a fixed point:\n" + text + "\n" + again.dump();
  return "";
}

template <class F>
std::string guarded(F&& f) {
  try {
    return f();
  } catch (const InputError&) {
    return "";  // bad input, reported with its key: the specified outcome
  } catch (const std::exception& e) {
    return std::string("unexpected exception ") + typeid(e).name() + ": " + printable(e.what());
  } catch (...) {
    return "unexpected non-std exception";
  }
}

// Pins every path a sweep may name to a shipped file.
void pin_paths(json& j) {
  if (!j.is_object()) return;
  if (auto it = j.find("base"); it != j.end() && it->is_string()) *it = "../scenarios/paper_straight.json";
  if (auto it = j.find("configurations"); it != j.end() && it->is_array())
    for (auto& c : *it)
      if (c.is_object())
        if (auto f = c.find("fragment"); f != c.end() && f->is_string()) *f = "../scenarios/paper_circle.json";
}

// Pins the paths of a tune file and bounds its draws.
void pin_tune(json& j) {
  if (!j.is_object()) return;
  if (auto it = j.find("base"); it != j.end() && it->is_string()) *it = "../scenarios/paper_straight.json";
  for (const char* section : {"train", "test"}) {
    auto d = j.find(section);
    if (d == j.end() || !d->is_object()) continue;
    if (auto sw = d->find("sweep"); sw != d->end()) {
      if (sw->is_string())
        *sw = "../sweeps/paper_straight_mc.json";
      else
        pin_paths(*sw);
    }
    if (auto n = d->find("draws"); n != d->end() && n->is_number() && n->get<double>() > 16) *n = 16;
  }
}

}  // namespace

std::string check_tune_bytes(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return guarded([&]() -> std::string {
    json j = parse_json_strict(text, "fuzz_tune.json");
    pin_tune(j);
    const TuneSpec s = tune_from_json(j, source("tuning"));
    return check_valid(s.base);
  });
}

std::string check_scenario_bytes(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return guarded([&] { return check_valid(parse_json_strict(text, "fuzz.json")); });
}

std::string check_sweep_bytes(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return guarded([&]() -> std::string {
    json j = parse_json_strict(text, "fuzz_sweep.json");
    pin_paths(j);
    const Sweep s = sweep_from_json(j, source("sweeps"));
    for (long run = 0; run < 2 && run < s.runs; ++run) {
      const RunDraw d = draw_run(s, run);
      if (d.values.size() != s.variables.size()) return "draw_run: one value per variable expected";
      for (std::size_t c = 0; c < s.configs.size(); ++c) {
        const json spec = configured_scenario(s, d, c);
        try {
          build_scenario(spec);  // a draw may give a non-physical scenario: an "invalid" row, an InputError
        } catch (const InputError&) {
        }
      }
    }
    return "";
  });
}

std::string check_override_bytes(const std::uint8_t* data, std::size_t size) {
  static const json base = load_json_file(source("scenarios/paper_straight.json"));
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sets;
  std::size_t start = 0;
  while (start <= text.size() && sets.size() < 16) {
    const std::size_t nl = text.find('\n', start);
    sets.push_back(text.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  return guarded([&] {
    json j = base;
    apply_overrides(j, sets);
    return check_valid(j);
  });
}

}  // namespace usv::fuzz
