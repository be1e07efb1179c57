// The discrete-vortex rotor as the rotor model's aerodynamics "vortex" (src/aerodynamics/vortex.cc):
// RotorModel gives what run_vortex_rotor gives, on short coarse runs (120 steps of the march, 3
// revolutions).
#include <gtest/gtest.h>

#include <cmath>

#include "cyclo/rotor/model.h"
#include "cyclo/rotor/registry.h"
#include "cyclo/rotor/vortex/rotor.h"

namespace cyclo::rotor {
namespace {

// Interpolation and the chord-to-inertial turn are exact up to the order of the sums.
constexpr double kRoundOffRel = 1e-10;

PerformanceCase vortex_case(double amplitude_deg) {
  PerformanceCase c;
  c.eccentricity_m = EccentricLinkage(c.rotor).eccentricity_for_peak(amplitude_deg * kRadPerDeg);
  c.model.aerodynamics = "vortex";
  c.model.inflow = "none";
  c.model.steps_per_revolution = 240;
  c.model.vortex.steps_per_revolution = 120;
  c.model.vortex.min_revolutions = c.model.vortex.max_revolutions = 3;
  c.model.vortex.average_revolutions = 1;
  return c;
}

vortex::VortexRotorOptions same_options(const PerformanceCase& c) {
  vortex::VortexRotorOptions o;
  o.steps_per_revolution = c.model.vortex.steps_per_revolution;
  o.min_revolutions = c.model.vortex.min_revolutions;
  o.max_revolutions = c.model.vortex.max_revolutions;
  o.average_revolutions = c.model.vortex.average_revolutions;
  return o;
}

TEST(VortexAerodynamics, RotorModelGivesTheVortexCoresLoads) {
  PerformanceCase c = vortex_case(30.0);
  c.model.time_history = true;
  const RotorModel model(c);
  EXPECT_FALSE(model.supports_exact_derivatives());
  const PerformanceResult r = model.evaluate();
  // The march fed the kinematics table's own pitch, every second sample (the flow at 30 deg is
  // chaotic, so a pitch that differs in the last bit, e.g. from the schedule directly, would give
  // other loads after a few revolutions).
  const auto kin = model.kinematics<double>({});
  const double omega = c.omega_rad_s();
  const vortex::VortexRotorResult v = vortex::run_vortex_rotor(
      c.rotor, c.air, c.rpm,
      [&](int q, int j) {
        const auto& k = kin.grids[q][2 * j];  // every blade on its own grid (every_blade)
        return PitchState<double>{std::atan2(k.sin_theta, k.cos_theta), k.dtheta_rad_s / omega, 0.0};
      },
      same_options(c));
  const double scale = v.mean.ct;
  // The mean is the trigonometric interpolant's constant term: the coarse series' mean.
  EXPECT_NEAR(r.mean.ctx, v.mean.ctx, kRoundOffRel * scale);
  EXPECT_NEAR(r.mean.cty, v.mean.cty, kRoundOffRel * scale);
  // Harmonics below half the march's step count are those of the march.
  for (int n : {4, 8, 12, 16}) {
    EXPECT_NEAR(r.ctx[n - 1].sine, v.ctx[n - 1].sine, kRoundOffRel * scale) << n;
    EXPECT_NEAR(r.cty[n - 1].cosine, v.cty[n - 1].cosine, kRoundOffRel * scale) << n;
  }
  for (std::size_t i = 0; i < r.vibration.z.size(); ++i)
    EXPECT_NEAR(r.vibration.z[i], v.vibration.z[i], kRoundOffRel * scale) << r.vibration.labels[i];
  // The interpolant passes through the march's samples (every second sample of the 240-step grid).
  ASSERT_EQ(r.history.blade_fx_n.size(), 240u);
  for (int j = 0; j < 120; j += 7) {
    EXPECT_NEAR(r.history.blade_fx_n[2 * j], v.blades[0].fx_n[j], kRoundOffRel * 10 * scale) << j;
    EXPECT_NEAR(r.history.hub_fy_n[2 * j], v.hub.fy_n[j], kRoundOffRel * 10 * scale) << j;
  }
  // The shaft power counts R f_t (MODEL 4.3), the pitching moments not; the vortex core's own torque
  // adds them, so the two powers differ by exactly the moments' mean: mean of -omega sum_q (-M_q).
  double moment = 0.0;
  for (const auto& b : v.blades)
    for (double m : b.moment_n_m) moment += m / b.moment_n_m.size();
  EXPECT_NEAR(r.mean.aero_power_w, v.mean.aero_power_w - r.omega_rad_s * moment,
              kRoundOffRel * 10 * std::abs(v.mean.aero_power_w));
  // Every blade is its own (the march is not exactly periodic): the hub is the sum of the four.
  for (std::size_t q = 0; q < model.layout().grids.size(); ++q) EXPECT_TRUE(model.layout().computed(q)) << q;
  // The aerodynamics statistics are the march's.
  EXPECT_EQ(r.aerodynamics.revolutions, 3);
  EXPECT_EQ(r.aerodynamics.periodicity_residual, v.convergence.last_change);
  // Blade 1's channels: every one finite, one value per sample; "lev" flags some shedding at 30 deg.
  for (const char* name : {"alpha", "speed", "cl", "cd", "alpha_e", "lesp", "lev"}) {
    const TraceChannel* ch = nullptr;
    for (const auto& t : r.history.channels)
      if (t.name == name) ch = &t;
    ASSERT_NE(ch, nullptr) << name;
    ASSERT_EQ(ch->values.size(), 240u) << name;
    for (double x : ch->values) ASSERT_TRUE(std::isfinite(x)) << name;
  }
}

TEST(VortexAerodynamics, DefaultsAreTheVortexModulesOwn) {
  EXPECT_EQ(VortexModelOptions{}.lesp_critical, vortex::kNaca0018LespCritical);
}

TEST(VortexAerodynamics, OwnsTheInflowAndRefusesAnother) {
  PerformanceCase c = vortex_case(10.0);
  c.model.inflow = "uniform";
  try {
    RotorModel m(c);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inflow model must be \"none\", got \"uniform\""), std::string::npos) << e.what();
  }
  EXPECT_TRUE(model_registry().aerodynamics("vortex")->owns_inflow);
  EXPECT_FALSE(model_registry().aerodynamics("attached")->owns_inflow);
}

