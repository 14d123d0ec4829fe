// usvbench --plugin and check-plugin end to end (cli/plugins.cpp, docs/extending.md):
// the example controller of examples/out_of_tree_controller (los_pid) loaded
// into the executable's own registry, listed with its origin, run by simulate
// and tracking the paper's straight path; each way a plug-in can be refused
// (exit 2, the path and the reason, nothing written); usvbench-mpi loading it
// on every rank, and a rank that cannot.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "cli_fixture.hpp"

namespace usv::clitest {
namespace {

std::string plugin(const std::string& name) { return std::string(test::plugin_dir()) + "/lib" + name + ".so"; }

class PluginCli : public CliTest {
 protected:
  // Bad input from --plugin PATH: exit 2, "plug-in PATH: " and `reason` in stderr, no output folder.
  void expect_refused(const std::string& path, const std::string& reason) {
    const fs::path out = root_ / "refused";
    const CliResult r = run({"--plugin", path, "simulate", paper("paper_straight"), "--set", kFast, "--out", out.string()});
    EXPECT_EQ(r.exit_code, 2) << path << "\n" << r.err;
    EXPECT_NE(r.err.find("usvbench: error: plug-in " + path + ": "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(reason), std::string::npos) << "expected \"" << reason << "\" in: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << path;
  }
};

TEST_F(PluginCli, ThePluginsControllerIsListedWithWhereItCameFrom) {
  const CliResult r = run({"--plugin", plugin("los_pid_plugin"), "list"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("los_pid"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[from plug-in " + plugin("los_pid_plugin") + "]"), std::string::npos) << r.out;
  // Without --plugin the type does not exist, and the error lists the known ones.
  const CliResult no = run({"simulate", paper("paper_straight"), "--set", "controller.type=los_pid", "--out",
                            (root_ / "no").string()});
  EXPECT_EQ(no.exit_code, 2);
  EXPECT_NE(no.err.find("unknown controller \"los_pid\""), std::string::npos) << no.err;
}

// The plug-in links no copy of the library: it defines no registry and no
// library function of its own (they would be a second, silently separate
// registry); its types reach the executable's registry (the list above).
TEST_F(PluginCli, ThePluginHoldsNoCopyOfTheLibrary) {
  const std::string syms = (root_ / "syms.txt").string();
  ASSERT_EQ(std::system(("nm -DC --defined-only " + test::quote(plugin("los_pid_plugin")) + " >" + syms).c_str()), 0);
  const std::string defined = read_text(syms);
  EXPECT_NE(defined.find("usvbench_plugin_register"), std::string::npos) << defined;
  for (const char* s : {"controller_registry", "register_controller", "usv::require_positive",
                        "usv::ParamReader::ParamReader", "usv::ParamReader::finish"})
    EXPECT_EQ(defined.find(s), std::string::npos) << s << " is defined in the plug-in";
  // ... but it uses them: undefined in it, resolved to the executable's when loaded.
  const std::string undef = (root_ / "undef.txt").string();
  ASSERT_EQ(std::system(("nm -DC --undefined-only " + test::quote(plugin("los_pid_plugin")) + " >" + undef).c_str()), 0);
  EXPECT_NE(read_text(undef).find("usv::ParamReader::finish"), std::string::npos);
}

// los_pid tracks the paper's straight path x_d = 10 t, y_d = t from (-50, 20).
// Ground: the cross-track error is the distance to the line through the origin
// along (10, 1), e = (-x + 10 y) / sqrt(101), computed here from x, y. The
// linearised LOS loop (Fossen ch. 12) with lookahead Delta at speed U holds
// e within Delta (v_max / U + e_psi_max): v_max = tau_dv_max / d22 (the sway drift
// the disturbance 1e2 sin(0.1 t) N drives), e_psi_max = tau_dr_max / (m33 kp_psi)
// (the heading error 1e4 (sin 0.5t + cos 0.3t) N m leaves, |.| <= 2e4). Required:
// |e| below ten times that over 75-100 s, after the transient (rate U / Delta
// = 0.25 1/s from e(0) = 24.9 m), and the diagnostic channel e_ct equal to it.
// Defaults: Delta = 40 m, kp_psi = 1 1/s^2 (examples/out_of_tree_controller/los_pid.hpp).
TEST_F(PluginCli, LosPidTracksThePaperStraightPath) {
  const fs::path out = root_ / "los";
  const CliResult r = run({"--plugin", plugin("los_pid_plugin"), "simulate", paper("paper_straight"), "--set",
                           "controller.type=los_pid", "--set", "observer.type=none", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream csv(out / "trajectory.csv");
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> cols;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) cols.push_back(line);
  auto col = [&](const std::string& n) { return std::find(cols.begin(), cols.end(), n) - cols.begin(); };
  const auto it = col("t"), ix = col("x"), iy = col("y"), ie = col("e_ct");
  ASSERT_LT(static_cast<std::size_t>(ie), cols.size()) << "no e_ct column";
  // Its own channels (los_pid.hpp) after the harness columns, none of the virtual law's.
  ASSERT_GE(cols.size(), 5u);
  EXPECT_EQ(std::vector<std::string>(cols.end() - 5, cols.end()),
            (std::vector<std::string>{"u_d", "e_u", "e_ct", "psi_d", "e_psi"}));
  for (const char* n : {"s1", "s2", "ue", "ve", "alpha_u", "alpha_v", "b_guarded"})
    EXPECT_EQ(static_cast<std::size_t>(col(n)), cols.size()) << n << " is a column of los_pid's trajectory";
  const double delta = 40.0, U = std::sqrt(101.0), v_max = 1e2 / 1.47e5, epsi_max = 2e4 / (6.36e7 * 1.0);
  const double bound = 10 * delta * (v_max / U + epsi_max);
  double worst = 0, e0 = 0;
  int n = 0;
  for (std::string row; std::getline(csv, row);) {
    std::vector<double> v;
    for (std::stringstream ss(row); std::getline(ss, line, ',');) v.push_back(std::stod(line));
    const double e = (-v[ix] + 10 * v[iy]) / std::sqrt(101.0);
    if (n++ == 0) e0 = e;
    EXPECT_NEAR(v[ie], e, 1e-6 * (1 + std::fabs(e))) << "t = " << v[it];
    if (v[it] >= 75) worst = std::max(worst, std::fabs(e));
  }
  EXPECT_NEAR(e0, (50 + 200) / std::sqrt(101.0), 1e-9);
  EXPECT_LT(worst, bound) << "max |e| over 75-100 s; bound " << bound;
  std::printf("los_pid: max |cross-track error| over 75-100 s = %.3g m (bound %.3g m)\n", worst, bound);
}

TEST_F(PluginCli, CheckPluginRunsTheConformanceChecksOnTheExample) {
  const CliResult r = run({"check-plugin", plugin("los_pid_plugin")});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("6 of 6 checks passed"), std::string::npos) << r.out;
  const CliResult bad = run({"check-plugin", plugin("test_plugin_2")});
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
}

TEST_F(PluginCli, EachRefusalIsExit2NamingThePluginAndTheReason) {
  expect_refused(plugin("test_plugin_2"), "was built against plug-in API version 1, this usvbench has version 2");
  expect_refused(plugin("test_plugin_3"), "has no symbol usvbench_plugin_register");
  expect_refused(plugin("test_plugin_4"), "has no symbol usvbench_plugin_api_version");
  expect_refused(plugin("test_plugin_5"), "duplicate controller type \"binn_ntsm\" (already registered by built-in)");
  expect_refused(plugin("test_plugin_6"), "undefined symbol: usvbench_no_such_function_anywhere");
  expect_refused(plugin("test_plugin_8"), "the controller type name \"python\" is reserved");
  expect_refused((root_ / "missing.so").string(), "cannot be read (No such file or directory)");
  expect_refused(root_.string(), "is not a regular file");
  write_text(root_ / "text.so", "not a shared object\n");
  expect_refused((root_ / "text.so").string(), "is not a shared object (no ELF header)");
}

TEST_F(PluginCli, RepeatedPluginsLoadInOrderAndTheSameTypeTwiceIsADuplicate) {
  const CliResult two = run({"--plugin", plugin("los_pid_plugin"), "--plugin", plugin("test_plugin_1"), "list"});
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_NE(two.out.find("los_pid"), std::string::npos);
  EXPECT_NE(two.out.find("test_pd"), std::string::npos);
  const fs::path out = root_ / "twice";
  const CliResult r = run({"--plugin", plugin("los_pid_plugin"), "--plugin", plugin("los_pid_plugin"), "simulate",
                           paper("paper_straight"), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("duplicate controller type \"los_pid\" (already registered by plug-in " + plugin("los_pid_plugin")),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
}

#ifdef USVBENCH_HAVE_MPI
// A two-run sweep of the controller `type` from paper_straight, 2 s.
std::string los_sweep(const fs::path& dir, const std::string& type = "los_pid") {
  json s = load_json_file(test::source_path("sweeps/paper_straight_mc.json"));
  json base = load_json_file(test::source_path("scenarios/paper_straight.json"));
  base["simulation"]["t_final"] = 2.0;
  s["base"] = base;
  s["runs"] = 2;
  s["configurations"] = json::array({json{{"name", "los"}, {"controller", {{"type", type}}}}});
  const fs::path p = dir / "los_sweep.json";
  write_text(p, s.dump(2));
  return p.string();
}

std::string mpi_launcher(int n) {
  return "timeout 300 " + test::quote(USVBENCH_MPIRUN) + " --allow-run-as-root --oversubscribe -n " + std::to_string(n);
}

TEST_F(PluginCli, EveryMpiRankLoadsThePluginAndTheResultIsThatOfOneProcess) {
  const std::string sweep = los_sweep(root_);
  const fs::path one = root_ / "one", two = root_ / "two";
  const CliResult a = run({"--plugin", plugin("los_pid_plugin"), "montecarlo", sweep, "--out", one.string(), "--no-figures"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const CliResult b = run_cli({"--plugin", plugin("los_pid_plugin"), "montecarlo", sweep, "--out", two.string(),
                               "--no-figures", "--threads", "1"},
                              "", mpi_launcher(2), USVBENCH_MPI_BINARY);
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(read_text(one / "runs.csv"), read_text(two / "runs.csv"));
}

TEST_F(PluginCli, AnMpiRankThatCannotLoadThePluginIsExit2OnEveryRankWithoutHanging) {
  const std::string sweep = los_sweep(root_, "test_pd");
  const fs::path out = root_ / "rank1";
  // test_plugin_7 refuses on rank 1 only; rank 0 loads it.
  const CliResult r = run_cli({"--plugin", plugin("test_plugin_7"), "montecarlo", sweep, "--out", out.string(),
                               "--no-figures", "--threads", "1"},
                              "", mpi_launcher(2), USVBENCH_MPI_BINARY);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;  // timeout's 124 would be a hang
  EXPECT_NE(r.err.find("its registration function returned 7"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "runs.csv"));
}

// A command that runs on rank 0 only (list, simulate) is refused too: every rank
// loads the plug-ins first, and one that cannot makes every rank exit 2.
TEST_F(PluginCli, AnMpiRankThatCannotLoadThePluginIsExit2ForRankZeroCommandsToo) {
  const CliResult r = run_cli({"--plugin", plugin("test_plugin_7"), "list"}, "", mpi_launcher(2), USVBENCH_MPI_BINARY);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("rank 1: plug-in " + plugin("test_plugin_7") + ": its registration function returned 7"),
            std::string::npos)
      << r.err;
  const fs::path out = root_ / "sim1";
  const CliResult s = run_cli({"--plugin", plugin("test_plugin_7"), "simulate", paper("paper_straight"), "--set", kFast,
                               "--out", out.string()},
                              "", mpi_launcher(2), USVBENCH_MPI_BINARY);
  EXPECT_EQ(s.exit_code, 2) << s.err;
  EXPECT_FALSE(fs::exists(out));
  // Loaded on every rank: list shows it once, from rank 0.
  const CliResult ok = run_cli({"--plugin", plugin("test_plugin_1"), "list"}, "", mpi_launcher(2), USVBENCH_MPI_BINARY);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("test_pd"), std::string::npos) << ok.out;
}
#endif

}  // namespace
}  // namespace usv::clitest
