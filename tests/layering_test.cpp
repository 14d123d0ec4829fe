// The folder layering (docs/architecture.md):
//
//   core/kernels < core < {plants, references, disturbances, integrators}
//        < {controllers, observers} < analysis < experiments < benchmarks < cli < python
//   (core/kernels: the hot path's numerical kernels; `usvbench bench` runs the
//   benchmark family through benchmarks/bench_runner.hpp; python/ is the Python
//   module, which calls the command line in-process)
//
// experiments/ is split into rooms, layered the same way among themselves:
//
//   {sim, io, exec} < {run, sweep} < {montecarlo, tune, reproduce} < benchmark
//
// sim is the simulation kernel (scenario, closed loop, run loop): it needs
// nothing of experiments/ and nothing above the plug-in folders and analysis.
// io holds output folders, locks, journals, progress and figures; exec the
// task pool, the task distributors and mpi/ (which counts as exec). Every
// file of experiments/ lives in a room.
//
// A file may include headers from its own folder and from lower levels only;
// folders on the same level may not include each other. tests/ and fuzz/ sit
// above everything (they are not scanned, and no source folder may include
// them). The checker is tested on synthetic include lists first, then run over
// every .hpp/.cpp of the source folders.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// The source folders (and experiments' rooms) and their levels.
const std::map<std::string, int>& levels() {
  static const std::map<std::string, int> l = {
      {"core/kernels", 0},
      {"core", 1},
      {"plants", 10},
      {"references", 10},
      {"disturbances", 10},
      {"integrators", 10},
      {"controllers", 20},
      {"observers", 20},
      {"analysis", 30},
      {"experiments/sim", 40},
      {"experiments/io", 40},
      {"experiments/exec", 40},
      {"experiments/run", 41},
      {"experiments/sweep", 41},
      {"experiments/montecarlo", 42},
      {"experiments/tune", 42},
      {"experiments/reproduce", 42},
      {"experiments/benchmark", 43},
      {"benchmarks", 50},
      {"cli", 60},
      {"python", 70},
  };
  return l;
}

// Above every source folder: may include anything, included by none.
const std::set<std::string>& top_folders() {
  static const std::set<std::string> t = {"tests", "fuzz"};
  return t;
}

// The layering folder of a path relative to the source root
// ("experiments/exec/mpi/x.hpp" -> "experiments/exec", "core/kernels/a.hpp" ->
// "core/kernels", "plants/vessel.hpp" -> "plants"); "experiments" for a file of
// experiments/ outside every room; empty when the first component is unknown.
std::string folder_of(const std::string& rel) {
  const auto slash = rel.find('/');
  if (slash == std::string::npos) return "";
  const std::string first = rel.substr(0, slash);
  if (first == "experiments" || first == "core") {
    const auto next = rel.find('/', slash + 1);
    if (next == std::string::npos) return first;
    const std::string room = rel.substr(0, next);
    return levels().count(room) ? room : first;
  }
  if (levels().count(first) || top_folders().count(first)) return first;
  return "";
}

struct Violation {
  std::string file, include, why;
};

// `includes` are the quoted include paths of `file` (relative to the source root).
// An include whose first component is not a known folder ("bench_build_info.hpp",
// a generated header next to the file) counts as the file's own folder.
std::vector<Violation> check_includes(const std::string& file, const std::vector<std::string>& includes) {
  std::vector<Violation> out;
  const std::string from = folder_of(file);
  if (from == "experiments") {
    out.push_back({file, "", "a file of experiments/ outside every room"});
    return out;
  }
  if (!levels().count(from)) return out;  // not a layered source file
  const int from_level = levels().at(from);
  for (const auto& inc : includes) {
    const std::string to = folder_of(inc);
    if (to.empty() || to == from) continue;
    if (to == "experiments") {
      out.push_back({file, inc, "experiments/ has no files outside its rooms"});
      continue;
    }
    if (top_folders().count(to)) {
      out.push_back({file, inc, from + " includes " + to + " (tests/fuzz are above every source folder)"});
      continue;
    }
    const int to_level = levels().at(to);
    if (to_level > from_level)
      out.push_back({file, inc, from + " (level " + std::to_string(from_level) + ") includes the higher " + to +
                                    " (level " + std::to_string(to_level) + ")"});
    else if (to_level == from_level)
      out.push_back({file, inc, from + " and " + to + " are on the same level " + std::to_string(to_level)});
  }
  return out;
}

// The quoted includes of a C++ source text (angle-bracket includes are system/library headers).
std::vector<std::string> quoted_includes(const std::string& text) {
  static const std::regex re(R"re(^[ \t]*#[ \t]*include[ \t]*"([^"]+)")re");
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, re)) out.push_back(m[1]);
  }
  return out;
}

