// Tests for core/gravity.hpp: thesis eq 46, g = g0 (Re/(Re+h))^2, and the
// constant model (Appendix A Gravity_Model, gmodel = 0 / 1). Constants from
// tests/data/thesis_data.yaml (constants_thesis, the thesis's Appendix A).
#include "core/gravity.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <string>

#include "tests/support/test_paths.hpp"
#include "tests/support/test_dual.hpp"

namespace {

using ascentopt::core::GravityModel;
using ascentopt::core::ModelDomainError;

struct Constants {
  double g0, Re;
};

const Constants& constants() {
  static const Constants c = [] {
    const YAML::Node root = YAML::LoadFile(ascentopt::testing::test_data_path("thesis_data.yaml"));
    const YAML::Node n = root["constants_thesis"];
    return Constants{n["g0"].as<double>(), n["R_earth"].as<double>()};
  }();
  return c;
}

double rel_err(double got, double want) { return std::abs(got - want) / std::abs(want); }

using testdual::Dual;

// Defaults are the thesis constants (g0 = 9.81, Re = 6378137; exact doubles).
TEST(Gravity, DefaultsAreThesisConstants) {
  const GravityModel g;
  EXPECT_DOUBLE_EQ(g.g0, constants().g0);
  EXPECT_DOUBLE_EQ(g.earth_radius, constants().Re);
  EXPECT_EQ(g.kind, GravityModel::Kind::inverse_square);
  EXPECT_NO_THROW(g.validate());
}

// eq 46 closed form at several altitudes, rel 1e-15 (one division, two
// multiplications). Spot values: g(0) = g0 exactly; at h = Re, g0/4.
TEST(Gravity, InverseSquareClosedForm) {
  GravityModel g;
  g.validate();
  const double g0 = constants().g0, Re = constants().Re;
  for (double h : {-1000.0, 0.0, 1.0, 11000.0, 105000.0, 189000.0, 400000.0, 3.6e7}) {
    SCOPED_TRACE(h);
    const double want = g0 * std::pow(Re / (Re + h), 2);
    EXPECT_LT(rel_err(g.at(h), want), 1e-15);
  }
  EXPECT_EQ(g.at(0.0), g0);
  EXPECT_LT(rel_err(g.at(Re), g0 / 4.0), 1e-15);
  // At the Saturn V parking orbit (~189 km) gravity is ~5.8 % below g0
  // (rel 1e-3: the quoted digits).
  EXPECT_NEAR(g.at(189000.0) / g0, 0.9430, 1e-3);
}

// Derivative through the template with duals: dg/dh = -2 g0 Re^2/(Re+h)^3
// (rel 1e-14).
TEST(Gravity, DualDerivative) {
  const GravityModel g;
  const double g0 = constants().g0, Re = constants().Re;
  for (double h : {0.0, 50000.0, 300000.0}) {
    const Dual r = g.at(Dual(h, 1.0));
    EXPECT_LT(rel_err(r.v, g.at(h)), 1e-15);
    EXPECT_LT(rel_err(r.d, -2.0 * g0 * Re * Re / std::pow(Re + h, 3)), 1e-14);
  }
  GravityModel c;
  c.kind = GravityModel::Kind::constant;
  const Dual rc = c.at(Dual(1.0e5, 1.0));
  EXPECT_EQ(rc.v, g0);
  EXPECT_EQ(rc.d, 0.0);
}

// Constant model (gmodel = 0): g = g0 at every altitude, exactly.
TEST(Gravity, ConstantModel) {
  GravityModel g;
  g.kind = GravityModel::Kind::constant;
  g.validate();
  for (double h : {-1000.0, 0.0, 105000.0, 1.0e7}) EXPECT_EQ(g.at(h), constants().g0);
  g.g0 = 9.80665;
  EXPECT_EQ(g.at(5000.0), 9.80665);
}

// Domain: down to -1000 m accepted (as the atmosphere), below or NaN throws
// ModelDomainError, for both kinds.
TEST(Gravity, Domain) {
  for (auto kind : {GravityModel::Kind::constant, GravityModel::Kind::inverse_square}) {
    GravityModel g;
    g.kind = kind;
    EXPECT_NO_THROW(g.at(-1000.0));
    EXPECT_THROW(g.at(-1000.5), ModelDomainError);
    EXPECT_THROW(g.at(std::numeric_limits<double>::quiet_NaN()), ModelDomainError);
    EXPECT_THROW(g.at(Dual(-5000.0, 1.0)), ModelDomainError);
  }
}

// validate(): non-positive or non-finite g0 / earth_radius throw
// std::invalid_argument, as does a radius too small for the -1 km floor.
TEST(Gravity, ValidateRejectsBadParameters) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {0.0, -9.81, nan, inf}) {
    GravityModel g;
    g.g0 = bad;
    EXPECT_THROW(g.validate(), std::invalid_argument);
    g = GravityModel{};
    g.earth_radius = bad;
    EXPECT_THROW(g.validate(), std::invalid_argument);
  }
  GravityModel g;
  g.earth_radius = 500.0;
  EXPECT_THROW(g.validate(), std::invalid_argument);
}

}  // namespace
