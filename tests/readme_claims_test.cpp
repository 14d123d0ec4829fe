// The README's claims table against the shipped result files it quotes: C1-C9
// from docs/reproduction/claims.json (a full `usvbench reproduce`), C10 from
// docs/performance/claim_c10.json (a full `usvbench bench`). Every verdict is
// the file's, every number in a row's numbers and robustness cells occurs in
// that claim's own numbers/robustness text, and the shipped files have the
// shape today's code writes (the same claims, in order, with the same texts).
#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/claims.hpp"
#include "benchmarks/bench_claim.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

using test::slurp;
using test::source_path;

using test::trim;

// The cells of the README's claims rows, "| C1 | ... |", keyed by id.
std::map<std::string, std::vector<std::string>> readme_claim_rows() {
  std::map<std::string, std::vector<std::string>> rows;
  std::istringstream in(slurp(source_path("README.md")));
  std::string line;
  static const std::regex row(R"(^\| C[0-9]+ \|.*\|$)");
  while (std::getline(in, line)) {
    if (!std::regex_match(line, row)) continue;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line.substr(1, line.size() - 2));
    while (std::getline(ls, cell, '|')) cells.push_back(trim(cell));
    rows[cells.at(0)] = cells;
  }
  return rows;
}

// The numbers of a text as written ("40.8", "2.75e6", "0.00044", "1151").
std::set<std::string> numbers_in(const std::string& text) {
  static const std::regex num(R"((^|[^0-9A-Za-z_.])([0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?)(?![0-9A-Za-z_]))");
  std::set<std::string> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), num); it != std::sregex_iterator(); ++it)
    out.insert((*it)[2]);
  return out;
}

json shipped_claims() {
  json all = load_json_file(source_path("docs/reproduction/claims.json"));
  const json c10 = load_json_file(source_path("docs/performance/claim_c10.json"));
  EXPECT_EQ(c10.size(), 1u);
  for (const auto& c : c10) all.push_back(c);
  return all;
}

TEST(ReadmeClaims, EveryRowQuotesTheShippedVerdictAndNumbers) {
  const auto rows = readme_claim_rows();
  const json claims = shipped_claims();
  ASSERT_EQ(rows.size(), 10u) << "the README's claims table has C1-C10";
  for (const auto& c : claims) {
    const std::string id = c["id"];
    ASSERT_TRUE(rows.count(id)) << id << " is missing from the README";
    const auto& cells = rows.at(id);
    ASSERT_EQ(cells.size(), 5u) << id << ": | id | claim | verdict | numbers | robust to the integrator? |";
    EXPECT_EQ(cells[2], c["verdict"].get<std::string>()) << id;
    const std::set<std::string> have = numbers_in(c["numbers"].get<std::string>());
    for (const auto& n : numbers_in(cells[3])) EXPECT_TRUE(have.count(n)) << id << ": " << n << " is not in " << c["numbers"];
    const std::string robust = c["robustness"].is_string() ? c["robustness"].get<std::string>() : "";
    if (robust.empty()) {
      EXPECT_TRUE(cells[4] == "—" || cells[4] == "-") << id << ": " << cells[4];
    }
    const std::set<std::string> rhave = numbers_in(robust);
    for (const auto& n : numbers_in(cells[4])) EXPECT_TRUE(rhave.count(n)) << id << ": " << n << " is not in " << robust;
  }
}

TEST(ReadmeClaims, NumberTokensAreWhatTheTextSays) {
  EXPECT_EQ(numbers_in("straight 6.11 m vs 0.00044 m; C4 tau_r 2.75e6 N, dt/2, 1e-8"),
            (std::set<std::string>{"6.11", "0.00044", "2.75e6", "2", "1e-8"}));
  EXPECT_TRUE(numbers_in("binn_ntsm.binn/neso").empty());
}

TEST(ReadmeClaims, ShippedReproductionHasTheShapeOfTodaysClaims) {
  // evaluate_claims on no runs gives today's ids and texts (every verdict "not testable").
  const std::vector<ClaimResult> today = evaluate_claims({});
  const json shipped = load_json_file(source_path("docs/reproduction/claims.json"));
  ASSERT_EQ(shipped.size(), today.size());
  for (std::size_t i = 0; i < today.size(); ++i) {
    EXPECT_EQ(shipped[i]["id"], today[i].id);
    EXPECT_EQ(shipped[i]["claim"], today[i].claim) << today[i].id;
    EXPECT_EQ(shipped[i]["measurement"], today[i].measurement) << today[i].id;
  }
}

TEST(ReadmeClaims, ShippedC10VerdictFollowsItsInstructionCounts) {
  const json c = load_json_file(source_path("docs/performance/claim_c10.json")).at(0);
  EXPECT_EQ(c["id"], "C10");
  const std::string numbers = c["numbers"];
  std::smatch m;
  static const std::regex counts(R"(instructions per derivative: binn_ntsm\.binn/neso ([0-9.]+), ntsm\.exact/neso ([0-9.]+),)");
  ASSERT_TRUE(std::regex_search(numbers, m, counts)) << "the shipped C10 has instruction counts: " << numbers;
  EXPECT_EQ(c["verdict"], binn_cost_verdict(std::stod(m[1]), std::stod(m[2])));
}

}  // namespace
}  // namespace usv
