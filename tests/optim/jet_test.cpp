// Second-order jets (optim/jet.hpp): value, gradient and Hessian of each
// operation and function, composed with a product of two inputs so that
// every second-derivative term of the chain rule shows, against formulas
// derived by hand.
#include "optim/jet.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace {
using ascentopt::optim::Jet;
using J2 = Jet<2>;

// Jets and the closed forms are both exact formulas evaluated in double:
// they differ by round-off alone, a few ulps of the O(1) to O(10) values
// here; 1e-13 relative is far above that and far below any wrong term.
void expect_jet(const J2& j, double v, const Eigen::Vector2d& g, const Eigen::Matrix2d& h, const std::string& what) {
  auto near = [&](double a, double b, const std::string& part) {
    EXPECT_NEAR(a, b, 1e-13 * std::max(1.0, std::abs(b))) << what << ": " << part;
  };
  near(j.v, v, "value");
  for (int a = 0; a < 2; ++a) near(j.g[a], g[a], "gradient " + std::to_string(a));
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) near(j.h(a, b), h(a, b), "Hessian " + std::to_string(a) + std::to_string(b));
}

constexpr double kX = 0.7, kY = 1.3;  // u = x y = 0.91: inside asin's and acos's domain

J2 x_jet() { return J2::variable(kX, 0); }
J2 y_jet() { return J2::variable(kY, 1); }

TEST(Jet, VariablesAndConstants) {
  expect_jet(x_jet(), kX, {1.0, 0.0}, Eigen::Matrix2d::Zero(), "x");
  expect_jet(y_jet(), kY, {0.0, 1.0}, Eigen::Matrix2d::Zero(), "y");
  expect_jet(J2(2.5), 2.5, {0.0, 0.0}, Eigen::Matrix2d::Zero(), "constant");
  EXPECT_EQ(ascentopt::optim::value_of(y_jet()), kY);
  EXPECT_TRUE(x_jet() < y_jet());
  EXPECT_FALSE(x_jet() > y_jet());
}

TEST(Jet, ArithmeticWithJetsAndDoubles) {
  const J2 x = x_jet(), y = y_jet();
  const Eigen::Matrix2d zero = Eigen::Matrix2d::Zero();
  expect_jet(x + y, kX + kY, {1, 1}, zero, "x + y");
  expect_jet(x - y, kX - kY, {1, -1}, zero, "x - y");
  expect_jet(-x, -kX, {-1, 0}, zero, "-x");
  expect_jet(x + 2.0, kX + 2, {1, 0}, zero, "x + 2");
  expect_jet(2.0 + x, kX + 2, {1, 0}, zero, "2 + x");
  expect_jet(x - 2.0, kX - 2, {1, 0}, zero, "x - 2");
  expect_jet(2.0 - y, 2 - kY, {0, -1}, zero, "2 - y");
  expect_jet(3.0 * x, 3 * kX, {3, 0}, zero, "3 x");
  expect_jet(y * 3.0, 3 * kY, {0, 3}, zero, "y 3");
  expect_jet(x / 4.0, kX / 4, {0.25, 0}, zero, "x / 4");
  // x y: the cross term of the product rule.
  Eigen::Matrix2d h;
  h << 0, 1, 1, 0;
  expect_jet(x * y, kX * kY, {kY, kX}, h, "x y");
  // x^2 y: d2/dx2 = 2 y, d2/dxdy = 2 x.
  h << 2 * kY, 2 * kX, 2 * kX, 0;
  expect_jet(x * x * y, kX * kX * kY, {2 * kX * kY, kX * kX}, h, "x^2 y");
  // x / y: (1/y, -x/y^2), d2/dxdy = -1/y^2, d2/dy2 = 2 x / y^3.
  h << 0, -1 / (kY * kY), -1 / (kY * kY), 2 * kX / (kY * kY * kY);
  expect_jet(x / y, kX / kY, {1 / kY, -kX / (kY * kY)}, h, "x / y");
  // 3 / y: -3/y^2, 6/y^3.
  h << 0, 0, 0, 6 / (kY * kY * kY);
  expect_jet(3.0 / y, 3 / kY, {0, -3 / (kY * kY)}, h, "3 / y");
  // The compound assignments are the binary operators.
  J2 a = x;
  a += y;
  a -= 2.0 * x;  // y - x
  a *= y;        // y^2 - x y
  a /= x;        // y^2 / x - y
  // d/dx = -y^2/x^2, d/dy = 2y/x - 1; d2/dx2 = 2 y^2/x^3, d2/dxdy = -2y/x^2, d2/dy2 = 2/x.
  h << 2 * kY * kY / (kX * kX * kX), -2 * kY / (kX * kX), -2 * kY / (kX * kX), 2 / kX;
  expect_jet(a, kY * kY / kX - kY, {-kY * kY / (kX * kX), 2 * kY / kX - 1}, h, "compound assignments");
}

