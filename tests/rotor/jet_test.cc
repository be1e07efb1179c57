#include "cyclo/rotor/jet.h"

#include <gtest/gtest.h>

#include "cyclo/rotor/model.h"

namespace cyclo::rotor {
namespace {

TEST(Jet, ElementaryDerivatives) {
  const Jet<2> x = Jet<2>::variable(0.7, 0), y = Jet<2>::variable(-0.3, 1);
  const Jet<2> f = atan2(y, x) * exp(x) / sqrt(x * x + y * y) + sin(x) * cos(y) - 2.0 / x;
  const double h = 1e-6;
  auto g = [](double a, double b) {
    return std::atan2(b, a) * std::exp(a) / std::sqrt(a * a + b * b) + std::sin(a) * std::cos(b) - 2.0 / a;
  };
  EXPECT_NEAR(f.v, g(0.7, -0.3), 1e-15);
  EXPECT_NEAR(f.d[0], (g(0.7 + h, -0.3) - g(0.7 - h, -0.3)) / (2 * h), 1e-8);
  EXPECT_NEAR(f.d[1], (g(0.7, -0.3 + h) - g(0.7, -0.3 - h)) / (2 * h), 1e-8);
}

TEST(Jet, KernelDerivativesAtFixedInflowMatchCentralDifferences) {
  // The generic kernel carries exact derivatives with respect to the HHC inputs.
  PerformanceCase c;
  c.eccentricity_m = 0.0135;
  const RotorModel model(c);
  const double vx = 0.4, vy = -2.2, s0 = 0.02, c0 = -0.01;
  const std::vector<HarmonicInputT<Jet<2>>> hj = {{3, Jet<2>::variable(s0, 0), Jet<2>::variable(c0, 1)}};
  const auto hub = model.revolution<Jet<2>>(std::span<const HarmonicInputT<Jet<2>>>(hj), Jet<2>(vx), Jet<2>(vy));
  const auto z = model.vibration_vector(hub);
  const double h = 1e-6;
  auto zd = [&](double s, double co) {
    const std::vector<HarmonicInput> hd = {{3, s, co}};
    return model.vibration_vector(model.revolution<double>(std::span<const HarmonicInput>(hd), vx, vy));
  };
  const auto sp = zd(s0 + h, c0), sm = zd(s0 - h, c0), cp = zd(s0, c0 + h), cm = zd(s0, c0 - h);
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double scale = 1e-6 + std::abs(z[i].d[0]) + std::abs(z[i].d[1]);
    EXPECT_NEAR(z[i].d[0], (sp[i] - sm[i]) / (2 * h), 1e-6 * scale) << i;
    EXPECT_NEAR(z[i].d[1], (cp[i] - cm[i]) / (2 * h), 1e-6 * scale) << i;
  }
  EXPECT_NEAR(hub.mean_fy.v, model.revolution<double>(std::span<const HarmonicInput>(std::vector<HarmonicInput>{{3, s0, c0}}), vx, vy).mean_fy, 1e-14);
}

}  // namespace
}  // namespace cyclo::rotor