TEST(VortexAerodynamics, RejectsAGridThatIsNotAMultipleAndBadOptions) {
  PerformanceCase c = vortex_case(10.0);
  c.model.steps_per_revolution = 250;
  try {
    RotorModel m(c);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("multiple of the vortex steps per revolution (120)"), std::string::npos)
        << e.what();
  }
  c = vortex_case(10.0);
  c.model.vortex.max_revolutions = 2;
  try {
    RotorModel m(c);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vortex: maximum revolutions"), std::string::npos) << e.what();
  }
  c = vortex_case(10.0);
  c.model.vortex.periodicity = "often";
  std::string why;
  EXPECT_FALSE(c.model.vortex.IsValid(&why));
  EXPECT_NE(why.find("periodicity must be \"change\" or \"standard_error\", got \"often\""), std::string::npos)
      << why;
  c.model.vortex.periodicity = "standard_error";
  c.model.vortex.transient_revolutions = 1;  // max 3 revolutions: 1 + 3 needed
  EXPECT_FALSE(c.model.vortex.IsValid(&why));
  EXPECT_NE(why.find("transient revolutions + 3"), std::string::npos) << why;
  c.model.vortex.transient_revolutions = 0;
  EXPECT_TRUE(c.model.vortex.IsValid(&why)) << why;
}

TEST(NoInflow, IsStillAirWithNoUnknowns) {
  // "none" with the attached model: the kernel at zero inflow, solved in one revolution.
  PerformanceCase c;
  c.eccentricity_m = EccentricLinkage(c.rotor).eccentricity_for_peak(20.0 * kRadPerDeg);
  c.model.inflow = "none";
  const RotorModel m(c);
  const PerformanceResult r = m.evaluate();
  EXPECT_TRUE(r.inflow.converged);
  EXPECT_EQ(r.inflow.iterations, 1);
  EXPECT_TRUE(r.inflow.state.empty());
  const HubRevolution<double> still = m.revolution<double>(m.kinematics<double>({}), 0.0, 0.0);
  EXPECT_EQ(r.mean.fx_n, still.mean_fx);
  EXPECT_EQ(r.mean.fy_n, still.mean_fy);
  EXPECT_TRUE(m.supports_exact_derivatives());
}

}  // namespace
}  // namespace cyclo::rotor