std::vector<std::string> names(const std::vector<Violation>& v) {
  std::vector<std::string> out;
  for (const auto& x : v) out.push_back(x.file + " -> " + x.include);
  return out;
}

// ---- the checker itself, on synthetic include lists ----

TEST(LayeringRule, LowerAndOwnFolderIncludesAreAllowed) {
  EXPECT_TRUE(check_includes("controllers/smc.cpp", {"controllers/smc.hpp", "plants/vessel.hpp", "core/math.hpp"})
                  .empty());
  EXPECT_TRUE(check_includes("observers/ideal.hpp", {"disturbances/disturbance.hpp"}).empty());
  EXPECT_TRUE(check_includes("core/types.hpp", {"core/kernels/sincos.hpp", "core/kernels/cbrt.hpp"}).empty());
  EXPECT_EQ(check_includes("core/kernels/cbrt.hpp", {"core/math.hpp"}).size(), 1u);  // kernels are below core
  EXPECT_TRUE(check_includes("experiments/run/run.cpp", {"analysis/metrics.hpp", "integrators/rk4.hpp",
                                                     "controllers/controller.hpp", "observers/observer.hpp"})
                  .empty());
  EXPECT_TRUE(check_includes("cli/main.cpp", {"experiments/run/run.hpp", "core/io.hpp"}).empty());
  EXPECT_TRUE(check_includes("benchmarks/bench_runner.cpp", {"bench_build_info.hpp"}).empty());
}

TEST(LayeringRule, MpiCountsAsExec) {
  EXPECT_EQ(folder_of("experiments/exec/mpi/mpi_distributor.hpp"), "experiments/exec");
  EXPECT_TRUE(check_includes("experiments/exec/mpi/mpi_main.cpp", {"experiments/exec/mpi/mpi_distributor.hpp",
                                                                   "experiments/exec/task_distributor.hpp"})
                  .empty());
  EXPECT_TRUE(check_includes("experiments/montecarlo/montecarlo.cpp", {"experiments/exec/mpi/mpi_distributor.hpp"})
                  .empty());
  const auto v = check_includes("analysis/report.cpp", {"experiments/exec/mpi/mpi_distributor.hpp"});
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].include, "experiments/exec/mpi/mpi_distributor.hpp");
}

TEST(LayeringRule, RoomsOfExperimentsFormAChain) {
  // Down the chain is allowed.
  EXPECT_TRUE(check_includes("experiments/benchmark/benchmark.cpp",
                             {"experiments/tune/tune.hpp", "experiments/montecarlo/journal.hpp",
                              "experiments/reproduce/reproduce.hpp", "experiments/sweep/sweep.hpp",
                              "experiments/run/run.hpp", "experiments/sim/scenario.hpp", "experiments/io/progress.hpp",
                              "experiments/exec/task_pool.hpp", "analysis/metrics.hpp"})
                  .empty());
  EXPECT_TRUE(check_includes("experiments/run/run.cpp", {"experiments/sim/simulation.hpp", "experiments/io/output_dir.hpp"})
                  .empty());
  // The kernel needs nothing of experiments/: not io, not exec, not run.
  EXPECT_EQ(check_includes("experiments/sim/simulation.cpp", {"experiments/io/progress.hpp"}).size(), 1u);
  EXPECT_EQ(check_includes("experiments/sim/closed_loop.cpp", {"experiments/exec/task_pool.hpp"}).size(), 1u);
  EXPECT_EQ(check_includes("experiments/sim/scenario.cpp", {"experiments/run/run.hpp"}).size(), 1u);
  // Up the chain, or across one level, is not.
  EXPECT_EQ(check_includes("experiments/sweep/sweep.cpp", {"experiments/run/run.hpp"}).size(), 1u);
  EXPECT_EQ(check_includes("experiments/tune/tune.cpp", {"experiments/montecarlo/montecarlo.hpp"}).size(), 1u);
  EXPECT_EQ(check_includes("experiments/tune/tune.cpp", {"experiments/benchmark/benchmark.hpp"}).size(), 1u);
  EXPECT_EQ(check_includes("experiments/io/figures.cpp", {"experiments/sim/scenario.hpp"}).size(), 1u);
  // Every file lives in a room.
  EXPECT_EQ(folder_of("experiments/loose.cpp"), "experiments");
  EXPECT_EQ(folder_of("experiments/attic/x.cpp"), "experiments");
  EXPECT_EQ(check_includes("experiments/loose.cpp", {}).size(), 1u);
  EXPECT_EQ(check_includes("experiments/run/run.cpp", {"experiments/loose.hpp"}).size(), 1u);
}

