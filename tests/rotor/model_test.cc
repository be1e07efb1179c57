#include "cyclo/rotor/model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace cyclo::rotor {
namespace {

// MODEL 10.3: harmonics that identical blades cancel must vanish to round-off.
constexpr double kNonBladePassRel = 1e-10;
// MODEL 10.4: no Reynolds dependence, so coefficients are rpm-independent; the contract allows 1 %.
constexpr double kRpmIndependenceRel = 0.01;

PerformanceCase bath(double amplitude_deg = 40.0, double rpm = 600.0) {
  PerformanceCase c;
  c.rpm = rpm;
  c.eccentricity_m = amplitude_deg > 0 ? EccentricLinkage(c.rotor).eccentricity_for_peak(amplitude_deg * kRadPerDeg) : 0;
  return c;
}

double largest(const std::vector<Harmonic>& hs) {
  double m = 0;
  for (const auto& h : hs) m = std::max(m, h.amplitude);
  return m;
}

void expect_only_blade_passage(const PerformanceResult& r, int nb, const std::string& what) {
  const double top = std::max({largest(r.ctx), largest(r.cty), largest(r.cq)});
  ASSERT_GT(top, 0.0);
  for (const auto* series : {&r.ctx, &r.cty, &r.cq}) {
    for (const auto& h : *series) {
      if (h.n % nb == 0) continue;
      EXPECT_LT(h.amplitude, kNonBladePassRel * top) << what << ": harmonic " << h.n;
    }
  }
}

// The three-series DFT the result's harmonics use is fourier() of each series, to the bit.
TEST(Model, FusedThreeSeriesTransformIsTheSingleSeriesOneExactly) {
  const std::size_t n = 360;
  std::vector<double> x(n), y(n), q(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double p = 2.0 * kPi * double(j) / double(n);
    x[j] = std::sin(4 * p + 0.3) + 0.1 * std::cos(11 * p) + 1e-3 * double(j % 7);
    y[j] = std::exp(std::cos(p)) - 0.2 * std::sin(8 * p);
    q[j] = double((j * 37) % 101) / 101.0;
  }
  const TrigTable table(n);
  std::vector<Harmonic> hx, hy, hq;
  fourier3(x, y, q, 16, table, &hx, &hy, &hq);
  for (auto [series, fused] : {std::pair{&x, &hx}, std::pair{&y, &hy}, std::pair{&q, &hq}}) {
    const std::vector<Harmonic> one = fourier(*series, 16, table);
    ASSERT_EQ(fused->size(), one.size());
    for (std::size_t k = 0; k < one.size(); ++k) {
      EXPECT_EQ((*fused)[k].n, one[k].n);
      EXPECT_EQ((*fused)[k].sine, one[k].sine);
      EXPECT_EQ((*fused)[k].cosine, one[k].cosine);
      EXPECT_EQ((*fused)[k].amplitude, one[k].amplitude);
      EXPECT_EQ((*fused)[k].phase_rad, one[k].phase_rad);
    }
  }
  EXPECT_THROW(fourier3(x, std::vector<double>(n - 1), q, 16, table, &hx, &hy, &hq), std::invalid_argument);
}

TEST(Model, ZeroEccentricityGivesZeroPitchAndZeroThrust) {
  // MODEL 10.2. With theta = 0 the symmetric blade still sees the virtual incidence -atan(d/R),
  // but it is the same at every azimuth, so the hub force averages to zero.
  const PerformanceResult r = RotorModel(bath(0.0)).evaluate();
  EXPECT_NEAR(r.peak.value_rad, 0.0, 1e-15);
  EXPECT_NEAR(r.trough.value_rad, 0.0, 1e-15);
  EXPECT_LT(r.mean.thrust_n, 1e-12);
  EXPECT_LT(r.mean.ct, 1e-12);
  EXPECT_EQ(r.inflow.velocity_m_s, 0.0);
  EXPECT_TRUE(r.inflow.converged);
  EXPECT_GT(r.mean.power_w, 0.0);  // profile drag still costs power
}

TEST(Model, HubLoadsHoldOnlyBladePassageHarmonics) {
  // MODEL 10.3, baseline and with HHC at a non-blade-passage harmonic.
  expect_only_blade_passage(RotorModel(bath()).evaluate(), 4, "baseline");
  PerformanceCase c = bath();
  c.harmonics = {harmonic_from_polar(3, 3 * kRadPerDeg, 0.2), harmonic_from_polar(5, 1 * kRadPerDeg, 0.1)};
  expect_only_blade_passage(RotorModel(c).evaluate(), 4, "hhc 3+5");
}

TEST(Model, BladePassageHoldsWhenBladesDoNotShareTheGrid) {
  // 362 steps with 4 blades: blades 2 and 4 sit half a step off blade 1's grid, so they are computed
  // on their own grids rather than by shifting blade 1's history. The cancellation is then only as
  // good as the time discretisation; it must still be tiny.
  PerformanceCase c = bath();
  c.model.steps_per_revolution = 362;
  const PerformanceResult r = RotorModel(c).evaluate();
  const double top = largest(r.ctx);
  for (const auto& h : r.ctx) {
    if (h.n % 2 != 0) {
      EXPECT_LT(h.amplitude, kNonBladePassRel * top) << h.n;  // blades 1,3 and 2,4 pair exactly
    } else if (h.n % 4 != 0) {
      EXPECT_LT(h.amplitude, 1e-3 * top) << h.n;
    }
  }
  // Three blades on 360 steps use the shift path.
  PerformanceCase c3 = bath();
  c3.rotor.blade_count = 3;
  expect_only_blade_passage(RotorModel(c3).evaluate(), 3, "three blades");
}

TEST(Model, CoefficientsAreIndependentOfRpm) {
  const PerformanceResult ref = RotorModel(bath(40, 600)).evaluate();
  for (double rpm : {300.0, 1000.0, 1500.0, 2000.0}) {
    const PerformanceResult r = RotorModel(bath(40, rpm)).evaluate();
    EXPECT_NEAR(r.mean.ct / ref.mean.ct, 1.0, kRpmIndependenceRel) << rpm;
    EXPECT_NEAR(r.mean.cp / ref.mean.cp, 1.0, kRpmIndependenceRel) << rpm;
    for (int n : {4, 8, 12}) {
      EXPECT_NEAR(r.ctx[n - 1].amplitude / ref.ctx[n - 1].amplitude, 1.0, kRpmIndependenceRel) << rpm << " n " << n;
      EXPECT_NEAR(r.cty[n - 1].amplitude / ref.cty[n - 1].amplitude, 1.0, kRpmIndependenceRel) << rpm << " n " << n;
      EXPECT_NEAR(r.cq[n - 1].amplitude / ref.cq[n - 1].amplitude, 1.0, kRpmIndependenceRel) << rpm << " n " << n;
    }
  }
}

TEST(Model, InflowSatisfiesMomentumAtConvergence) {
  PerformanceCase c = bath();
  const RotorModel model(c);
  const PerformanceResult r = model.evaluate();
  ASSERT_TRUE(r.inflow.converged);
  const double momentum = c.model.inflow_factor *
                          std::sqrt(r.mean.thrust_n / (2.0 * r.density_kg_m3 * c.rotor.planform_area_m2()));
  // Stopping rule: the fixed-point residual is below the tolerance, relative on V_i.
  EXPECT_NEAR(r.inflow.velocity_m_s / momentum, 1.0, c.model.inflow_tolerance);
  // The induced flow opposes the thrust.
  const double opposite = std::remainder(r.inflow.direction_rad - r.mean.thrust_direction_rad - kPi, 2 * kPi);
  EXPECT_LT(std::abs(opposite), c.model.inflow_tolerance);
  // A tighter tolerance moves the answer by about the tolerance, no more.
  PerformanceCase tight = c;
  tight.model.inflow_tolerance = 1e-10;
  const PerformanceResult t = RotorModel(tight).evaluate();
  EXPECT_NEAR(t.mean.ct / r.mean.ct, 1.0, 10 * c.model.inflow_tolerance);
  EXPECT_NEAR(t.inflow.velocity_m_s / momentum, 1.0, 10 * c.model.inflow_tolerance);
}

TEST(Model, InflowFactorScalesInducedVelocity) {
  PerformanceCase c = bath();
  c.model.inflow_factor = 1.2;
  c.model.inflow_tolerance = 1e-9;
  const PerformanceResult r = RotorModel(c).evaluate();
  const double momentum = 1.2 * std::sqrt(r.mean.thrust_n / (2.0 * r.density_kg_m3 * c.rotor.planform_area_m2()));
  EXPECT_NEAR(r.inflow.velocity_m_s / momentum, 1.0, 1e-8);
}

TEST(Model, ThrustVectoringRotatesMeanThrustByEccentricRotation) {
  PerformanceCase c = bath();
  c.model.inflow_tolerance = 1e-10;
  const PerformanceResult base = RotorModel(c).evaluate();
  for (double delta_deg : {30.0, -45.0, 90.0, 12.5}) {
    PerformanceCase v = c;
    v.eccentric_rotation_rad = delta_deg * kRadPerDeg;
    const PerformanceResult r = RotorModel(v).evaluate();
    const double turned = std::remainder(r.mean.thrust_direction_rad - base.mean.thrust_direction_rad, 2 * kPi);
    // Whole-degree rotations map the azimuth grid onto itself, so the rotation is exact to the
    // inflow tolerance; 12.5 deg falls between grid points (1 deg apart): discretisation error.
    const double tol = std::fmod(delta_deg, 1.0) == 0.0 ? 1e-8 : 1e-3;
    EXPECT_NEAR(turned, delta_deg * kRadPerDeg, tol) << delta_deg;
    EXPECT_NEAR(r.mean.thrust_n / base.mean.thrust_n, 1.0, tol) << delta_deg;
    EXPECT_NEAR(r.mean.power_w / base.mean.power_w, 1.0, tol) << delta_deg;
  }
}

TEST(Model, DefaultCaseIsPhysicallySensible) {
  const PerformanceResult r = RotorModel(bath()).evaluate();
  EXPECT_TRUE(r.inflow.converged);
  EXPECT_GT(r.mean.ct, 0.0);
  EXPECT_GT(r.mean.cp, 0.0);
  // MODEL 1: with the default schedule the mean thrust points towards +Y.
  EXPECT_GT(r.mean.cty, 0.0);
  EXPECT_LT(std::abs(r.mean.thrust_direction_rad - kPi / 2), 30 * kRadPerDeg);
  EXPECT_NEAR(r.mean.power_loading_n_per_w, r.mean.thrust_n / r.mean.power_w, 1e-15);
  EXPECT_EQ(r.vibration.z.size(), 16u);
  EXPECT_EQ(r.vibration.labels.front(), "ctx_s_4");
  EXPECT_EQ(r.vibration.labels[3], "cty_c_4");
  EXPECT_EQ(r.vibration.labels.back(), "cty_c_16");
  EXPECT_NEAR(r.vibration.z[0], r.ctx[3].sine, 1e-15);
  EXPECT_NEAR(r.vibration.z[3], r.cty[3].cosine, 1e-15);
  double j = 0;
  for (double z : r.vibration.z) j += z * z;
  EXPECT_NEAR(r.vibration.j, j, 1e-15);
  EXPECT_NEAR(r.vibration.v, std::sqrt(j), 1e-15);
}

TEST(Model, ShaftPowerEqualsTorqueTimesSpeedAndCqEqualsCp) {
  const PerformanceResult r = RotorModel(bath()).evaluate();
  EXPECT_NEAR(r.mean.power_w, r.mean.torque_n_m * r.omega_rad_s, 1e-12);
  EXPECT_NEAR(r.mean.cq, r.mean.cp, 1e-12);  // no end plates by default
}

TEST(Model, EndPlatePowerIsAddedOnlyWhenAsked) {
  PerformanceCase c = bath(40, 1000);
  const PerformanceResult off = RotorModel(c).evaluate();
  c.model.end_plates = true;
  const PerformanceResult on = RotorModel(c).evaluate();
  EXPECT_EQ(off.mean.end_plate_power_w, 0.0);
  EXPECT_GT(on.mean.end_plate_power_w, 0.0);
  EXPECT_NEAR(on.mean.power_w, off.mean.power_w + on.mean.end_plate_power_w, 1e-12);
  EXPECT_NEAR(on.mean.thrust_n, off.mean.thrust_n, 1e-12);  // friction power does not change the loads
}

TEST(Model, TimeHistoryReconstructsHarmonics) {
  PerformanceCase c = bath();
  c.model.time_history = true;
  const PerformanceResult r = RotorModel(c).evaluate();
  ASSERT_EQ(r.history.ctx.size(), 360u);
  ASSERT_EQ(r.history.cl.size(), 360u);
  // f(psi) = mean + sum amp cos(n psi - phase) reproduces the sampled hub force.
  for (int j = 0; j < 360; j += 17) {
    double f = r.mean.ctx;
    for (const auto& h : r.ctx) f += h.amplitude * std::cos(h.n * r.history.psi_rad[j] - h.phase_rad);
    EXPECT_NEAR(f, r.history.ctx[j], 1e-6 * r.mean.ct);  // harmonics above 16 are ~1e-7 of C_T
  }
  EXPECT_NEAR(r.history.theta_rad[0], PitchSchedule(EccentricLinkage(c.rotor), c.eccentricity_m, 0)(0.0).theta, 1e-15);
}

TEST(Model, StillAirVirtualIncidenceAtZeroPitch) {
  // MODEL 4.1: at theta = 0 in still air alpha = -atan(d / R).
  PerformanceCase c = bath(0.0);
  c.model.time_history = true;
  c.model.aero = AeroModel::kQuasiSteady;
  const PerformanceResult r = RotorModel(c).evaluate();
  const double d = (0.75 - 0.25) * 0.05;
  for (double a : r.history.alpha_rad) EXPECT_NEAR(a, -std::atan(d / 0.1), 1e-14);
}

TEST(Model, InflowConvergesOnThePhysicalBranchAtEveryAmplitude) {
  // Low pitch is the hard case for the inflow fixed point: the small thrust is dominated by the
  // drag-like crossflow force, so its direction swings with the inflow. A run-away iteration shows up
  // as no convergence, windmilling (negative power) or thrust far above its trend.
  double last_ct = 0.0;
  for (double amp : {0.5, 2.0, 5.0, 10.0, 20.0, 30.0, 40.0, 50.0, 56.0}) {
    const PerformanceResult r = RotorModel(bath(amp)).evaluate();
    EXPECT_TRUE(r.inflow.converged) << amp;
    EXPECT_GT(r.mean.power_w, 0.0) << amp;
    EXPECT_GT(r.mean.ct, last_ct) << amp;  // thrust grows with pitch over the attached-flow range
    last_ct = r.mean.ct;
    const double momentum = std::sqrt(r.mean.thrust_n / (2.0 * r.density_kg_m3 * 2 * 0.1 * 0.23));
    EXPECT_NEAR(r.inflow.velocity_m_s / momentum, 1.0, 1e-4) << amp;
  }
}

TEST(Model, WarmStartAgreesWithColdStart) {
  const RotorModel model(bath());
  const PerformanceResult cold = model.evaluate();
  const std::vector<HarmonicInput> hhc = {harmonic_from_polar(3, 2 * kRadPerDeg, 0.1)};
  const PerformanceResult a = model.evaluate(hhc), b = model.evaluate(hhc, &cold.inflow);
  EXPECT_NEAR(b.mean.ct / a.mean.ct, 1.0, 1e-3);
  EXPECT_NEAR(b.vibration.v / a.vibration.v, 1.0, 1e-3);
}

TEST(Model, InvalidCasesAreRejected) {
  PerformanceCase c = bath();
  c.rpm = 0;
  EXPECT_THROW(RotorModel{c}, std::invalid_argument);
  c = bath();
  c.model.steps_per_revolution = 30;  // below twice the 16/Rev analysed
  EXPECT_THROW(RotorModel{c}, std::invalid_argument);
  c = bath();
  c.eccentricity_m = 0.019;
  EXPECT_THROW(RotorModel{c}, GeometryError);
}

// The validation names the field by its path from the case, what was expected and what was given
// (cyclo/rotor/validation.h); RotorModel throws it as InvalidField.
TEST(Model, ValidationNamesTheFieldPath) {
  PerformanceCase c = bath();
  c.rotor.pitch_pin_chord_fraction = 0.2;  // ahead of the pitch axis at 0.25
  const Validation v = c.validate();
  ASSERT_TRUE(v);
  EXPECT_EQ(v->dotted(), "rotor.pitch_pin_chord_fraction");
  EXPECT_EQ(v->got, "0.2");
  EXPECT_NE(v->expected.find("> 0.25"), std::string::npos) << v->expected;
  try {
    RotorModel{c};
    FAIL() << "accepted a pin ahead of the pitch axis";
  } catch (const InvalidField& e) {
    EXPECT_EQ(e.issue().path, (std::vector<std::string>{"rotor", "pitch_pin_chord_fraction"}));
  }

  c = bath();
  c.rotor.pitch_inertia_kg_m2 = 1e-6;  // below m x_g^2 for the default blade
  c.rotor.blade_mass_kg = 0.04, c.rotor.cg_behind_pitch_axis_m = 0.02;
  ASSERT_TRUE(c.validate());
  EXPECT_EQ(c.validate()->dotted(), "rotor.pitch_inertia_kg_m2");

  c = bath();
  c.model.dynamic_stall.t_p = 0;
  ASSERT_TRUE(c.validate());
  EXPECT_EQ(c.validate()->dotted(), "model.dynamic_stall.t_p");

  c = bath();
  c.model.steps_per_revolution = 30;  // 2 x 16/Rev = 32 >= 30
  ASSERT_TRUE(c.validate());
  EXPECT_EQ(c.validate()->dotted(), "model.steps_per_revolution");
  EXPECT_EQ(c.validate()->got, "30");

  // A geometry alone: paths from it.
  RotorGeometry g;
  g.radius_m = -1;
  ASSERT_TRUE(g.validate());
  EXPECT_EQ(g.validate()->dotted(), "radius_m");
  EXPECT_FALSE(bath().validate());
}

}  // namespace
}  // namespace cyclo::rotor
