// The macro benchmark suite (bench/bench_suite.hpp): `ascentopt bench
// --quick` as a smoke test of every case (correctness only, no timing
// assertions: the machine is shared), its JSON, and the isolation of a case
// in its own process.
#include "bench/bench_suite.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <vector>

#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt;
using ascentopt::testing::run;
using ascentopt::testing::source_path;

TEST(BenchSuite, QuickRunPassesEveryCase) {
  const std::string json = ascentopt::testing::scratch_path("bench_quick.json").string();
  std::filesystem::remove(json);
  const auto r = run("bench --quick --configs " + source_path("configs") + " --json " + json);
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_TRUE(j["ok"].get<bool>());
  std::vector<std::string> names;
  for (const auto& c : j["cases"]) {
    names.push_back(c["case"]);
    if (!c["supported"].get<bool>()) {
      // An unsupported case says why instead of crashing the suite.
      EXPECT_FALSE(c["note"].get<std::string>().empty()) << c.dump();
      continue;
    }
    EXPECT_TRUE(c["converged"].get<bool>()) << c.dump();
    EXPECT_TRUE(c["correct"].get<bool>()) << c.dump();
    EXPECT_GT(c["iterations"].get<int>(), 0) << c.dump();
    EXPECT_GT(c["peak_rss_kb"].get<long>(), 0) << c.dump();
    if (c["reference_kind"] == "published") {
      // The published optima within the case's tolerance (docs/bench.md: the
      // published digits).
      EXPECT_LE(std::abs(c["objective"].get<double>() - c["reference"].get<double>()), c["tolerance"].get<double>())
          << c.dump();
    } else {
      // A thesis mission: the optimum at least the hand-tuned flight.
      EXPECT_GE(c["objective"].get<double>(), c["reference"].get<double>() - 0.1) << c.dump();
    }
  }
  const std::vector<std::string> expected = {"Delta III", "Goddard", "orbit raising", "SSTO", "delta2", "apollo11", "rabcc"};
  EXPECT_EQ(names, expected);
}

TEST(BenchSuite, MarkdownTableHasARowPerCaseWithTheTextTablesFigures) {
  bench::BenchReport report;
  bench::BenchRow a;
  a.name = "Goddard";
  a.objective = 1.0128385;
  a.reference = 1.01283;
  a.relative_error = 8.42e-6;
  a.reference_kind = "published";
  a.correct = a.converged = true;
  a.iterations = 82;
  a.nodes = 200;
  a.median_wall_s = 0.55;
  bench::BenchRow b = a;
  b.name = "delta2";
  b.objective = 4173.1;
  b.reference = 3837.81;
  b.relative_error = 0.0874;
  b.reference_kind = "hand-tuned";
  b.correct = false;
  report.rows = {a, b};
  const std::string md = bench::bench_markdown(report);
  EXPECT_EQ(md.substr(0, md.find('\n')),
            "| case | objective | reference | rel.err | iters | interv | median s | cpu s | eval% | peak MB | check |");
  EXPECT_NE(md.find("| Goddard | 1.0128385 | 1.0128300 | +8.42e-06 | 82 | 200 | 0.5500 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| delta2 | 4173.100 | 3837.810 | +8.74 % |"), std::string::npos) << md;
  EXPECT_NE(md.find("| FAIL |"), std::string::npos) << md;
  EXPECT_EQ(std::count(md.begin(), md.end(), '\n'), 4);  // header, rule, two rows
}

TEST(BenchSuite, ACrashingCaseBecomesAnErrorNotACrash) {
  bench::ChildUsage use;
  // SIGKILL: no handler (a sanitizer's included) can turn it into an exit.
  const nlohmann::json j = bench::run_isolated(
      []() -> nlohmann::json {
        std::raise(SIGKILL);
        return {};
      },
      use);
  ASSERT_TRUE(j.contains("error"));
  EXPECT_NE(j["error"].get<std::string>().find("crashed (signal 9)"), std::string::npos) << j.dump();
  const nlohmann::json k = bench::run_isolated([]() -> nlohmann::json { throw std::runtime_error("no"); }, use);
  EXPECT_EQ(k["error"], "no");
  const nlohmann::json ok = bench::run_isolated([]() { return nlohmann::json{{"x", 2}}; }, use);
  EXPECT_EQ(ok["x"], 2);
  EXPECT_GT(use.peak_rss_kb, 0);
}

TEST(BenchSuite, BadArgumentsExitTwo) {
  EXPECT_EQ(run("bench --repeats 0").code, 2);
  EXPECT_EQ(run("bench --nonsense").code, 2);
}

TEST(BenchSuite, AnUnknownCaseIsAUsageErrorListingTheValidOnes) {
  // Running nothing and reporting success would hide a misspelt case.
  const auto r = run("bench --quick --case Godard");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("Godard"), std::string::npos) << r.output;
  for (const bench::BenchCase& c : bench::bench_cases()) EXPECT_NE(r.output.find(c.name), std::string::npos) << c.name;
  EXPECT_EQ(r.output.find("all supported cases passed"), std::string::npos) << r.output;
}

}  // namespace
