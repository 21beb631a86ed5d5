// Tests for core/failures.hpp: every failure reason of the thesis's STOP
// branches (Appendix A) has its own message and, except "none", advice.
#include "core/failures.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace {

using ascentopt::core::FailureReason;

constexpr FailureReason kAll[] = {
    FailureReason::none,
    FailureReason::below_90_percent_of_max_altitude,
    FailureReason::out_of_fuel,
    FailureReason::wing_angle_too_large,
    FailureReason::below_burnout_altitude,
    FailureReason::below_phase_min_altitude,
    FailureReason::ground_impact,
    FailureReason::apex_below_orbit,
    FailureReason::circularisation_propellant,
    FailureReason::burner_overheated,
    FailureReason::time_limit,
    FailureReason::model_domain,
};

TEST(FailureReason, EachHasItsOwnMessage) {
  std::set<std::string> seen;
  for (FailureReason r : kAll) {
    const std::string s = ascentopt::core::to_string(r);
    EXPECT_FALSE(s.empty());
    EXPECT_NE(s, "unknown");
    EXPECT_TRUE(seen.insert(s).second) << s;
  }
  EXPECT_EQ(ascentopt::core::to_string(FailureReason::none), "none");
}

TEST(FailureReason, EveryFailureComesWithAdvice) {
  for (FailureReason r : kAll) {
    const std::string advice = ascentopt::core::failure_advice(r);
    if (r == FailureReason::none) {
      EXPECT_TRUE(advice.empty());
    } else {
      EXPECT_FALSE(advice.empty()) << ascentopt::core::to_string(r);
    }
  }
}

// The thesis's own words (Appendix A) where it gives them.
TEST(FailureReason, TheThesisAdviceIsKept) {
  using ascentopt::core::failure_advice;
  EXPECT_NE(failure_advice(FailureReason::wing_angle_too_large).find("increasing the area of the wing"),
            std::string::npos);
  EXPECT_NE(failure_advice(FailureReason::below_90_percent_of_max_altitude).find("launch angle may be too small"),
            std::string::npos);
  EXPECT_EQ(failure_advice(FailureReason::below_burnout_altitude), failure_advice(FailureReason::apex_below_orbit));
}

}  // namespace