// A function F of u = x y with its first and second derivatives: by the
// chain rule d/dx = F' y, d/dy = F' x, d2/dx2 = F'' y^2, d2/dy2 = F'' x^2,
// d2/dxdy = F'' x y + F'.
struct Unary {
  const char* name;
  std::function<J2(const J2&)> jet;
  std::function<double(double)> f, df, d2f;
};

TEST(Jet, FunctionsOfAProductFollowTheChainRule) {
  const std::vector<Unary> functions = {
      {"sqrt", [](const J2& u) { return sqrt(u); }, [](double u) { return std::sqrt(u); },
       [](double u) { return 0.5 / std::sqrt(u); }, [](double u) { return -0.25 / (u * std::sqrt(u)); }},
      {"exp", [](const J2& u) { return exp(u); }, [](double u) { return std::exp(u); },
       [](double u) { return std::exp(u); }, [](double u) { return std::exp(u); }},
      {"log", [](const J2& u) { return log(u); }, [](double u) { return std::log(u); }, [](double u) { return 1 / u; },
       [](double u) { return -1 / (u * u); }},
      {"pow 3.5", [](const J2& u) { return pow(u, 3.5); }, [](double u) { return std::pow(u, 3.5); },
       [](double u) { return 3.5 * std::pow(u, 2.5); }, [](double u) { return 8.75 * std::pow(u, 1.5); }},
      {"pow -1.5", [](const J2& u) { return pow(u, -1.5); }, [](double u) { return std::pow(u, -1.5); },
       [](double u) { return -1.5 * std::pow(u, -2.5); }, [](double u) { return 3.75 * std::pow(u, -3.5); }},
      {"reciprocal", [](const J2& u) { return 1.0 / u; }, [](double u) { return 1 / u; },
       [](double u) { return -1 / (u * u); }, [](double u) { return 2 / (u * u * u); }},
      {"sin", [](const J2& u) { return sin(u); }, [](double u) { return std::sin(u); },
       [](double u) { return std::cos(u); }, [](double u) { return -std::sin(u); }},
      {"cos", [](const J2& u) { return cos(u); }, [](double u) { return std::cos(u); },
       [](double u) { return -std::sin(u); }, [](double u) { return -std::cos(u); }},
      {"tan", [](const J2& u) { return tan(u); }, [](double u) { return std::tan(u); },
       [](double u) { return 1 / (std::cos(u) * std::cos(u)); },
       [](double u) { return 2 * std::sin(u) / (std::cos(u) * std::cos(u) * std::cos(u)); }},
      {"atan", [](const J2& u) { return atan(u); }, [](double u) { return std::atan(u); },
       [](double u) { return 1 / (1 + u * u); }, [](double u) { return -2 * u / ((1 + u * u) * (1 + u * u)); }},
      {"asin", [](const J2& u) { return asin(u); }, [](double u) { return std::asin(u); },
       [](double u) { return 1 / std::sqrt(1 - u * u); }, [](double u) { return u / std::pow(1 - u * u, 1.5); }},
      {"acos", [](const J2& u) { return acos(u); }, [](double u) { return std::acos(u); },
       [](double u) { return -1 / std::sqrt(1 - u * u); }, [](double u) { return -u / std::pow(1 - u * u, 1.5); }},
      {"abs of a negative", [](const J2& u) { return abs(-u); }, [](double u) { return u; }, [](double) { return 1.0; },
       [](double) { return 0.0; }},
      {"abs of 2 - u", [](const J2& u) { return abs(2.0 - u); }, [](double u) { return 2 - u; },
       [](double) { return -1.0; }, [](double) { return 0.0; }},
  };
  const J2 u = x_jet() * y_jet();
  const double uv = kX * kY;
  for (const Unary& F : functions) {
    const double f1 = F.df(uv), f2 = F.d2f(uv);
    Eigen::Matrix2d h;
    h << f2 * kY * kY, f2 * kX * kY + f1, f2 * kX * kY + f1, f2 * kX * kX;
    expect_jet(F.jet(u), F.f(uv), {f1 * kY, f1 * kX}, h, F.name);
  }
}

