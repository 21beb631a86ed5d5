// The staging bookkeeping shared by the thesis-mission and launch3d NLPs
// (problems/common/staging.hpp): the mass jump a phase's drops make, and the
// propellant the dropped stages carry off, against hand-computed sums.
#include "problems/common/staging.hpp"

#include <gtest/gtest.h>

#include "problems/common/config_reader.hpp"

namespace {
using namespace ascentopt;

TEST(PendingDrop, FixedAndFreeLengthStages) {
  problems::PendingDrop d("optimize");
  // Plan phase 2 drops a stage that burned only in fixed phases (1000 kg
  // left) and one that burned through phase 2 itself, of free length, at
  // 50 kg/s (4000 kg left before phase 2).
  d.add(2, "booster", 1000.0, -1, 80.0);
  d.add(2, "core", 4000.0, 2, 50.0);
  EXPECT_DOUBLE_EQ(d.mass(), 5000.0);
  EXPECT_DOUBLE_EQ(d.per_second(), 50.0);  // the fixed-phase stage's flow does not count
  d.burned_for(10.0);                      // a 10 s vertical rise split off phase 2
  EXPECT_DOUBLE_EQ(d.mass(), 4500.0);
  d.clear();
  EXPECT_DOUBLE_EQ(d.mass(), 0.0);
  EXPECT_DOUBLE_EQ(d.per_second(), 0.0);
}

TEST(PendingDrop, AStageFromAnEarlierFreePhaseIsRefusedByKey) {
  problems::PendingDrop d("launch3d");
  try {
    d.add(3, "upper", 500.0, 1, 20.0);
    FAIL() << "expected UnsupportedMission";
  } catch (const problems::UnsupportedMission& e) {
    EXPECT_EQ(e.key_path(), "vehicle.phases[3].drop");
    EXPECT_NE(std::string(e.what()).find("launch3d: stage 'upper' is dropped after a free-length phase"), std::string::npos)
        << e.what();
  }
}

TEST(Staging, ABurnAfterAFreeLengthPhaseIsRefusedByKey) {
  EXPECT_NO_THROW(problems::refuse_burn_after_free_phase("optimize", 2, "core", -1));
  try {
    problems::refuse_burn_after_free_phase("optimize", 2, "core", 1);
    FAIL() << "expected UnsupportedMission";
  } catch (const problems::UnsupportedMission& e) {
    EXPECT_EQ(e.key_path(), "vehicle.phases[2].burn");
    EXPECT_NE(std::string(e.what()).find("optimize: stage 'core' burns after a free-length phase"), std::string::npos);
  }
}

TEST(StageLedger, DroppedPropellantIsLoadedLessBurned) {
  problems::StageLedger ledger;
  const std::size_t booster = ledger.add_stage(10000.0);
  const std::size_t core = ledger.add_stage(20000.0);
  const std::size_t upper = ledger.add_stage(3000.0, 0);  // booked on slot 0
  const std::size_t kept = ledger.add_stage(5000.0);
  ledger.burn(booster, 0, 100.0);
  ledger.burn(booster, 1, 100.0);
  ledger.burn(core, 1, 40.0);
  ledger.burn(kept, 2, 10.0);
  ledger.drop(booster, 1);
  ledger.drop(core, 1);
  ledger.drop(upper, 2);
  EXPECT_TRUE(ledger.dropped(booster));
  EXPECT_FALSE(ledger.dropped(kept));
  const double durations[] = {30.0, 60.0, 100.0};
  auto duration = [&](std::size_t p) { return durations[p]; };
  auto slot_burned = [](int slot, std::size_t p) { return slot == 0 && p == 2 ? 2500.0 : -1e9; };
  // booster 10000 - 100 (30 + 60), core 20000 - 40 * 60, upper 3000 - 2500;
  // the kept stage's propellant is not dropped.
  EXPECT_DOUBLE_EQ(ledger.dropped_propellant(duration, slot_burned), 1000.0 + 17600.0 + 500.0);
  EXPECT_THROW(ledger.dropped_propellant(duration), std::logic_error);  // a slot stage needs its state
}

}  // namespace
