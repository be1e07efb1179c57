// The table aerodynamics models in the rotor: "quasi_steady_table" and "dynamic_stall" (MODEL 11.1, 11.2,
// 11.6 invariants 8 and 9 at rotor level; the stand-alone oracle comparisons of invariant 10 are in
// dynamic_stall_test.cc).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <memory>
#include <string>

#include "cyclo/rotor/aerofoil.h"
#include "cyclo/rotor/aerofoil_io.h"
#include "cyclo/rotor/model.h"

namespace cyclo::rotor {
namespace {

// Round-off: the table models compute the same quantities as "attached" by other operations (a table
// interpolation of a straight line, a lifting-line scale and its inverse, the dynamic-stall states' own
// recursions); measured differences are ~1e-15 relative per sample, amplified a little by the inflow fixed
// point. 1e-10 leaves room for that and is far below any modelling difference.
constexpr double kRoundOff = 1e-10;

PerformanceCase default_case() {
  PerformanceCase c;
  c.eccentricity_m = EccentricLinkage(c.rotor).eccentricity_for_peak(40.0 * kRadPerDeg);
  return c;
}

// A straight-line table over the full circle: C_L = a0 alpha, C_D = d0 + d1 |alpha|, C_M = 0 (every 5 deg:
// linear interpolation of a straight line is exact, and |alpha| has its kink at a table angle).
std::shared_ptr<const Aerofoil> linear_table(double a0, double d0, double d1) {
  Aerofoil a;
  a.name = "linear";
  AerofoilPolar p;
  p.reynolds = 3e4;
  for (int deg = -180; deg <= 180; deg += 5) {
    const double al = deg * kRadPerDeg;
    p.alpha_deg.push_back(deg);
    p.cl.push_back(a0 * al);
    p.cd.push_back(d0 + d1 * std::abs(al));
    p.cm.push_back(0.0);
  }
  a.polars.push_back(p);
  return std::make_shared<const Aerofoil>(a);
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}
double max_abs(const std::vector<double>& a) {
  double d = 0.0;
  for (double x : a) d = std::max(d, std::abs(x));
  return d;
}

const std::vector<double>& channel(const TimeHistory& h, const std::string& name) {
  for (const auto& c : h.channels)
    if (c.name == name) return c.values;
  throw std::runtime_error("no channel " + name);
}

// Compares everything the rotor reports: mean loads, vibration vector and the time history's C_L, C_D.
void expect_same_rotor(const PerformanceResult& a, const PerformanceResult& b, double tol) {
  EXPECT_NEAR(a.mean.ct, b.mean.ct, tol * b.mean.ct);
  EXPECT_NEAR(a.mean.cp, b.mean.cp, tol * b.mean.cp);
  EXPECT_NEAR(a.inflow.velocity_m_s, b.inflow.velocity_m_s, tol * b.inflow.velocity_m_s);
  ASSERT_EQ(a.vibration.z.size(), b.vibration.z.size());
  for (std::size_t i = 0; i < a.vibration.z.size(); ++i)
    EXPECT_NEAR(a.vibration.z[i], b.vibration.z[i], tol * b.vibration.v) << a.vibration.labels[i];
  EXPECT_LT(max_abs_diff(a.history.cl, b.history.cl), tol * max_abs(b.history.cl));
  EXPECT_LT(max_abs_diff(a.history.cd, b.history.cd), tol * max_abs(b.history.cd));
}

struct LinearLimit {
  PerformanceCase attached, table;
};

// "attached" with C_D = d0 + d1 |alpha_E| and the equivalent straight-line table. The table is 2D: read
// at s alpha_E with s = a / a0 (lifting line), so its |alpha| coefficient is d1 / s.
LinearLimit linear_limit(const std::string& model, TableAngle angle, double d1) {
  LinearLimit l;
  l.attached = default_case();
  l.attached.rotor.drag_d1 = d1;
  l.attached.rotor.drag_d2 = 0.0;
  l.attached.model.time_history = true;
  const RotorGeometry& g = l.attached.rotor;
  const double s = g.lift_slope_3d_per_rad() / g.lift_slope_2d_per_rad;
  l.table = l.attached;
  l.table.rotor.aerofoil = linear_table(g.lift_slope_2d_per_rad, g.drag_d0, d1 / s);
  l.table.model.aerodynamics = model;
  l.table.model.table_angle = angle;
  l.table.model.dynamic_stall.hold_attached = true;
  l.table.model.dynamic_stall.unsteady_drag = false;
  return l;
}

// Virtual camber reads the table without the curvature part, so the drag differs from section 4's (read at
// the whole angle) unless C_D does not depend on the angle, and a table with a constant C_D has no attached
// range (OpenFAST's rule). So under virtual camber the lift is compared, per sample, at one prescribed
// inflow; the three-quarter-chord lookup is compared in full.
void expect_same_lift_at_fixed_inflow(const PerformanceCase& attached, const PerformanceCase& table) {
  const RotorModel a(attached), t(table);
  const auto kin = a.kinematics<double>(attached.harmonics);
  const PerformanceResult ra = a.evaluate();
  AirField<double> air;
  a.inflow_model<double>().air_velocity(ra.inflow.state, a.layout(), &air);
  TimeHistory ha, ht;
  a.loads<double>(kin, air, &ha);
  t.loads<double>(kin, air, &ht);
  ASSERT_EQ(ha.cl.size(), ht.cl.size());
  EXPECT_LT(max_abs_diff(ht.cl, ha.cl), kRoundOff * max_abs(ha.cl));
  EXPECT_LT(max_abs_diff(channel(ht, "alpha_e"), ha.alpha_e_rad), kRoundOff * max_abs(ha.alpha_e_rad));
}

TEST(TableModels, Invariant8QuasiSteadyLinearTableIsAttached) {
  const LinearLimit l = linear_limit("quasi_steady_table", TableAngle::kThreeQuarterChord, 0.05);
  expect_same_rotor(RotorModel(l.table).evaluate(), RotorModel(l.attached).evaluate(), kRoundOff);
  const LinearLimit v = linear_limit("quasi_steady_table", TableAngle::kVirtualCamber, 0.05);
  expect_same_lift_at_fixed_inflow(v.attached, v.table);
}

TEST(TableModels, Invariant8QuasiSteadyLinearTableIsAttachedWithoutLagOrApparentMass) {
  LinearLimit l = linear_limit("quasi_steady_table", TableAngle::kThreeQuarterChord, 0.05);
  for (PerformanceCase* c : {&l.attached, &l.table}) c->model.aero = AeroModel::kQuasiSteady, c->model.apparent_mass = false;
  expect_same_rotor(RotorModel(l.table).evaluate(), RotorModel(l.attached).evaluate(), kRoundOff);
}

TEST(TableModels, Invariant8DynamicStallHeldAttachedIsAttached) {
  // hgm with f held at 1, its drag terms off (C_D = the table's at alpha_E), MODEL 4.2's Wagner
  // coefficients: section 4 (the hgm C_M term -pi/2 Tu omega is a moment, not in the hub force).
  const LinearLimit l = linear_limit("dynamic_stall", TableAngle::kThreeQuarterChord, 0.05);
  const PerformanceResult t = RotorModel(l.table).evaluate();
  expect_same_rotor(t, RotorModel(l.attached).evaluate(), kRoundOff);
  EXPECT_TRUE(t.aerodynamics.converged);
  EXPECT_GE(t.aerodynamics.revolutions, 2);
  const LinearLimit v = linear_limit("dynamic_stall", TableAngle::kVirtualCamber, 0.05);
  expect_same_lift_at_fixed_inflow(v.attached, v.table);
}

TEST(TableModels, Invariant9SlowSectionFollowsTheTable) {
  // MODEL 11.6 invariant 9 at rotor level: a chord of 20 um on the 100 mm radius makes the reduced frequency
  // of the pitch schedule c / (2 R) = 1e-4 (k <= 0.001), so the separation lag and the shed wake have no time
  // to act, and 16384 steps a revolution take 3.8 semichords each. Dynamic stall must then give the
  // quasi-steady table's C_L within 1 % of C_L,max at every sample. Re is fixed at a table's (40,000) so
  // both read the same table. k = 1e-4 as in the stand-alone test (dynamic_stall_test.cc): at 1e-3 the lag
  // of the states times this table's steep stall drop is a few per cent. hgm_vortex is left to that test,
  // which allows for its C_d0 sin(alpha) cos(alpha) difference from the table.
  constexpr double kInvariant9 = 0.01;
  PerformanceCase c = default_case();
  c.rotor.chord_m = 2e-5;
  c.eccentricity_m = EccentricLinkage(c.rotor).eccentricity_for_peak(40.0 * kRadPerDeg);
  c.rotor.aerofoil_reynolds = 4e4;
  c.model.steps_per_revolution = 16384;
  c.model.time_history = true;
  double cl_max = 0.0;
  for (std::size_t i = 0; i < default_aerofoil().polars.size(); ++i)
    if (default_aerofoil().polars[i].reynolds == 4e4) cl_max = polar_properties(default_aerofoil().polars[i]).cl_max;
  ASSERT_GT(cl_max, 0.3);
  c.model.aerodynamics = "quasi_steady_table";
  const PerformanceResult qs = RotorModel(c).evaluate();
  for (auto form : {DynamicStallFormulation::hgm, DynamicStallFormulation::oye}) {
    SCOPED_TRACE(static_cast<int>(form));
    c.model.aerodynamics = "dynamic_stall";
    c.model.dynamic_stall.formulation = form;
    const PerformanceResult ds = RotorModel(c).evaluate();
    EXPECT_LT(max_abs_diff(ds.history.cl, qs.history.cl), kInvariant9 * cl_max);
    std::printf("[ static   ] rotor, k = 1e-4: %s %.2f %% of C_L,max\n", form == DynamicStallFormulation::hgm ? "hgm" : "oye",
                100.0 * max_abs_diff(ds.history.cl, qs.history.cl) / cl_max);
    // The blade does stall: the comparison covers separated samples, not only attached ones.
    EXPECT_GT(ds.aerodynamics.stall.separated_fraction, 0.2);
  }
}

}  // namespace
}  // namespace cyclo::rotor
