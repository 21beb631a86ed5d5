// docs/tutorial.md quotes what the commands print on
// configs/smallsat_tutorial.yaml; this test re-runs them so the page stays
// true (a change of physics or solver that moves a quoted figure fails here,
// and the tutorial is updated with it).
#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt::testing;

const std::string kConfig = source_path("configs/smallsat_tutorial.yaml");

void expect_quoted(const std::string& output, const std::string& line) {
  EXPECT_NE(output.find(line), std::string::npos) << "docs/tutorial.md quotes: " << line << "\noutput:\n" << output;
}

TEST(Tutorial, TheQuotedSimulationFigures) {
  const CommandResult r = run("simulate " + kConfig);
  ASSERT_EQ(r.code, 0) << r.output;
  expect_quoted(r.output, "reached the 200000 m circular orbit: final mass 388.6 kg (payload 300.0 kg, margin +58.6 kg)");
  expect_quoted(r.output, "lambda: P 0.9082 (KE 0.3332, PE 0.0608, LOSS 0.5142)");
  expect_quoted(r.output, "circularisation dV 417.3 m/s");
  expect_quoted(r.output, "max q 157488 Pa, max axial acceleration 9.29 g");
  expect_quoted(r.output, "ideal 10613.9 = achieved 7787.9 + gravity 989.8 + drag 854.3 + steering 981.9 m/s");
}

TEST(Tutorial, TheQuotedOptimumAndComparison) {
  const CommandResult o = run("optimize " + kConfig);
  ASSERT_EQ(o.code, 0) << o.output;
  expect_quoted(o.output, "final mass in orbit: optimal 450.00 kg, hand-tuned 388.60 kg (+61.40 kg)");
  expect_quoted(o.output, "solver: success after 12 iterations, 3 mesh iterations");
  const CommandResult c = run("compare " + kConfig);
  ASSERT_EQ(c.code, 0) << c.output;
  expect_quoted(c.output, "tune: sbplx (xtol_reached), 187 evaluations");
  expect_quoted(c.output, "76 of 187 trials failed");
  expect_quoted(c.output, "final mass in orbit (kg)                        388.60          420.81          450.00");
  expect_quoted(c.output, "  lambda_P,LOSS                                 0.5142          0.5202          0.3876");
  expect_quoted(c.output, "delta-v loss: drag (m/s)                         854.3           896.8            91.5");
  expect_quoted(c.output, "delta-v loss: steering (m/s)                     981.9           707.1           284.6");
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
