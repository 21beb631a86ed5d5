// docs/tutorial.md quotes what the commands print on
// configs/smallsat_tutorial.yaml; this test re-runs them so the page stays
// true (a change of physics or solver that moves a quoted figure fails here,
// and the tutorial is updated with it).
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt::testing;

const std::string kConfig = source_path("configs/smallsat_tutorial.yaml");

void expect_quoted(const std::string& output, const std::string& line) {
  EXPECT_NE(output.find(line), std::string::npos) << "docs/tutorial.md quotes: " << line << "\noutput:\n" << output;
}

// Each command of the tutorial and the lines the page quotes from it.
struct Quoted {
  const char* command;
  std::vector<std::string> lines;
};

TEST(Tutorial, TheQuotedFigures) {
  const std::vector<Quoted> steps{
      {"simulate",
       {"reached the 200000 m circular orbit: final mass 388.6 kg (payload 300.0 kg, margin +58.6 kg)",
        "lambda: P 0.9082 (KE 0.3332, PE 0.0608, LOSS 0.5142)", "circularisation dV 417.3 m/s",
        "max q 157488 Pa, max axial acceleration 9.29 g",
        "ideal 10613.9 = achieved 7787.9 + gravity 989.8 + drag 854.3 + steering 981.9 m/s",
        "payload capability of this guidance: 528.5 kg (margin +228.5 kg"}},
      {"optimize",
       {"mass in orbit: optimal 1133.31 kg, hand-tuned 388.60 kg (+744.71 kg)", "kept into orbit: second",
        "solver: success after 9 iterations, 3 mesh iterations"}},
      {"compare",
       {"tune: sbplx (xtol_reached), 187 evaluations", "76 of 187 trials failed",
        "mass in orbit (kg)                              388.60          420.81         1133.31",
        "payload capability (kg)                         528.51          300.00          682.77",
        "  margin over the payload (kg)                  228.51            0.00          382.77",
        "  lambda_P,LOSS                                 0.5142          0.5202          0.3876",
        "delta-v loss: drag (m/s)                         854.3           896.8            91.5",
        "delta-v loss: steering (m/s)                     981.9           707.1           284.7"}}};
  for (const Quoted& step : steps) {
    const CommandResult r = run(std::string(step.command) + " " + kConfig);
    ASSERT_EQ(r.code, 0) << step.command << "\n" << r.output;
    for (const std::string& line : step.lines) expect_quoted(r.output, line);
  }
}

TEST(Tutorial, TheMistakeItSuggestsIsReportedWithItsKeyPath) {
  std::string text = read_text(kConfig);
  const auto at = text.find("isp_s: 300,");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 11, "isp_s: fast,");
  const std::string broken = scratch_path("smallsat_broken.yaml").string();
  std::ofstream(broken) << text;
  const CommandResult r = run("simulate " + broken);
  EXPECT_EQ(r.code, 2) << r.output;
  expect_quoted(r.output, "vehicle.stages[0].engine.isp_s");
}

}  // namespace
