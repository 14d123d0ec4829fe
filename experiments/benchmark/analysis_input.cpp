// Reading a benchmark folder for the statistics stage: design.json,
// tuning.json and the held-out rows of per_draw.csv, each checked, with an
// InputError naming the file and the key (or line and column) when malformed.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>

#include "core/json_file.hpp"
#include "experiments/benchmark/analysis_internal.hpp"

namespace usv::bench_analysis {

namespace {

[[noreturn]] void bad(const std::string& file, const std::string& key, const std::string& what) {
  throw InputError(file + ": " + key + ": " + what);
}

// j's member `key` (dotted); `shown` names it in the message (its full path in the file).
const json& need(const json& j, const std::string& file, const std::string& key, const std::string& shown = "") {
  const json* v = j.is_object() ? json_at(j, key) : nullptr;
  if (!v) bad(file, shown.empty() ? key : shown, "missing");
  return *v;
}

std::string need_name(const json& v, const std::string& file, const std::string& key) {
  if (!v.is_string() || !safe_path_name(v.get<std::string>()))
    bad(file, key, "must be a name of 1 to 64 characters from A-Z a-z 0-9 _ . - (got " + printable(v.dump()) + ")");
  return v.get<std::string>();
}

std::string seed_text(const json& v, const std::string& file, const std::string& key) {
  if (!v.is_number_integer()) bad(file, key, "must be an integer (got " + printable(v.dump()) + ")");
  return v.dump();
}

// A number cell; empty, "nan" and "null" are NaN (a missing metric). ok = false when unparsable.
double cell_number(const std::string& s, bool& ok) {
  ok = true;
  if (s.empty() || s == "nan" || s == "NaN" || s == "null") return std::nan("");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  ok = end == s.c_str() + s.size() && errno != ERANGE;
  return v;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out(1);
  for (char ch : line) {
    if (ch == ',')
      out.emplace_back();
    else
      out.back() += ch;
  }
  return out;
}

void read_design(Inputs& in, const std::string& file) {
  const json d = load_json_file(file);
  if (!d.is_object()) bad(file, "(top level)", "must be an object");
  in.proposed = need_name(need(d, file, "proposed"), file, "proposed");
  const json& cs = need(d, file, "controllers");
  if (!cs.is_array() || cs.size() < 2) bad(file, "controllers", "must be an array of at least two names");
  in.controllers.push_back(in.proposed);
  for (const auto& c : cs) {
    const std::string n = need_name(c, file, "controllers");
    if (n == in.proposed) continue;
    for (const auto& o : in.controllers)
      if (o == n) bad(file, "controllers", "names " + n + " twice");
    in.controllers.push_back(n);
  }
  if (in.controllers.size() != cs.size()) bad(file, "controllers", "must hold proposed (" + in.proposed + ") once");
  const json& ts = need(d, file, "tasks");
  if (!ts.is_array() || ts.empty()) bad(file, "tasks", "must be a non-empty array");
  for (const auto& t : ts) {
    TaskInfo ti;
    ti.name = need_name(need(t, file, "name", "tasks.name"), file, "tasks.name");
    if (ti.name == "overall") bad(file, "tasks.name", "\"overall\" is reserved for the task-weighted endpoint");
    const json& w = need(t, file, "weight", "tasks.weight");
    if (!w.is_number() || !(w.get<double>() > 0) || !std::isfinite(w.get<double>()))
      bad(file, "tasks.weight", "must be a positive number (task " + ti.name + ")");
    ti.weight = w.get<double>();
    const json& n = need(t, file, "heldout.draws", "tasks.heldout.draws");
    if (!n.is_number_integer() || n.get<long long>() < 1 || n.get<long long>() > 100000000)
      bad(file, "tasks.heldout.draws", "must be a positive integer (task " + ti.name + ")");
    ti.heldout = n.get<int>();
    if (const json* tr = json_at(t, "train.draws")) {
      if (!tr->is_number_integer() || tr->get<long long>() < 0 || tr->get<long long>() > 100000000)
        bad(file, "tasks.train.draws", "must be a non-negative integer (task " + ti.name + ")");
      ti.train = tr->get<int>();
    }
    if (task_index(in, ti.name) >= 0) bad(file, "tasks.name", "names " + ti.name + " twice");
    in.tasks.push_back(ti);
  }
  const json& ks = need(d, file, "tuning_seeds");
  if (!ks.is_array() || ks.empty()) bad(file, "tuning_seeds", "must be a non-empty array of integers");
  for (const auto& k : ks) in.seeds.push_back(seed_text(k, file, "tuning_seeds"));
  const json& a = need(d, file, "alpha");
  if (!a.is_number() || !(a.get<double>() > 0 && a.get<double>() < 1)) bad(file, "alpha", "must be in (0, 1)");
  in.alpha = a.get<double>();
  const json& f = need(d, file, "forced");
  if (!f.is_boolean()) bad(file, "forced", "must be true or false");
  in.forced = f.get<bool>();
  const json& p = need(d, file, "smallest_attainable_adjusted_p");
  if (!p.is_number()) bad(file, "smallest_attainable_adjusted_p", "must be a number");
  in.smallest_p = p.get<double>();
  const json& fam = need(d, file, "family.primary");
  if (!fam.is_array() || fam.empty()) bad(file, "family.primary", "must be a non-empty array");
  for (const auto& m : fam) {
    FamilyMember fm{need_name(need(m, file, "baseline", "family.primary.baseline"), file, "family.primary.baseline"),
                    need_name(need(m, file, "task", "family.primary.task"), file, "family.primary.task")};
    if (fm.baseline == in.proposed || controller_index(in, fm.baseline) < 0)
      bad(file, "family.primary.baseline", fm.baseline + " is not a baseline among controllers");
    if (fm.task != "overall" && task_index(in, fm.task) < 0)
      bad(file, "family.primary.task", fm.task + " is neither a task nor overall");
    for (const auto& o : in.family)
      if (o.baseline == fm.baseline && o.task == fm.task) bad(file, "family.primary", "lists " + fm.baseline + "/" + fm.task + " twice");
    in.family.push_back(fm);
  }
  const json& size = need(d, file, "family.size");
  if (!size.is_number_integer() || size.get<long long>() != static_cast<long long>(in.family.size()))
    bad(file, "family.size", "must equal the number of family.primary members (" + std::to_string(in.family.size()) + ")");
}

void read_tuning(Inputs& in, const std::string& file) {
  in.tuning = load_json_file(file);
  const json* root = in.tuning.is_object() && in.tuning.contains("controllers") ? &in.tuning["controllers"] : &in.tuning;
  for (const auto& c : in.controllers) {
    // Looked up whole, not as a dotted path: a controller name may hold a '.'.
    if (!root->is_object() || !root->contains(c)) bad(file, c, "missing (every controller of design.json has an entry)");
    const json& e = (*root)[c];
    const std::string key = c + ".chosen_seed";
    const std::string s = seed_text(need(e, file, "chosen_seed", key), file, key);
    int k = -1;
    for (std::size_t i = 0; i < in.seeds.size(); ++i)
      if (in.seeds[i] == s) k = static_cast<int>(i);
    if (k < 0) bad(file, key, s + " is not among design.json's tuning_seeds");
    in.chosen.push_back(k);
    const json& seeds = need(e, file, "seeds", c + ".seeds");
    if (!seeds.is_array()) bad(file, c + ".seeds", "must be an array");
  }
}

void read_per_draw(Inputs& in, const std::string& file) {
  std::ifstream f(file, std::ios::binary);
  if (!f) throw InputError(file + ": cannot be read");
  const std::size_t nt = in.tasks.size(), nc = in.controllers.size(), nk = in.seeds.size();
  in.heldout.assign(nt, std::vector<std::vector<std::vector<DrawResult>>>(nc, std::vector<std::vector<DrawResult>>(nk)));
  for (std::size_t t = 0; t < nt; ++t)
    for (auto& c : in.heldout[t])
      for (auto& k : c) k.resize(static_cast<std::size_t>(in.tasks[t].heldout));
  std::string line;
  if (!std::getline(f, line)) throw InputError(file + ": empty (no header)");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const auto header = split_csv(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* k : {"task", "split", "draw", "controller", "tuning_seed", "score", "status"})
    if (!col.count(k)) bad(file, k, "column missing from the header");
  std::vector<std::pair<std::size_t, std::size_t>> metric_cols;  // metric index, column
  for (const auto& m : metric_schema())
    if (col.count(m.name)) metric_cols.emplace_back(static_cast<std::size_t>(m.id), col[m.name]);
  std::map<std::string, int> seed_of;
  for (std::size_t k = 0; k < nk; ++k) seed_of[in.seeds[k]] = static_cast<int>(k);
  long lineno = 1;
  while (std::getline(f, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::string where = "line " + std::to_string(lineno) + ": ";
    const auto v = split_csv(line);
    if (v.size() != header.size())
      bad(file, where + "columns", std::to_string(v.size()) + " cells, the header has " + std::to_string(header.size()));
    const bool train = v[col["split"]] == "train";
    if (!train && v[col["split"]] != "heldout")
      bad(file, where + "split", "must be train or heldout (got " + v[col["split"]] + ")");
    if (v[col["status"]] != "ok" && v[col["status"]] != "diverged")
      bad(file, where + "status", "must be ok or diverged (got " + v[col["status"]] + ")");
    if (col.count("draw_seed") &&
        (v[col["draw_seed"]].empty() || v[col["draw_seed"]].size() > 20 ||
         v[col["draw_seed"]].find_first_not_of("0123456789") != std::string::npos))
      bad(file, where + "draw_seed", "must be an integer in [0, 2^64 - 1] (got " + v[col["draw_seed"]] + ")");
    const int t = task_index(in, v[col["task"]]);
    if (t < 0) bad(file, where + "task", v[col["task"]] + " is not a task of design.json");
    const int c = controller_index(in, v[col["controller"]]);
    if (c < 0) bad(file, where + "controller", v[col["controller"]] + " is not a controller of design.json");
    const auto ks = seed_of.find(v[col["tuning_seed"]]);
    if (ks == seed_of.end()) bad(file, where + "tuning_seed", v[col["tuning_seed"]] + " is not among tuning_seeds");
    bool ok = true;
    const double draw = cell_number(v[col["draw"]], ok);
    const TaskInfo& ti = in.tasks[static_cast<std::size_t>(t)];
    const double draws = train ? (ti.train >= 0 ? ti.train : 1e300) : ti.heldout;
    if (!ok || !(draw >= 0) || draw >= draws || draw != std::floor(draw))
      bad(file, where + "draw", std::string("must be an integer in [0, ") + (train ? "train" : "heldout") +
                                    ".draws) (got " + v[col["draw"]] + ")");
    if (train) {  // training rows are not statistics, but a malformed one is still refused
      const double score = cell_number(v[col["score"]], ok);
      if (!ok || !std::isfinite(score)) bad(file, where + "score", "must be a finite number (got " + v[col["score"]] + ")");
      for (const auto& mc : metric_cols) {
        cell_number(v[mc.second], ok);
        if (!ok) bad(file, where + header[mc.second], "must be a number or empty (got " + v[mc.second] + ")");
      }
      continue;
    }
    DrawResult& r = in.heldout[static_cast<std::size_t>(t)][static_cast<std::size_t>(c)]
                              [static_cast<std::size_t>(ks->second)][static_cast<std::size_t>(draw)];
    if (r.present) bad(file, where + "draw", "a second row for this task, controller, tuning seed and draw");
    r.present = true;
    r.score = cell_number(v[col["score"]], ok);
    if (!ok || !std::isfinite(r.score)) bad(file, where + "score", "must be a finite number (got " + v[col["score"]] + ")");
    r.diverged = v[col["status"]] != "ok";
    for (const auto& [m, ci] : metric_cols) {
      r.metrics.v[m] = cell_number(v[ci], ok);
      if (!ok) bad(file, where + header[ci], "must be a number or empty (got " + v[ci] + ")");
    }
    r.metrics.diverged = r.diverged;
  }
  for (std::size_t t = 0; t < nt; ++t)
    for (std::size_t c = 0; c < nc; ++c)
      for (std::size_t k = 0; k < nk; ++k)
        for (std::size_t i = 0; i < in.heldout[t][c][k].size(); ++i)
          if (!in.heldout[t][c][k][i].present)
            bad(file, "heldout", "no row for task " + in.tasks[t].name + ", controller " + in.controllers[c] +
                                     ", tuning_seed " + in.seeds[k] + ", draw " + std::to_string(i));
}

}  // namespace

int controller_index(const Inputs& in, const std::string& name) {
  for (std::size_t i = 0; i < in.controllers.size(); ++i)
    if (in.controllers[i] == name) return static_cast<int>(i);
  return -1;
}

int task_index(const Inputs& in, const std::string& name) {
  for (std::size_t i = 0; i < in.tasks.size(); ++i)
    if (in.tasks[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string task_label(const Inputs& in, int t) { return t < 0 ? "overall" : in.tasks[static_cast<std::size_t>(t)].name; }

const std::vector<DrawResult>& rows(const Inputs& in, int t, int c, int k) {
  return in.heldout[static_cast<std::size_t>(t)][static_cast<std::size_t>(c)][static_cast<std::size_t>(k)];
}

std::vector<double> scores(const Inputs& in, int t, int c, int k) {
  std::vector<double> s;
  if (t >= 0) {
    for (const auto& r : rows(in, t, c, k)) s.push_back(r.score);
    return s;
  }
  double wsum = 0;
  for (const auto& ti : in.tasks) wsum += ti.weight;
  s.assign(static_cast<std::size_t>(in.overall_draws), 0.0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    double acc = 0;
    for (std::size_t tt = 0; tt < in.tasks.size(); ++tt)
      acc += in.tasks[tt].weight * rows(in, static_cast<int>(tt), c, k)[i].score;
    s[i] = acc / wsum;
  }
  return s;
}

std::pair<long, long> divergences(const Inputs& in, int t, int c, int k) {
  long d = 0, n = 0;
  for (std::size_t tt = 0; tt < in.tasks.size(); ++tt) {
    if (t >= 0 && static_cast<int>(tt) != t) continue;
    const auto& rs = rows(in, static_cast<int>(tt), c, k);
    const std::size_t m = t >= 0 ? rs.size() : static_cast<std::size_t>(in.overall_draws);
    for (std::size_t i = 0; i < m; ++i) {
      d += rs[i].diverged ? 1 : 0;
      ++n;
    }
  }
  return {d, n};
}

Inputs read_inputs(const std::string& dir) {
  Inputs in;
  in.dir = dir;
  read_design(in, dir + "/design.json");
  read_tuning(in, dir + "/tuning.json");
  read_per_draw(in, dir + "/per_draw.csv");
  in.overall_draws = in.tasks[0].heldout;
  for (const auto& t : in.tasks) in.overall_draws = std::min(in.overall_draws, t.heldout);
  return in;
}

}  // namespace usv::bench_analysis
