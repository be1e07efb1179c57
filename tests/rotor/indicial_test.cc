#include "cyclo/rotor/indicial.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "cyclo/rotor/rotor.h"

namespace cyclo::rotor {
namespace {

// MODEL 10.5: the indicial model reproduces Theodorsen to within the Jones approximation of the
// Wagner function; that approximation is good to about 1-2 %, so 3 % and 3 deg is the contract.
constexpr double kTheodorsenAmplitudeRel = 0.03;
constexpr double kTheodorsenPhaseDeg = 3.0;

TEST(Theodorsen, FunctionMatchesTabulatedValues) {
  // Bisplinghoff, Ashley & Halfman, table 5-1 (F + iG), four significant figures.
  struct Row { double k, F, G; };
  for (const Row& r : {Row{0.1, 0.8319, -0.1723}, Row{0.5, 0.5979, -0.1507}, Row{1.0, 0.5394, -0.1003}}) {
    const auto C = theodorsen(r.k);
    EXPECT_NEAR(C.real(), r.F, 2e-4) << "k = " << r.k;
    EXPECT_NEAR(C.imag(), r.G, 2e-4) << "k = " << r.k;
  }
}

class PitchingAerofoil : public ::testing::TestWithParam<double> {};

TEST_P(PitchingAerofoil, LiftMatchesTheodorsen) {
  PitchingAerofoilCase c;
  c.reduced_frequency = GetParam();
  c.steps_per_cycle = 720;
  const auto r = run_pitching_aerofoil(c);
  const double amp_model = std::abs(r.lift_transfer), amp_theory = std::abs(r.theodorsen_transfer);
  EXPECT_NEAR(amp_model / amp_theory, 1.0, kTheodorsenAmplitudeRel) << "k = " << c.reduced_frequency;
  const double dphase = std::arg(r.lift_transfer / r.theodorsen_transfer) * kDegPerRad;
  EXPECT_LT(std::abs(dphase), kTheodorsenPhaseDeg) << "k = " << c.reduced_frequency;
}

INSTANTIATE_TEST_SUITE_P(ReducedFrequencies, PitchingAerofoil, ::testing::Values(0.05, 0.1, 0.25, 0.5));

TEST(PitchingAerofoil, CirculatoryPartAloneMatchesTheodorsenWithoutApparentMass) {
  PitchingAerofoilCase c;
  c.apparent_mass = false;
  c.reduced_frequency = 0.25;
  const auto r = run_pitching_aerofoil(c);
  EXPECT_NEAR(std::abs(r.lift_transfer) / std::abs(r.theodorsen_transfer), 1.0, kTheodorsenAmplitudeRel);
  EXPECT_LT(std::abs(std::arg(r.lift_transfer / r.theodorsen_transfer)) * kDegPerRad, kTheodorsenPhaseDeg);
}

TEST(PitchingAerofoil, SlowPitchingIsQuasiSteady) {
  PitchingAerofoilCase c;
  c.reduced_frequency = 1e-4;
  const auto r = run_pitching_aerofoil(c);
  EXPECT_NEAR(std::abs(r.lift_transfer), c.lift_slope_per_rad, 1e-3 * c.lift_slope_per_rad);
}

TEST(Indicial, ClosedFormPeriodicStateEqualsLongMarch) {
  // March the same recursion from rest for many periods; it must settle on the closed-form state.
  const int n = 200;
  std::vector<double> alpha(n), ds(n), closed(n);
  for (int j = 0; j < n; ++j) {
    alpha[j] = 0.1 * std::sin(2 * kPi * j / n) + 0.03 * std::cos(6 * kPi * j / n);
    ds[j] = 0.05 + 0.02 * std::sin(2 * kPi * j / n + 0.3);
  }
  periodic_effective_alpha<double>(alpha, ds, closed);
  const WagnerCoefficients w;
  double x = 0, y = 0, prev = alpha[n - 1];
  std::vector<double> marched(n);
  for (int period = 0; period < 400; ++period) {
    for (int j = 0; j < n; ++j) {
      const double da = alpha[j] - prev;
      prev = alpha[j];
      x = x * std::exp(-w.b1 * ds[j]) + w.A1 * da * std::exp(-0.5 * w.b1 * ds[j]);
      y = y * std::exp(-w.b2 * ds[j]) + w.A2 * da * std::exp(-0.5 * w.b2 * ds[j]);
      marched[j] = alpha[j] - x - y;
    }
  }
  for (int j = 0; j < n; ++j) EXPECT_NEAR(marched[j], closed[j], 1e-12) << j;
}

}  // namespace
}  // namespace cyclo::rotor
