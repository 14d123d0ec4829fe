// Named extra diagnostics: a controller names its extra internals, fills
// ControlDiagnostics::extra, and trajectory.csv carries one column per name
// after the fixed columns (whose header stays exactly as documented).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "experiments/run/recorder.hpp"
#include "experiments/run/run.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

// docs/scenario.md, "Trajectory CSV".
const std::string kFixedHeader =
    "t,x,y,psi,u,v,r,x_d,y_d,tau_u,tau_r,tau_du,tau_dv,tau_dr,tau_du_hat,tau_dv_hat,tau_dr_hat,s1,s2,"
    "e_p,ue,ve,alpha_u,alpha_v,tau_u_cmd,tau_r_cmd,b_guarded,x_hat,y_hat,psi_hat,u_hat,v_hat,r_hat";

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  return out;
}

struct Csv {
  std::string header;
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& col) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == col) return rows.at(row).at(i);
    throw std::out_of_range(col);
  }
};

Csv run_csv(const std::vector<std::string>& sets, const std::string& tag) {
  const std::string dir = (fs::temp_directory_path() / ("usvbench_extra_" + tag + "_" + std::to_string(::getpid()))).string();
  fs::remove_all(dir);
  std::vector<std::string> all = sets;
  all.push_back("simulation.t_final=2");
  run_to_dir(test::with(test::paper_scenario("paper_straight"), all), dir);
  std::stringstream in(test::slurp(dir + "/trajectory.csv"));
  Csv c;
  std::getline(in, c.header);
  c.names = split(c.header);
  for (std::string line; std::getline(in, line);) {
    std::vector<double> r;
    for (const auto& f : split(line)) r.push_back(std::stod(f));
    c.rows.push_back(r);
  }
  fs::remove_all(dir);
  return c;
}

// b = m22 alpha_u - m11 u (eq. 41) from the recorded alpha_u and u, Table 1 masses.
void expect_b_column(const Csv& c) {
  for (std::size_t i = 0; i < c.rows.size(); i += 20) {
    const double b = 1.779e5 * c.at(i, "alpha_u") - 1.2e5 * c.at(i, "u");
    EXPECT_NEAR(c.at(i, "b"), b, 1e-9 * (1 + std::fabs(b))) << "row " << i;
  }
}

TEST(ExtraDiagnostics, BinnNtsmRecordsBinnActivitiesAndBAfterTheFixedColumns) {
  const Csv c = run_csv({}, "binn");
  EXPECT_EQ(c.header, kFixedHeader + ",Xu,Xv,b");
  ASSERT_EQ(c.rows.size(), 201u);
  EXPECT_EQ(c.at(0, "Xu"), 0.0);  // binn_init "zero": X(0) = 0
  EXPECT_EQ(c.at(0, "Xv"), 0.0);
  // Xu' = -A1 Xu + (B1 - Xu) alpha_u^+ - (D1 + Xu) alpha_u^- (eq. 29): alpha_u > 0 here, so Xu rises.
  EXPECT_GT(c.at(0, "alpha_u"), 0.0);
  EXPECT_GT(c.at(10, "Xu"), 0.0);
  expect_b_column(c);
}

TEST(ExtraDiagnostics, FilteredModeNamesTheFilterStatesWhichStartAtTheirInput) {
  const Csv c = run_csv({"controller.derivatives=filtered"}, "filtered");
  EXPECT_EQ(c.header, kFixedHeader + ",Fu,Fv,b");
  EXPECT_EQ(c.at(0, "Fu"), c.at(0, "alpha_u"));
}

TEST(ExtraDiagnostics, SmcAndNftsmRecordB) {
  for (const char* type : {"smc", "nftsm"}) {
    const Csv c = run_csv({std::string("controller.type=") + type}, type);
    EXPECT_EQ(c.header, kFixedHeader + ",b") << type;
    expect_b_column(c);
  }
}

TEST(ExtraDiagnostics, TheRecorderRefusesMoreNamesThanTheCapacity) {
  const std::string path = (fs::temp_directory_path() / ("usvbench_extra_cap_" + std::to_string(::getpid()))).string();
  std::vector<std::string> names(ControlDiagnostics::kMaxExtra + 1, "x");
  EXPECT_THROW(CsvRecorder(path, names), std::invalid_argument);
  EXPECT_EQ(CsvRecorder::header(), kFixedHeader);
  fs::remove(path);
}

}  // namespace
}  // namespace usv
