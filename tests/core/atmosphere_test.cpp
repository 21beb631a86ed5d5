// Tests for core/atmosphere.hpp: the thesis atmosphere models (Winter 2008,
// section 4.2.2 eqs 47-52, Appendix A Atmospheric_Model), reference
// constants from tests/data/thesis_data.yaml (Appendix A, section 4.2.2).
#include "core/atmosphere.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "tests/support/test_paths.hpp"
#include "tests/support/test_dual.hpp"

namespace {

using ascentopt::core::AtmosphereKind;
using ascentopt::core::AtmosphereLayer;
using ascentopt::core::AtmosphereModel;
using ascentopt::core::AtmosphereState;
using ascentopt::core::ModelDomainError;
using ascentopt::core::thesis_seven_region_layers;

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// Reference data and an independent evaluation of eqs 47-52 from it.
struct RefLayer {
  double h1, h2, a, T1, p1, rho1;
  bool isothermal;
};

struct RefData {
  std::vector<RefLayer> layers;
  double g0, R, top, exp_T, p_sl;
};

const RefData& ref() {
  static const RefData data = [] {
    const YAML::Node root = YAML::LoadFile(ascentopt::testing::test_data_path("thesis_data.yaml"));
    RefData d;
    for (const auto& n : root["atmosphere_7_region"]) {
      RefLayer L{};
      L.h1 = n["h1"].as<double>();
      L.h2 = n["h2"].as<double>();
      L.isothermal = n["kind"].as<std::string>() == "isothermal";
      L.a = L.isothermal ? 0.0 : n["a"].as<double>();
      L.T1 = n["T1"].as<double>();
      L.p1 = n["p1"].as<double>();
      L.rho1 = n["rho1"].as<double>();
      d.layers.push_back(L);
    }
    const YAML::Node c = root["constants_thesis"];
    d.g0 = c["g0"].as<double>();
    d.R = c["R_gas"].as<double>();
    d.top = c["atmosphere_top"].as<double>();
    d.p_sl = c["p_sl"].as<double>();
    d.exp_T = root["atmosphere_exponential"]["T"].as<double>();
    return d;
  }();
  return data;
}

// eqs 47-49 (isothermal) and 50-52 (gradient), written out independently.
AtmosphereState<double> ref_layer_eval(const RefLayer& L, double h) {
  const double g0 = ref().g0, R = ref().R;
  if (L.isothermal) {
    const double f = std::exp(-g0 / (R * L.T1) * (h - L.h1));
    return {L.T1, L.p1 * f, L.rho1 * f};
  }
  const double T = L.T1 + L.a * (h - L.h1);
  const double n = -g0 / (L.a * R);
  return {T, L.p1 * std::pow(T / L.T1, n), L.rho1 * std::pow(T / L.T1, n - 1.0)};
}

double rel_err(double got, double want) { return std::abs(got - want) / std::abs(want); }

AtmosphereModel exact_model() {
  AtmosphereModel m;
  m.validate();
  return m;
}

AtmosphereModel smooth_model() {
  AtmosphereModel m;
  m.smooth = true;
  m.validate();
  return m;
}

double log_rho(const AtmosphereModel& m, double h) { return std::log(m.at(h).density); }

// One-sided finite differences of f at x with step d.
template <class F>
double left_diff(F f, double x, double d) { return (f(x) - f(x - d)) / d; }
template <class F>
double right_diff(F f, double x, double d) { return (f(x + d) - f(x)) / d; }

using testdual::Dual;

// Interior boundaries of the 7-region model (layer tops except the last).
std::vector<double> interior_boundaries() {
  std::vector<double> b;
  for (std::size_t i = 0; i + 1 < ref().layers.size(); ++i) b.push_back(ref().layers[i].h2);
  return b;
}

// ---------------------------------------------------------------------------
// The coded table equals thesis_data.yaml atmosphere_7_region (same decimal
// literals, so equal doubles; EXPECT_DOUBLE_EQ allows 4 ulp for the parser).
TEST(Atmosphere, LayerTableIsTheThesisTable) {
  const auto& layers = thesis_seven_region_layers();
  ASSERT_EQ(layers.size(), ref().layers.size());
  for (std::size_t i = 0; i < layers.size(); ++i) {
    SCOPED_TRACE(i + 1);
    const RefLayer& r = ref().layers[i];
    EXPECT_DOUBLE_EQ(layers[i].base_altitude, r.h1);
    EXPECT_DOUBLE_EQ(layers[i].top_altitude, r.h2);
    EXPECT_DOUBLE_EQ(layers[i].lapse_rate, r.a);
    EXPECT_DOUBLE_EQ(layers[i].base_temperature, r.T1);
    EXPECT_DOUBLE_EQ(layers[i].base_pressure, r.p1);
    EXPECT_DOUBLE_EQ(layers[i].base_density, r.rho1);
  }
  const AtmosphereModel m;
  EXPECT_DOUBLE_EQ(m.g0, ref().g0);
  EXPECT_DOUBLE_EQ(m.gas_constant, ref().R);
  EXPECT_DOUBLE_EQ(m.top_altitude, ref().top);
}

// eqs 47-52 at each layer base: the exact model returns the tabulated base
// T1, p1, rho1 (rel 1e-12: the same numbers up to rounding). By the code's
// convention (h <= h2 belongs to the lower layer) a layer's own formula
// starts just above h1, so layers 2-7 are probed at nextafter(h1, +inf); the
// 1-ulp offset (< 2e-11 m) changes p, rho by < 1e-14 relative.
TEST(Atmosphere, ExactReturnsTabulatedBaseValues) {
  const AtmosphereModel m = exact_model();
  for (std::size_t i = 0; i < ref().layers.size(); ++i) {
    SCOPED_TRACE(i + 1);
    const RefLayer& r = ref().layers[i];
    const double h = (i == 0) ? r.h1 : std::nextafter(r.h1, kInf);
    const auto s = m.at(h);
    EXPECT_LT(rel_err(s.temperature, r.T1), 1e-12);
    EXPECT_LT(rel_err(s.pressure, r.p1), 1e-12);
    EXPECT_LT(rel_err(s.density, r.rho1), 1e-12);
  }
}

// eqs 47-52 inside each layer: the exact model equals an independent
// evaluation from the YAML data (rel 1e-13: same formulas, a few roundings).
TEST(Atmosphere, ExactMatchesClosedFormInsideLayers) {
  const AtmosphereModel m = exact_model();
  for (const RefLayer& r : ref().layers) {
    for (double f : {0.1, 0.25, 0.5, 0.75, 0.999}) {
      const double h = r.h1 + f * (r.h2 - r.h1);
      SCOPED_TRACE(h);
      const auto want = ref_layer_eval(r, h);
      const auto got = m.at(h);
      EXPECT_LT(rel_err(got.temperature, want.temperature), 1e-13);
      EXPECT_LT(rel_err(got.pressure, want.pressure), 1e-13);
      EXPECT_LT(rel_err(got.density, want.density), 1e-13);
    }
  }
}

// Boundary convention of Atmospheric_Model: "If(alt <= 11000)" etc., so at
// exactly h2 the lower layer's formula applies (rel 1e-13 to eqs 47-52).
TEST(Atmosphere, ExactBoundaryBelongsToLowerLayer) {
  const AtmosphereModel m = exact_model();
  for (std::size_t i = 0; i < ref().layers.size(); ++i) {
    const RefLayer& r = ref().layers[i];
    SCOPED_TRACE(r.h2);
    const auto want = ref_layer_eval(r, r.h2);
    const auto got = m.at(r.h2);
    EXPECT_LT(rel_err(got.pressure, want.pressure), 1e-13);
    EXPECT_LT(rel_err(got.density, want.density), 1e-13);
  }
}

// The tabulated base values are not exactly continuous with the layer below.
// Measured jumps (upper/lower - 1) at each interior boundary, from eqs 47-52
// evaluated independently (rel 1e-9 on the ratio; the magnitudes quoted in
// the comments are the measurement). Temperature is continuous (abs 1e-9 K:
// T1 + a (h2 - h1) reproduces the next T1 up to rounding).
//   h (km)   p jump        rho jump
//   11     +3.733e-3     +3.166e-3
//   25     +1.358e-2     +1.418e-2
//   47     +2.819e-2     +3.197e-2
//   53     +1.161e-2     +7.891e-3
//   79     -2.682e-4     -8.807e-7
//   90     +2.726e-4     +7.894e-7
// So density jumps UP at 11, 25, 47, 53 and 90 km: the exact model is not
// monotone across those boundaries.
TEST(Atmosphere, ExactBoundaryJumpsAreTheTabulatedOnes) {
  const AtmosphereModel m = exact_model();
  const double expected_rho_jump_sign[] = {+1, +1, +1, +1, -1, +1};
  const double approx_rho_jump[] = {3.166e-3, 1.418e-2, 3.197e-2, 7.891e-3, -8.807e-7, 7.894e-7};
  for (std::size_t i = 0; i + 1 < ref().layers.size(); ++i) {
    const double hb = ref().layers[i].h2;
    SCOPED_TRACE(hb);
    const auto below = m.at(hb);
    const auto above = m.at(std::nextafter(hb, kInf));
    const auto want_below = ref_layer_eval(ref().layers[i], hb);
    const auto want_above = ref_layer_eval(ref().layers[i + 1], hb);
    EXPECT_NEAR(above.temperature, below.temperature, 1e-9);
    const double p_jump = above.pressure / below.pressure - 1.0;
    const double rho_jump = above.density / below.density - 1.0;
    EXPECT_NEAR(p_jump, want_above.pressure / want_below.pressure - 1.0, 1e-9);
    EXPECT_NEAR(rho_jump, want_above.density / want_below.density - 1.0, 1e-9);
    EXPECT_EQ(rho_jump > 0 ? 1.0 : -1.0, expected_rho_jump_sign[i]);
    // The quoted measurements, to their 4 significant digits.
    EXPECT_NEAR(rho_jump, approx_rho_jump[i], 1e-3 * std::abs(approx_rho_jump[i]));
  }
}

// Exact density on a 10 m grid from 0 to 105 km, plus the first double above
// each interior boundary (nextafter(hb, +inf)), so that every tabulated jump
// is seen (the 90 km one, +7.9e-7, is smaller than the decrease over any
// step longer than ~3 mm). Strictly decreasing inside every layer (each of
// eqs 49/52 is); the only increases are exactly the upward tabulated jumps
// at 11, 25, 47, 53 and 90 km (strict inequalities, no tolerance).
TEST(Atmosphere, ExactDensityDecreasesExceptAtTabulatedJumps) {
  const AtmosphereModel m = exact_model();
  std::vector<double> hs;
  for (int k = 0; k <= 10500; ++k) {
    const double h = 10.0 * k;
    hs.push_back(h);
    for (double hb : interior_boundaries()) {
      if (h == hb) hs.push_back(std::nextafter(hb, kInf));
    }
  }
  std::vector<double> increases_at;
  for (std::size_t k = 1; k < hs.size(); ++k) {
    if (!(m.at(hs[k]).density < m.at(hs[k - 1]).density)) increases_at.push_back(hs[k - 1]);
  }
  const std::vector<double> expected{11000.0, 25000.0, 47000.0, 53000.0, 90000.0};
  EXPECT_EQ(increases_at, expected);
}

// Smooth variant: density (and pressure) strictly decreasing on a 1 m grid
// from 0 to 105 km (strict inequalities, no tolerance), ending at zero.
// The upward tabulated jumps are spread over 2*band = 1000 m, where their
// log-slope (<= 1.5 * 0.0315 / 1000 per m) is smaller than the physical one
// (>= 1.2e-4 per m), so monotonicity survives the blends.
TEST(Atmosphere, SmoothDensityStrictlyDecreasing) {
  const AtmosphereModel m = smooth_model();
  auto prev = m.at(0.0);
  for (int k = 1; k <= 105000; ++k) {
    const auto s = m.at(static_cast<double>(k));
    ASSERT_LT(s.density, prev.density) << "h = " << k;
    ASSERT_LT(s.pressure, prev.pressure) << "h = " << k;
    prev = s;
  }
  EXPECT_EQ(prev.density, 0.0);
  EXPECT_EQ(prev.pressure, 0.0);
}

// Atmospheric_Model: "Else If(alt > 105000) Rhoalt = 0, Palt = 0". Exact zero
// above the top for both variants; temperature is held at the layer-7 value
// at the top, 165.66 + 4e-3 * 15000 = 225.66 K (abs 1e-9 K: rounding).
// At exactly 105 km the exact model still uses layer 7 (h <= 105000).
TEST(Atmosphere, ZeroAboveTop) {
  for (const AtmosphereModel& m : {exact_model(), smooth_model()}) {
    SCOPED_TRACE(m.smooth);
    for (double h : {std::nextafter(105000.0, kInf), 105001.0, 120000.0, 1.0e6, kInf}) {
      const auto s = m.at(h);
      EXPECT_EQ(s.density, 0.0);
      EXPECT_EQ(s.pressure, 0.0);
      EXPECT_NEAR(s.temperature, 225.66, 1e-9);
    }
  }
  const auto at_top = exact_model().at(105000.0);
  const auto want = ref_layer_eval(ref().layers.back(), 105000.0);
  EXPECT_LT(rel_err(at_top.density, want.density), 1e-13);
  EXPECT_GT(at_top.density, 0.0);
  EXPECT_EQ(smooth_model().at(105000.0).density, 0.0);
}

// Exponential model (amodel = 0): p = p_sl exp(-h/7000), T = 230 K,
// rho = p/(R T). Closed form at a few heights, rel 1e-14 (one exp and a few
// roundings). Zero above the top in the exact variant.
TEST(Atmosphere, ExponentialClosedForm) {
  AtmosphereModel m;
  m.kind = AtmosphereKind::exponential;
  m.validate();
  EXPECT_DOUBLE_EQ(m.exp_temperature, ref().exp_T);
  for (double h : {-500.0, 0.0, 1000.0, 7000.0, 35000.0, 70000.0, 104999.0, 105000.0}) {
    SCOPED_TRACE(h);
    const double p = ref().p_sl * std::exp(-h / 7000.0);
    const double rho = p / (ref().R * ref().exp_T);
    const auto s = m.at(h);
    EXPECT_EQ(s.temperature, 230.0);
    EXPECT_LT(rel_err(s.pressure, p), 1e-14);
    EXPECT_LT(rel_err(s.density, rho), 1e-14);
  }
  // Sea level density of this model is 101325/(287*230) = 1.535 kg/m^3,
  // not the 1.225 of the 7-region model (rel 1e-4: the quoted digits).
  EXPECT_NEAR(m.at(0.0).density, 1.535, 1.535e-4);
  for (double h : {105000.5, 2.0e5}) {
    EXPECT_EQ(m.at(h).density, 0.0);
    EXPECT_EQ(m.at(h).pressure, 0.0);
    EXPECT_EQ(m.at(h).temperature, 230.0);
  }
}

// Smooth exponential: identical to the exact one below top - 2*band (rel
// 1e-15: the same expression), C1 fade to zero at the top: the left
// difference of rho at the top is ~ 3 rho d/(2 band)^2 = 3e-8 rho/m for
// d = 0.01 m, i.e. 2e-4 of the unfaded slope rho/H -> 0 with d (an
// unsmoothed cut-off would give 1 or, as a jump, 1e5); tolerance 1e-3 rho/H.
TEST(Atmosphere, SmoothExponentialFadesC1) {
  AtmosphereModel e;
  e.kind = AtmosphereKind::exponential;
  e.validate();
  AtmosphereModel s = e;
  s.smooth = true;
  s.validate();
  for (double h : {0.0, 50000.0, 104000.0}) {
    EXPECT_LT(rel_err(s.at(h).density, e.at(h).density), 1e-15);
  }
  EXPECT_EQ(s.at(105000.0).density, 0.0);
  const double rho_scale = e.at(105000.0).density / e.exp_scale_height;
  auto rho = [&](double h) { return s.at(h).density; };
  EXPECT_LT(std::abs(left_diff(rho, 105000.0, 0.01)), 1e-3 * rho_scale);
  EXPECT_EQ(right_diff(rho, 105000.0, 0.01), 0.0);
  auto lr = [&](double h) { return std::log(s.at(h).density); };
  const double fade_start = 105000.0 - 2.0 * s.smoothing_band;
  EXPECT_NEAR(left_diff(lr, fade_start, 0.01), right_diff(lr, fade_start, 0.01), 1e-7);
}

// Smooth variant C1 (finite differences). At every interior boundary hb, at
// the blend edges hb +- band and at the start of the top fade, the left and
// right one-sided differences (step d = 0.01 m) of log density agree to
// 1e-7 per m and of temperature to 1e-6 K/m. For a C1 function they differ
// by about d*|f''|: |f''| <= ~2e-7 /m^2 for log rho and ~2e-5 K/m^2 for T in
// the 500 m blends, i.e. ~2e-9 and ~2e-7, plus rounding ~1e-13. The exact
// model's kinks are >= 2.4e-5 per m in log rho and >= 3e-3 K/m in T (and its
// value jumps make the differences larger still), so the test discriminates:
// the exact model is checked to FAIL the same criterion at every boundary.
TEST(Atmosphere, SmoothIsC1AcrossBoundaries) {
  const AtmosphereModel s = smooth_model();
  const AtmosphereModel x = exact_model();
  const double band = s.smoothing_band, d = 0.01;
  auto lr_s = [&](double h) { return log_rho(s, h); };
  auto lr_x = [&](double h) { return log_rho(x, h); };
  auto t_s = [&](double h) { return s.at(h).temperature; };
  auto t_x = [&](double h) { return x.at(h).temperature; };
  std::vector<double> points;
  for (double hb : interior_boundaries()) {
    points.push_back(hb - band);
    points.push_back(hb);
    points.push_back(hb + band);
    // Exact model: kink or jump at hb.
    SCOPED_TRACE(hb);
    EXPECT_GT(std::abs(left_diff(lr_x, hb, d) - right_diff(lr_x, hb, d)), 1e-5);
    EXPECT_GT(std::abs(left_diff(t_x, hb, d) - right_diff(t_x, hb, d)), 1e-3);
  }
  points.push_back(s.top_altitude - 2.0 * band);
  for (double h : points) {
    SCOPED_TRACE(h);
    EXPECT_NEAR(left_diff(lr_s, h, d), right_diff(lr_s, h, d), 1e-7);
    EXPECT_NEAR(left_diff(t_s, h, d), right_diff(t_s, h, d), 1e-6);
  }
  // At the top itself log rho -> -inf; check rho and T instead. Left
  // differences ~ 3 f d/(2 band)^2 -> 0; right ones are exactly 0 (constant
  // above): for rho 3 rho d/(2 band)^2 = 3e-8 rho/m, about 2e-4 of the
  // unfaded slope rho/H (H ~ 6 km); tolerances 1e-3 rho/H and 1e-6 K/m.
  auto rho_s = [&](double h) { return s.at(h).density; };
  const double top = s.top_altitude;
  const double rho_scale = x.at(top).density / 6000.0;
  EXPECT_LT(std::abs(left_diff(rho_s, top, d)), 1e-3 * rho_scale);
  EXPECT_EQ(right_diff(rho_s, top, d), 0.0);
  EXPECT_NEAR(left_diff(t_s, top, d), 0.0, 1e-6);
  EXPECT_EQ(right_diff(t_s, top, d), 0.0);
  // Temperature at the top is the exact top value (continuous with above).
  EXPECT_NEAR(s.at(top).temperature, 225.66, 1e-9);
}

// Same C1 property with the dual-number scalar: the derivative carried by
// at<Dual>() just left and right (+-1e-6 m) of every switch point agrees to
// rel 1e-6 (a C1 derivative moves by |f''| * 2e-6 m there, ~1e-9 relative),
// and matches a central finite difference at a few points (rel 1e-6: FD
// truncation ~1e-10 with d = 0.1 m, rounding ~1e-13).
TEST(Atmosphere, DualDerivativesAreContinuous) {
  const AtmosphereModel s = smooth_model();
  const double band = s.smoothing_band;
  auto dlr = [&](double h) {
    const auto st = s.at(Dual(h, 1.0));
    return st.density.d / st.density.v;  // d ln(rho)/dh
  };
  auto dT = [&](double h) { return s.at(Dual(h, 1.0)).temperature.d; };
  std::vector<double> points;
  for (double hb : interior_boundaries()) {
    points.insert(points.end(), {hb - band, hb, hb + band});
  }
  points.push_back(s.top_altitude - 2.0 * band);
  for (double h : points) {
    SCOPED_TRACE(h);
    const double a = dlr(h - 1e-6), b = dlr(h + 1e-6);
    EXPECT_LT(std::abs(a - b), 1e-6 * std::abs(a));
    EXPECT_NEAR(dT(h - 1e-6), dT(h + 1e-6), 1e-9);
  }
  for (double h : {5000.0, 11200.0, 46800.0, 60000.0, 104500.0}) {
    SCOPED_TRACE(h);
    const double fd = (log_rho(s, h + 0.1) - log_rho(s, h - 0.1)) / 0.2;
    EXPECT_LT(rel_err(dlr(h), fd), 1e-6);
    const auto st = s.at(Dual(h, 1.0));
    EXPECT_EQ(st.density.v, s.at(h).density);
  }
  // Exact model with duals: above the top everything is constant.
  const auto above = exact_model().at(Dual(2.0e5, 1.0));
  EXPECT_EQ(above.density.v, 0.0);
  EXPECT_EQ(above.density.d, 0.0);
  EXPECT_EQ(above.temperature.d, 0.0);
}

// Smooth == exact away from the blends: at every layer midpoint and at
// hb +- 1.5 band (rel 1e-12; in fact the same expressions are evaluated).
TEST(Atmosphere, SmoothEqualsExactAwayFromBoundaries) {
  const AtmosphereModel s = smooth_model();
  const AtmosphereModel x = exact_model();
  std::vector<double> points{-1000.0, -10.0, 0.0};
  for (const RefLayer& r : ref().layers) points.push_back(0.5 * (r.h1 + r.h2));
  for (double hb : interior_boundaries()) {
    points.push_back(hb - 1.5 * s.smoothing_band);
    points.push_back(hb + 1.5 * s.smoothing_band);
  }
  points.push_back(s.top_altitude - 2.0 * s.smoothing_band - 1.0);
  for (double h : points) {
    SCOPED_TRACE(h);
    const auto a = s.at(h), b = x.at(h);
    EXPECT_LT(rel_err(a.temperature, b.temperature), 1e-12);
    EXPECT_LT(rel_err(a.pressure, b.pressure), 1e-12);
    EXPECT_LT(rel_err(a.density, b.density), 1e-12);
  }
}

// Inside a blend the smooth value lies between the two layer formulas
// (log-space convex combination; checked with rel 1e-12 slack for rounding).
TEST(Atmosphere, SmoothBlendIsBetweenNeighbours) {
  const AtmosphereModel s = smooth_model();
  for (std::size_t i = 0; i + 1 < ref().layers.size(); ++i) {
    const double hb = ref().layers[i].h2;
    for (double off : {-400.0, -100.0, 0.0, 100.0, 400.0}) {
      const double h = hb + off;
      SCOPED_TRACE(h);
      const double a = ref_layer_eval(ref().layers[i], h).density;
      const double b = ref_layer_eval(ref().layers[i + 1], h).density;
      const double v = s.at(h).density;
      EXPECT_GE(v, std::min(a, b) * (1.0 - 1e-12));
      EXPECT_LE(v, std::max(a, b) * (1.0 + 1e-12));
    }
  }
}

// Below ground: layer 1 (eqs 50-52) is extended down to -1000 m (rel 1e-13
// to the closed form); lower altitudes and NaN throw ModelDomainError.
TEST(Atmosphere, NegativeAltitudeDomain) {
  for (const AtmosphereModel& m : {exact_model(), smooth_model()}) {
    SCOPED_TRACE(m.smooth);
    for (double h : {-1.0, -500.0, -1000.0}) {
      const auto want = ref_layer_eval(ref().layers[0], h);
      const auto got = m.at(h);
      EXPECT_LT(rel_err(got.temperature, want.temperature), 1e-13);
      EXPECT_LT(rel_err(got.density, want.density), 1e-13);
      EXPECT_LT(rel_err(got.pressure, want.pressure), 1e-13);
    }
    EXPECT_THROW(m.at(-1000.001), ModelDomainError);
    EXPECT_THROW(m.at(-1.0e6), ModelDomainError);
    EXPECT_THROW(m.at(-kInf), ModelDomainError);
    EXPECT_THROW(m.at(std::numeric_limits<double>::quiet_NaN()), ModelDomainError);
    EXPECT_THROW(m.at(Dual(-2000.0, 1.0)), ModelDomainError);
  }
  AtmosphereModel e;
  e.kind = AtmosphereKind::exponential;
  EXPECT_NO_THROW(e.at(-1000.0));
  EXPECT_THROW(e.at(-1001.0), ModelDomainError);
}

// Speed of sound a = sqrt(gamma R T); sea level of the 7-region model with
// gamma = 1.4 (rel 1e-15); bad gamma or temperature throws.
TEST(Atmosphere, SpeedOfSound) {
  const AtmosphereModel m = exact_model();
  const double T = m.at(0.0).temperature;
  EXPECT_LT(rel_err(m.speed_of_sound(T, 1.4), std::sqrt(1.4 * 287.0 * 288.16)), 1e-15);
  const Dual a = m.speed_of_sound(Dual(T, 1.0), 1.4);
  EXPECT_LT(rel_err(a.d, 0.5 * a.v / T), 1e-14);  // da/dT = a / (2T)
  EXPECT_THROW(m.speed_of_sound(T, 0.0), std::invalid_argument);
  EXPECT_THROW(m.speed_of_sound(T, -1.4), std::invalid_argument);
  EXPECT_THROW(m.speed_of_sound(0.0, 1.4), ModelDomainError);
  EXPECT_THROW(m.speed_of_sound(std::numeric_limits<double>::quiet_NaN(), 1.4), ModelDomainError);
}

// density_scale s: pressure and density are s times the unscaled model's at
// every altitude, temperature unchanged, for both kinds and both variants
// (rel 1e-14: it is one multiplication; in fact equal doubles). Probed at
// three points inside every layer, at each interior boundary and just above
// it, inside the smooth blends (hb +- 100 m), in the top fade, below the
// ground and above the top (zero stays zero). So p = rho R T is kept as
// well as the unscaled model keeps it (exponential: rel 1e-14), and the
// dual-number derivative scales the same way.
TEST(Atmosphere, DensityScaleMultipliesPressureAndDensityOnly) {
  std::vector<double> hs{-1000.0, -500.0, 0.0, 104800.0, 104999.0, 105000.0, 105001.0, 2.0e5};
  for (const RefLayer& r : ref().layers) {
    for (double f : {0.1, 0.5, 0.9}) hs.push_back(r.h1 + f * (r.h2 - r.h1));
  }
  for (double hb : interior_boundaries()) {
    hs.insert(hs.end(), {hb - 100.0, hb, std::nextafter(hb, kInf), hb + 100.0});
  }
  for (AtmosphereKind kind : {AtmosphereKind::seven_region, AtmosphereKind::exponential}) {
    for (bool smooth : {false, true}) {
      AtmosphereModel base;
      base.kind = kind;
      base.smooth = smooth;
      base.validate();
      for (double scale : {0.8, 1.2, 1.0 / 3.0, 10.0}) {
        AtmosphereModel scaled = base;
        scaled.density_scale = scale;
        scaled.validate();
        for (double h : hs) {
          SCOPED_TRACE(::testing::Message() << "kind " << static_cast<int>(kind) << " smooth " << smooth
                                            << " scale " << scale << " h " << h);
          const auto a = base.at(h);
          const auto b = scaled.at(h);
          EXPECT_EQ(b.temperature, a.temperature);
          if (a.density == 0.0) {
            EXPECT_GT(h, 104000.0);  // only above the top, or at it in the smooth fade
            EXPECT_EQ(b.density, 0.0);
            EXPECT_EQ(b.pressure, 0.0);
            continue;
          }
          EXPECT_LT(rel_err(b.density, scale * a.density), 1e-14);
          EXPECT_LT(rel_err(b.pressure, scale * a.pressure), 1e-14);
          if (kind == AtmosphereKind::exponential) {
            EXPECT_LT(rel_err(b.pressure, b.density * base.gas_constant * b.temperature), 1e-14);
          }
          const auto da = base.at(Dual(h, 1.0));
          const auto db = scaled.at(Dual(h, 1.0));
          EXPECT_EQ(db.temperature.d, da.temperature.d);
          EXPECT_LT(std::abs(db.density.d - scale * da.density.d), 1e-14 * std::abs(scale * da.density.d));
          EXPECT_LT(std::abs(db.pressure.d - scale * da.pressure.d), 1e-14 * std::abs(scale * da.pressure.d));
        }
      }
    }
  }
  // The default is 1 and leaves every value as it was (bit for bit).
  EXPECT_EQ(AtmosphereModel{}.density_scale, 1.0);
}

// validate(): defaults pass; non-positive or non-finite parameters and
// inconsistent smoothing geometry throw std::invalid_argument.
TEST(Atmosphere, ValidateRejectsBadParameters) {
  EXPECT_NO_THROW(AtmosphereModel{}.validate());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto expect_bad = [](AtmosphereModel m, const char* what) {
    SCOPED_TRACE(what);
    EXPECT_THROW(m.validate(), std::invalid_argument);
  };
  for (double bad : {0.0, -1.0, nan, kInf}) {
    AtmosphereModel m;
    m.g0 = bad;
    expect_bad(m, "g0");
    m = AtmosphereModel{};
    m.gas_constant = bad;
    expect_bad(m, "gas_constant");
    m = AtmosphereModel{};
    m.top_altitude = bad;
    expect_bad(m, "top_altitude");
    m = AtmosphereModel{};
    m.smoothing_band = bad;
    expect_bad(m, "smoothing_band");
    m = AtmosphereModel{};
    m.kind = AtmosphereKind::exponential;
    m.exp_scale_height = bad;
    expect_bad(m, "exp_scale_height");
    m.exp_scale_height = 7000.0;
    m.exp_surface_pressure = bad;
    expect_bad(m, "exp_surface_pressure");
    m.exp_surface_pressure = 101325.0;
    m.exp_temperature = bad;
    expect_bad(m, "exp_temperature");
  }
  for (double bad : {0.0, -1.0, nan, kInf}) {
    for (AtmosphereKind kind : {AtmosphereKind::seven_region, AtmosphereKind::exponential}) {
      AtmosphereModel m;
      m.kind = kind;
      m.density_scale = bad;
      expect_bad(m, "density_scale");
    }
  }
  AtmosphereModel m;
  m.top_altitude = 90000.0;  // at or below the last layer base
  expect_bad(m, "top below layer 7");
  m.top_altitude = 95000.0;  // exact: fine
  EXPECT_NO_THROW(m.validate());
  m.smooth = true;
  m.smoothing_band = 2000.0;  // 90000 + 2000 > 95000 - 4000: overlaps the fade
  expect_bad(m, "blend overlaps fade");
  m = AtmosphereModel{};
  m.smooth = true;
  m.smoothing_band = 3000.0;  // = half of the 6 km layer 4: allowed
  EXPECT_NO_THROW(m.validate());
  m.smoothing_band = 3000.5;  // blends would overlap in layer 4
  expect_bad(m, "band > half layer 4");
  m.smoothing_band = 5000.0;
  m.smooth = false;  // geometry only matters for the smooth variant
  EXPECT_NO_THROW(m.validate());
  AtmosphereModel e;
  e.kind = AtmosphereKind::exponential;
  e.smooth = true;
  e.top_altitude = 800.0;  // fade would start below 0
  expect_bad(e, "exponential fade below 0");
}

}  // namespace