TEST(Jet, PowerWithAJetExponent) {
  // x^y: d/dx = y x^(y-1), d/dy = x^y ln x; d2/dx2 = y (y-1) x^(y-2),
  // d2/dxdy = x^(y-1) (1 + y ln x), d2/dy2 = x^y ln^2 x.
  const double p = std::pow(kX, kY), l = std::log(kX);
  Eigen::Matrix2d h;
  const double cross = std::pow(kX, kY - 1) * (1 + kY * l);
  h << kY * (kY - 1) * std::pow(kX, kY - 2), cross, cross, p * l * l;
  expect_jet(pow(x_jet(), y_jet()), p, {kY * std::pow(kX, kY - 1), p * l}, h, "x^y");
}

TEST(Jet, Atan2InEveryQuadrant) {
  // atan2(y, x): d/dx = -y/r^2, d/dy = x/r^2; d2/dx2 = 2xy/r^4 = -d2/dy2,
  // d2/dxdy = (y^2 - x^2)/r^4; the value in the quadrant of (x, y).
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{0.7, 1.3}, {-0.7, 1.3}, {-0.7, -1.3}, {0.7, -1.3},
                                                                    {-2.0, 0.0}, {3.0, 0.0}}) {
    const J2 a = atan2(J2::variable(y, 1), J2::variable(x, 0));
    const double r2 = x * x + y * y, r4 = r2 * r2;
    Eigen::Matrix2d h;
    h << 2 * x * y / r4, (y * y - x * x) / r4, (y * y - x * x) / r4, -2 * x * y / r4;
    expect_jet(a, std::atan2(y, x), {-y / r2, x / r2}, h, "atan2(" + std::to_string(y) + ", " + std::to_string(x) + ")");
  }
}

TEST(Jet, Atan2OnTheYAxis) {
  // atan2 is smooth on the y axis (x = 0, y != 0), where atan(y / x) would
  // divide by zero: the jet carries theta's own partials there.
  const double x = 0.0, y = 1.3, r2 = y * y;
  Eigen::Matrix2d h;
  h << 0, 1 / r2, 1 / r2, 0;
  expect_jet(atan2(J2::variable(y, 1), J2::variable(x, 0)), std::atan2(y, x), {-y / r2, 0.0}, h, "atan2(1.3, 0)");
}

TEST(Jet, RosenbrockHessian) {
  // 100 (y - x^2)^2 + (1 - x)^2: gradient (-400 x (y - x^2) - 2 (1 - x),
  // 200 (y - x^2)), Hessian [[1200 x^2 - 400 y + 2, -400 x], [-400 x, 200]].
  const J2 x = x_jet(), y = y_jet();
  const J2 f = 100.0 * (y - x * x) * (y - x * x) + (1.0 - x) * (1.0 - x);
  const double d = kY - kX * kX;
  Eigen::Matrix2d h;
  h << 1200 * kX * kX - 400 * kY + 2, -400 * kX, -400 * kX, 200;
  expect_jet(f, 100 * d * d + (1 - kX) * (1 - kX), {-400 * kX * d - 2 * (1 - kX), 200 * d}, h, "Rosenbrock");
}

TEST(Jet, ThreeInputsKeepTheirOwnSlots) {
  // x y z: gradient (y z, x z, x y), Hessian zero on the diagonal and the
  // third input off it; a slot mixed up shows as a misplaced entry.
  using J3 = Jet<3>;
  const double xv = 0.7, yv = 1.3, zv = -2.1;
  const J3 x = J3::variable(xv, 0), y = J3::variable(yv, 1), z = J3::variable(zv, 2);
  const J3 p = x * y * z;
  EXPECT_DOUBLE_EQ(p.v, xv * yv * zv);
  const Eigen::Vector3d g(yv * zv, xv * zv, xv * yv);
  Eigen::Matrix3d h;
  h << 0, zv, yv, zv, 0, xv, yv, xv, 0;
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(p.g[a], g[a], 1e-14) << a;
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(p.h(a, b), h(a, b), 1e-14) << a << b;
  }
  // exp(x) sin(z): d2/dxdz = exp(x) cos(z), nothing on y.
  const J3 q = exp(x) * sin(z);
  EXPECT_NEAR(q.h(0, 2), std::exp(xv) * std::cos(zv), 1e-14);
  EXPECT_NEAR(q.h(2, 2), -std::exp(xv) * std::sin(zv), 1e-14);
  EXPECT_EQ(q.h.row(1).norm(), 0.0);  // row 1 through the symmetry: both triangles
  EXPECT_EQ(q.g[1], 0.0);
}

}  // namespace
