// The "inertial" hub-load contribution wired into RotorModel (MODEL 11.3, 11.6): invariant 11 through the model,
// the 4/Rev inertial hub force of PerformanceResult against an independent second difference of the CG position
// over the sampled revolution, and what hub_loads "aerodynamic" | "total" select.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>

#include "cyclo/rotor/inertial_loads.h"
#include "cyclo/rotor/model.h"

namespace cyclo::rotor {
namespace {

// MODEL 11.6, invariant 11: centrifugal cancellation and the zero-offset limit below 1e-10 of m R omega^2.
constexpr double kCancelRel = 1e-10;
// Invariant 11: a_G against a central difference of r_G(t) to 1e-6 relative (of the blade's |a_G|). The
// fourth-order stencil with omega h = 2e-3 rad has truncation ~(omega h)^4 (n theta)^4 ~ 1e-10 and round-off
// ~1e-16 |r_G| / h^2 ~ 1e-9 of |a_G|.
constexpr double kFiniteDifferenceRel = 1e-6;
constexpr double kStepS = 2e-3 / (2.0 * kPi * 600.0 / 60.0);
// The periodic central second difference attenuates harmonic n exactly by sinc^2(n h / 2) (h = 2 pi / N):
// 4.1e-4 at 4/Rev, N = 360. Divided by that factor only round-off and aliasing of harmonics above N/2 remain.
constexpr double kCorrectedSecondDifferenceRel = 1e-8;
// Sample-wise sums and copies of the same double arithmetic.
constexpr double kRoundOffRel = 1e-12;

PerformanceCase bath(double amplitude_deg) {
  PerformanceCase c;
  c.rpm = 600.0;
  c.eccentricity_m = EccentricLinkage(c.rotor).eccentricity_for_peak(amplitude_deg * kRadPerDeg);
  return c;
}

struct Vec {
  double x, y;
};

// r_G of a blade at azimuth psi straight from MODEL 1 and 11.3 (R r - x_g c), from the schedule alone.
Vec cg(const PitchSchedule& s, double R, double xg, double psi) {
  const double th = s(psi).theta;
  const double cr = std::sin(th), ct = std::cos(th);  // c = cos(theta) t + sin(theta) r
  const double cx = cr * std::cos(psi) - ct * std::sin(psi), cy = cr * std::sin(psi) + ct * std::cos(psi);
  return {R * std::cos(psi) - xg * cx, R * std::sin(psi) - xg * cy};
}

const HubLoadHarmonics& named(const PerformanceResult& r, const std::string& name) {
  for (const auto& h : r.hub_loads)
    if (h.name == name) return h;
  throw std::runtime_error("no hub series " + name);
}

TEST(InertialWiring, Invariant11CentrifugalCancelsZeroOffsetVanishesAndAccelerationIsTheCgsSecondDerivative) {
  for (int steps : {360, 362}) {  // blades 2-4 shifted copies, and grids of their own
    PerformanceCase c = bath(40);
    c.model.steps_per_revolution = steps;
    c.rotor.blade_mass_kg = 0.040;
    c.rotor.cg_behind_pitch_axis_m = 0.0;
    c.rotor.pitch_inertia_kg_m2 = 0.0;
    const RotorModel model(c);
    const double pull = c.rotor.blade_mass_kg * c.rotor.radius_m * std::pow(c.omega_rad_s(), 2);
    const auto kin = model.kinematics<double>(c.harmonics);
    const RotorLoads<double> l = model.loads<double>(kin, AirField<double>::uniform_field(0.3, -2.0));
    ASSERT_EQ(l.contributions.size(), 2u);
    ASSERT_EQ(l.contributions[1].name, "inertial");
    const HubRevolution<double>& in = l.contributions[1].hub;
    double worst = 0.0;
    for (int j = 0; j < steps; ++j) worst = std::max({worst, std::abs(in.fx[j]), std::abs(in.fy[j]), std::abs(in.qz[j])});
    // x_g = 0 and I_p = 0: only the centrifugal pull is left on each blade, and it cancels over the rotor.
    EXPECT_NEAR(l.contributions[1].blades[0].fx[0], pull, kRoundOffRel * pull);
    EXPECT_LT(worst, kCancelRel * pull) << steps;
  }
  // a_G of the wired contribution (blade force / -m) against a central difference of r_G(t), every sample.
  PerformanceCase c = bath(40);
  c.rotor.blade_mass_kg = 0.040;
  c.rotor.cg_behind_pitch_axis_m = 0.004;
  c.rotor.pitch_inertia_kg_m2 = 1.2e-5;
  const RotorModel model(c);
  const double w = c.omega_rad_s();
  const auto kin = model.kinematics<double>(c.harmonics);
  const RotorLoads<double> l = model.loads<double>(kin, AirField<double>::uniform_field(0.0, 0.0));
  const PitchSchedule s(EccentricLinkage(c.rotor), c.eccentricity_m, 0.0);
  const BladeLoads<double>& b = l.contributions[1].blades[0];
  for (int j = 0; j < c.model.steps_per_revolution; ++j) {
    const double psi = 2.0 * kPi * j / c.model.steps_per_revolution, h = kStepS;
    auto r = [&](double dt) { return cg(s, c.rotor.radius_m, c.rotor.cg_behind_pitch_axis_m, psi + w * dt); };
    const Vec m2 = r(-2 * h), m1 = r(-h), z = r(0), p1 = r(h), p2 = r(2 * h);
    const double ax = (-m2.x + 16 * m1.x - 30 * z.x + 16 * p1.x - p2.x) / (12 * h * h);
    const double ay = (-m2.y + 16 * m1.y - 30 * z.y + 16 * p1.y - p2.y) / (12 * h * h);
    const double mx = -b.fx[j] / c.rotor.blade_mass_kg, my = -b.fy[j] / c.rotor.blade_mass_kg;
    EXPECT_LT(std::hypot(mx - ax, my - ay), kFiniteDifferenceRel * std::hypot(ax, ay)) << "psi " << psi;
  }
}

TEST(InertialWiring, FourRevInertialHubForceMatchesASecondDifferenceOfTheCgPositionOverTheSampledRevolution) {
  PerformanceCase c = bath(40);
  c.rotor.blade_mass_kg = 0.040;
  c.rotor.cg_behind_pitch_axis_m = 0.004;
  c.rotor.pitch_inertia_kg_m2 = 1.2e-5;
  const RotorModel model(c);
  const PerformanceResult r = model.evaluate();
  const HubLoadHarmonics& in = named(r, "inertial");
  // Independent: every blade's r_G at the revolution's samples, the periodic central second difference in time,
  // -m times it summed over the blades, the DFT, and the exact attenuation of that difference removed.
  const int n = c.model.steps_per_revolution, nb = c.rotor.blade_count;
  const double dt = 2.0 * kPi / (n * c.omega_rad_s()), F = model.force_reference_n();
  const PitchSchedule s(EccentricLinkage(c.rotor), c.eccentricity_m, 0.0);
  std::vector<double> fx(n, 0.0), fy(n, 0.0);
  for (int q = 0; q < nb; ++q) {
    std::vector<Vec> g(n);
    for (int j = 0; j < n; ++j) g[j] = cg(s, c.rotor.radius_m, c.rotor.cg_behind_pitch_axis_m, 2.0 * kPi * (j / double(n) + q / double(nb)));
    for (int j = 0; j < n; ++j) {
      const Vec& a = g[(j + n - 1) % n];
      const Vec& z = g[(j + 1) % n];
      fx[j] -= c.rotor.blade_mass_kg * (z.x - 2 * g[j].x + a.x) / (dt * dt) / F;
      fy[j] -= c.rotor.blade_mass_kg * (z.y - 2 * g[j].y + a.y) / (dt * dt) / F;
    }
  }
  const double x = 4.0 * 2.0 * kPi / n / 2.0, attenuation = std::pow(std::sin(x) / x, 2);
  const Harmonic dx = fourier(fx, 4)[3], dy = fourier(fy, 4)[3];
  for (auto [mine, theirs] : {std::pair{in.ctx[3], dx}, std::pair{in.cty[3], dy}}) {
    ASSERT_GT(mine.amplitude, 0.0);
    EXPECT_LT(std::hypot(mine.sine - theirs.sine / attenuation, mine.cosine - theirs.cosine / attenuation),
              kCorrectedSecondDifferenceRel * mine.amplitude);
  }
  // Larger than the aerodynamic 4/Rev at this mass moment (the "about four times").
  EXPECT_GT(in.ctx[3].amplitude, named(r, "aerodynamic").ctx[3].amplitude);
}

TEST(InertialWiring, HubLoadsSelectTheVibrationVectorAndTotalIsTheSum) {
  PerformanceCase c = bath(40);
  PerformanceCase none = c;
  none.model.extra_loads.clear();
  const PerformanceResult a = RotorModel(c).evaluate(), plain = RotorModel(none).evaluate();
  // Default "aerodynamic": the inertial contribution changes nothing that was reported before.
  EXPECT_EQ(a.vibration.z, plain.vibration.z);
  EXPECT_EQ(a.mean.thrust_n, plain.mean.thrust_n);
  EXPECT_EQ(a.inflow.state, plain.inflow.state);
  ASSERT_EQ(plain.hub_loads.size(), 1u);
  ASSERT_EQ(a.hub_loads.size(), 3u);
  EXPECT_EQ(a.hub_loads[0].name, "aerodynamic");
  EXPECT_EQ(a.hub_loads[1].name, "inertial");
  EXPECT_EQ(a.hub_loads[2].name, "total");
  c.model.hub_loads = HubLoads::kTotal;
  const PerformanceResult t = RotorModel(c).evaluate();
  const int nb = c.rotor.blade_count;
  for (int k = 1; k <= c.model.vibration_harmonic_count; ++k) {
    const int h = k * nb - 1;
    const double scale = t.hub_loads[2].ctx[3].amplitude;
    EXPECT_NEAR(t.vibration.z[4 * (k - 1) + 0], t.hub_loads[2].ctx[h].sine, kRoundOffRel * scale);
    EXPECT_NEAR(t.vibration.z[4 * (k - 1) + 3], t.hub_loads[2].cty[h].cosine, kRoundOffRel * scale);
    for (auto [tot, aero, in] : {std::tuple{&t.hub_loads[2].ctx, &t.hub_loads[0].ctx, &t.hub_loads[1].ctx},
                                 std::tuple{&t.hub_loads[2].cty, &t.hub_loads[0].cty, &t.hub_loads[1].cty}}) {
      EXPECT_NEAR((*tot)[h].sine, (*aero)[h].sine + (*in)[h].sine, kRoundOffRel * scale);
      EXPECT_NEAR((*tot)[h].cosine, (*aero)[h].cosine + (*in)[h].cosine, kRoundOffRel * scale);
    }
  }
  // Means, thrust and inflow stay the aerodynamic contribution's; the inertial mean is zero.
  EXPECT_EQ(t.mean.thrust_n, a.mean.thrust_n);
  EXPECT_LT(std::abs(t.hub_loads[1].mean_ctx) + std::abs(t.hub_loads[1].mean_cty), kCancelRel);
  // Negative mass properties name the field.
  std::string why;
  PerformanceCase bad = bath(40);
  bad.rotor.blade_mass_kg = -0.01;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("blade_mass_kg"), std::string::npos) << why;
}


// A centre of gravity ahead of the pitch axis (x_g < 0, a mass-balanced blade) is a real blade. MODEL 11.3's
// F_in = m R omega^2 r + (m x_g) [theta'' n - (theta' - omega)^2 c] is odd in x_g apart from the centrifugal
// term, and Q_in = I_p theta'' - (m x_g) R [...] apart from I_p theta'': so per blade and sample
// F_in(x_g) + F_in(-x_g) = 2 m R omega^2 r and Q_in(x_g) + Q_in(-x_g) = 2 I_p theta'', and the hub series (the
// centrifugal term cancelled) flips sign exactly.
TEST(InertialWiring, NegativeCgOffsetFlipsTheFirstMomentPartOfTheInertialLoad) {
  PerformanceCase c = bath(40);
  c.rotor.blade_mass_kg = 0.040;
  c.rotor.pitch_inertia_kg_m2 = 1.2e-5;
  c.rotor.cg_behind_pitch_axis_m = 0.004;
  PerformanceCase ahead = c;
  ahead.rotor.cg_behind_pitch_axis_m = -0.004;
  ASSERT_TRUE(ahead.IsValid(nullptr));
  const RotorModel behind_model(c), ahead_model(ahead);
  const auto kin = behind_model.kinematics<double>(c.harmonics);
  const AirField<double> air = AirField<double>::uniform_field(0.3, -2.0);
  const RotorLoads<double> lb = behind_model.loads<double>(kin, air), la = ahead_model.loads<double>(kin, air);
  const double w = c.omega_rad_s(), m = c.rotor.blade_mass_kg, R = c.rotor.radius_m;
  const double pull = m * R * w * w;
  const BladeGrid& g = behind_model.layout().grids[0];
  const auto& b = lb.contributions[1].blades[0];
  const auto& a = la.contributions[1].blades[0];
  double first_moment = 0.0;
  for (int j = 0; j < behind_model.layout().samples; ++j) {
    EXPECT_NEAR(b.fx[j] + a.fx[j], 2.0 * pull * g.cos_psi[j], kRoundOffRel * pull) << j;
    EXPECT_NEAR(b.fy[j] + a.fy[j], 2.0 * pull * g.sin_psi[j], kRoundOffRel * pull) << j;
    const double ip_part = 2.0 * c.rotor.pitch_inertia_kg_m2 * kin.grids[0][j].d2theta_rad_s2;
    EXPECT_NEAR(b.qz[j] + a.qz[j], ip_part, kRoundOffRel * (pull * R + std::abs(ip_part))) << j;
    first_moment = std::max(first_moment, std::abs(b.fx[j] - a.fx[j]));
  }
  EXPECT_GT(first_moment, 0.1 * pull);  // the offset's part is not small beside the pull
  const HubRevolution<double>& hb = lb.contributions[1].hub;
  const HubRevolution<double>& ha = la.contributions[1].hub;
  double scale = 0.0;
  for (double f : hb.fx) scale = std::max(scale, std::abs(f));
  for (std::size_t j = 0; j < hb.fx.size(); ++j) {
    EXPECT_NEAR(ha.fx[j], -hb.fx[j], kCancelRel * pull + kRoundOffRel * scale) << j;
    EXPECT_NEAR(ha.fy[j], -hb.fy[j], kCancelRel * pull + kRoundOffRel * scale) << j;
  }
  // Through the whole evaluation: the inertial 4/Rev harmonics flip, the aerodynamic ones do not move.
  const PerformanceResult rb = behind_model.evaluate(), ra = ahead_model.evaluate();
  const double four = named(rb, "inertial").ctx[3].amplitude;
  EXPECT_NEAR(named(ra, "inertial").ctx[3].sine, -named(rb, "inertial").ctx[3].sine, kRoundOffRel * four);
  EXPECT_NEAR(named(ra, "inertial").cty[3].cosine, -named(rb, "inertial").cty[3].cosine, kRoundOffRel * four);
  EXPECT_EQ(named(ra, "aerodynamic").ctx[3].sine, named(rb, "aerodynamic").ctx[3].sine);
}

}  // namespace
}  // namespace cyclo::rotor