TEST(LayeringRule, HigherFolderIncludesAreViolations) {
  const auto v = check_includes("core/params.cpp", {"core/params.hpp", "experiments/sim/scenario.hpp",
                                                    "plants/vessel.hpp", "analysis/metrics.hpp"});
  EXPECT_EQ(names(v), (std::vector<std::string>{"core/params.cpp -> experiments/sim/scenario.hpp",
                                                "core/params.cpp -> plants/vessel.hpp",
                                                "core/params.cpp -> analysis/metrics.hpp"}));
  EXPECT_EQ(check_includes("analysis/metrics.cpp", {"experiments/sim/closed_loop.hpp"}).size(), 1u);
  EXPECT_EQ(check_includes("experiments/run/run.cpp", {"cli/x.hpp"}).size(), 1u);
  EXPECT_EQ(check_includes("plants/vessel.cpp", {"controllers/controller.hpp"}).size(), 1u);
}

TEST(LayeringRule, SameLevelFoldersMayNotIncludeEachOther) {
  EXPECT_EQ(check_includes("controllers/smc.cpp", {"observers/observer.hpp"}).size(), 1u);
  EXPECT_EQ(check_includes("observers/neso.cpp", {"controllers/controller.hpp"}).size(), 1u);
  EXPECT_EQ(check_includes("plants/vessel.hpp", {"disturbances/disturbance.hpp"}).size(), 1u);
  EXPECT_EQ(check_includes("integrators/rk4.cpp", {"references/reference.hpp"}).size(), 1u);
}

TEST(LayeringRule, CliIsAboveBenchmarks) {
  EXPECT_TRUE(check_includes("cli/main.cpp", {"benchmarks/bench_runner.hpp"}).empty());
  EXPECT_EQ(check_includes("benchmarks/bench_runner.cpp", {"cli/main.hpp"}).size(), 1u);
}

TEST(LayeringRule, TestsAndFuzzAreAboveEverything) {
  EXPECT_EQ(check_includes("experiments/run/run.cpp", {"tests/test_util.hpp"}).size(), 1u);
  EXPECT_EQ(check_includes("cli/main.cpp", {"fuzz/entry_points.hpp"}).size(), 1u);
  EXPECT_TRUE(check_includes("tests/x_test.cpp", {"cli/anything.hpp", "fuzz/entry_points.hpp"}).empty());
  EXPECT_TRUE(check_includes("python/module.cpp", {"cli/entry.hpp", "experiments/run/run.hpp"}).empty());
  EXPECT_EQ(check_includes("cli/entry.cpp", {"python/host_signals.hpp"}).size(), 1u);
}

TEST(LayeringRule, QuotedIncludesAreParsed) {
  const std::string text =
      "// #include \"not/this.hpp\" in a comment line is not at the line start\n"
      "#include <vector>\n"
      "#include \"core/math.hpp\"\n"
      "  #  include   \"plants/vessel.hpp\"  // trailing\n"
      "#ifdef X\n#include \"benchmarks/bench_runner.hpp\"\n#endif\n";
  EXPECT_EQ(quoted_includes(text),
            (std::vector<std::string>{"core/math.hpp", "plants/vessel.hpp", "benchmarks/bench_runner.hpp"}));
}

// ---- the tree ----

std::vector<std::string> source_files() {
  const fs::path root(USVBENCH_SOURCE_DIR);
  std::vector<std::string> out;
  std::set<std::string> tops;  // "experiments" once for all its rooms, so loose files are seen too
  for (const auto& [folder, level] : levels()) {
    (void)level;
    tops.insert(folder.substr(0, folder.find('/')));
  }
  for (const auto& folder : tops) {
    if (!fs::is_directory(root / folder)) continue;
    for (const auto& e : fs::recursive_directory_iterator(root / folder)) {
      const auto ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".hpp" && ext != ".cpp")) continue;
      out.push_back(fs::relative(e.path(), root).generic_string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Layering, EverySourceFolderIsScanned) {
  const auto files = source_files();
  std::set<std::string> folders;
  for (const auto& f : files) folders.insert(folder_of(f));
  for (const auto& [folder, level] : levels()) {
    (void)level;
    EXPECT_TRUE(folders.count(folder)) << "no .hpp/.cpp found under " << folder << "/";
  }
  EXPECT_TRUE(std::count(files.begin(), files.end(), "experiments/exec/mpi/mpi_distributor.hpp"));
}

TEST(Layering, NoFileIncludesAHigherOrSameLevelFolder) {
  const fs::path root(USVBENCH_SOURCE_DIR);
  for (const auto& rel : source_files()) {
    std::ifstream in(root / rel, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    for (const auto& v : check_includes(rel, quoted_includes(ss.str())))
      ADD_FAILURE() << v.file << " includes \"" << v.include << "\": " << v.why;
  }
}

}  // namespace
