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
#include "cyclo/rotor/separation.h"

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
  // The closed form (0 revolutions) and the march agree to round-off here too.
  PerformanceCase marched = l.table;
  marched.model.dynamic_stall.closed_form = false;
  const PerformanceResult m = RotorModel(marched).evaluate();
  EXPECT_GE(m.aerodynamics.revolutions, 2);
  expect_same_rotor(t, m, kRoundOff);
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


struct Option {
  std::string name;
  std::string aerodynamics;
  DynamicStallFormulation formulation = DynamicStallFormulation::hgm;
  SeparationConstruction f_st = SeparationConstruction::monotone;
  TableAngle angle = TableAngle::kVirtualCamber;
};

std::vector<Option> every_option() {
  std::vector<Option> o;
  for (auto angle : {TableAngle::kVirtualCamber, TableAngle::kThreeQuarterChord}) {
    const std::string a = angle == TableAngle::kVirtualCamber ? " virtual_camber" : " three_quarter_chord";
    o.push_back({"quasi_steady_table" + a, "quasi_steady_table", {}, {}, angle});
    for (auto form : {DynamicStallFormulation::hgm, DynamicStallFormulation::hgm_vortex, DynamicStallFormulation::oye})
      for (auto f : {SeparationConstruction::monotone, SeparationConstruction::openfast})
        o.push_back({std::string("dynamic_stall ") + to_string(form) + " " + to_string(f) + a, "dynamic_stall", form, f, angle});
  }
  return o;
}

PerformanceCase with(const Option& o, PerformanceCase c = default_case()) {
  c.model.aerodynamics = o.aerodynamics;
  c.model.dynamic_stall.formulation = o.formulation;
  c.model.dynamic_stall.f_st = o.f_st;
  c.model.table_angle = o.angle;
  return c;
}

TEST(TableModels, DefaultCaseUnderEveryOptionIsFinitePeriodicWithOnlyBladePassingHarmonics) {
  // Identical blades one quarter revolution apart: the hub sees only k Nb/Rev. The other harmonics are
  // round-off of the sums (1e-12 of the largest).
  constexpr double kOtherHarmonics = 1e-12;
  for (const Option& o : every_option()) {
    SCOPED_TRACE(o.name);
    PerformanceCase c = with(o);
    c.model.time_history = true;
    const PerformanceResult r = RotorModel(c).evaluate();
    EXPECT_TRUE(std::isfinite(r.mean.ct) && std::isfinite(r.mean.cp) && r.mean.ct > 0);
    EXPECT_TRUE(r.inflow.converged);
    EXPECT_TRUE(r.aerodynamics.converged);
    for (double z : r.vibration.z) EXPECT_TRUE(std::isfinite(z));
    if (o.aerodynamics == "dynamic_stall") {
      // hgm and oye: the closed form (no cutout blend at the default case); hgm_vortex marches.
      if (o.formulation == DynamicStallFormulation::hgm_vortex) EXPECT_GE(r.aerodynamics.revolutions, 2);
      else EXPECT_EQ(r.aerodynamics.revolutions, 0);
      EXPECT_LT(r.aerodynamics.periodicity_residual, c.model.dynamic_stall.periodic_tolerance);
    } else {
      EXPECT_EQ(r.aerodynamics.revolutions, 0);
    }
    double largest = 0.0;
    for (const auto* h : {&r.ctx, &r.cty})
      for (const Harmonic& x : *h) largest = std::max(largest, x.amplitude);
    for (const auto* h : {&r.ctx, &r.cty})
      for (const Harmonic& x : *h)
        if (x.n % c.rotor.blade_count != 0) EXPECT_LT(x.amplitude, kOtherHarmonics * largest) << "n = " << x.n;
    // Trace channels and the stall summary agree with each other.
    const std::vector<double>& f = channel(r.history, "f");
    int separated = 0;
    for (double v : f) {
      EXPECT_TRUE(v >= 0.0 && v <= 1.0);
      separated += v < StallSummary::kSeparatedBelow;
    }
    EXPECT_TRUE(r.aerodynamics.stall.available);
    EXPECT_DOUBLE_EQ(r.aerodynamics.stall.separated_fraction, static_cast<double>(separated) / f.size());
    EXPECT_EQ(r.aerodynamics.stall.ranges_rad.empty(), separated == 0);
    double peak = 0.0;
    for (double a : r.history.alpha_rad) peak = std::max(peak, std::abs(a));
    EXPECT_DOUBLE_EQ(r.aerodynamics.stall.peak_alpha_rad, peak);
    for (const char* name : {"alpha_table", "cl_circulatory", "cl_separated", "cl_vortex", "reynolds"})
      EXPECT_EQ(channel(r.history, name).size(), f.size()) << name;
    // The local Reynolds number is rho V c / mu.
    const std::vector<double>& re = channel(r.history, "reynolds");
    const double k = r.density_kg_m3 * c.rotor.chord_m / c.air.viscosity_pa_s;
    for (std::size_t j = 0; j < re.size(); j += 37) EXPECT_NEAR(re[j], k * r.history.speed_m_s[j], 1e-9 * re[j]);
  }
}

TEST(TableModels, ClosedFormPeriodicStateGivesTheMarchedAnswer) {
  // The closed-form periodic state (DynamicStallSettings::closed_form, hgm and oye) against the march it
  // replaces, at the default case and with a 3/Rev input of 3 deg (every dynamic-stall option with f_st
  // monotone and openfast, both table angles). The march stops when no sample's C_L, C_D or C_M changes by
  // more than periodic_tolerance (1e-9) between revolutions, which bounds a hub harmonic's change by 2e-9 in
  // C_T units (the README's model section: blade force per C_L at most 0.2 of the reference, 4 blades, 2 for
  // a Fourier coefficient); the closed form is the march's own fixed point, so the two revolutions differ by
  // less than that. The inflow fixed point then takes the same iterations (checked) and its map contracts, so
  // the converged C_T, 4/Rev amplitudes and z agree within that bound too; the inflow tolerance (1e-4) does
  // not enter, since both stop on the same iterate. Measured: ~1e-15.
  constexpr double kPeriodicBound = 2e-9;
  for (const Option& o : every_option()) {
    if (o.aerodynamics != "dynamic_stall" || o.formulation == DynamicStallFormulation::hgm_vortex) continue;
    for (double amplitude_deg : {0.0, 3.0}) {
      SCOPED_TRACE(o.name + " 3/Rev " + std::to_string(amplitude_deg) + " deg");
      PerformanceCase c = with(o);
      if (amplitude_deg > 0.0)
        c.harmonics = {HarmonicInput{3, amplitude_deg * kRadPerDeg * std::cos(0.5), amplitude_deg * kRadPerDeg * std::sin(0.5)}};
      const PerformanceResult closed = RotorModel(c).evaluate();
      c.model.dynamic_stall.closed_form = false;
      const PerformanceResult marched = RotorModel(c).evaluate();
      EXPECT_EQ(closed.aerodynamics.revolutions, 0);
      EXPECT_GE(marched.aerodynamics.revolutions, 2);
      EXPECT_TRUE(marched.aerodynamics.converged);
      EXPECT_EQ(closed.inflow.iterations, marched.inflow.iterations);
      EXPECT_NEAR(closed.mean.ct, marched.mean.ct, kPeriodicBound);
      EXPECT_NEAR(closed.mean.cp, marched.mean.cp, kPeriodicBound);
      ASSERT_EQ(closed.ctx.size(), marched.ctx.size());
      int blade_passing = 0;
      for (std::size_t i = 0; i < closed.ctx.size(); ++i) {
        if (closed.ctx[i].n != c.rotor.blade_count) continue;
        ++blade_passing;
        EXPECT_NEAR(closed.ctx[i].amplitude, marched.ctx[i].amplitude, kPeriodicBound);
        EXPECT_NEAR(closed.cty[i].amplitude, marched.cty[i].amplitude, kPeriodicBound);
      }
      EXPECT_EQ(blade_passing, 1);
      ASSERT_EQ(closed.vibration.z.size(), marched.vibration.z.size());
      EXPECT_LT(max_abs_diff(closed.vibration.z, marched.vibration.z), kPeriodicBound);
      std::printf("[ closed   ] %s, 3/Rev %.0f deg: C_T %.1e, z %.1e from the march (%d revolutions)\n", o.name.c_str(),
                  amplitude_deg, std::abs(closed.mean.ct - marched.mean.ct),
                  max_abs_diff(closed.vibration.z, marched.vibration.z), marched.aerodynamics.revolutions);
    }
  }
}

TEST(TableModels, AtAFixedReynoldsNumberTheCoefficientsDoNotDependOnRpm) {
  // Every term is made dimensionless with omega R (time constants in semichords), so with the table read at
  // one Re the rotor's coefficients are the same at every rpm, to the inflow fixed point's round-off.
  constexpr double kRpmIndependence = 1e-9;
  for (const Option& o : {every_option()[0], every_option()[1], every_option()[3], every_option()[5]}) {
    SCOPED_TRACE(o.name);
    PerformanceCase c = with(o);
    c.rotor.aerofoil_reynolds = 3e4;
    const PerformanceResult a = RotorModel(c).evaluate();
    c.rpm = 900.0;
    const PerformanceResult b = RotorModel(c).evaluate();
    EXPECT_NEAR(b.mean.ct, a.mean.ct, kRpmIndependence * a.mean.ct);
    EXPECT_NEAR(b.mean.cp, a.mean.cp, kRpmIndependence * a.mean.cp);
  }
}

TEST(TableModels, ThrustChangesWithRpmAsTheTablesReynoldsDependenceImplies) {
  // With the local Re, raising the rpm raises every sample's Re by the same factor. The direction C_T takes
  // must be the one the tables give at one rpm when the Re they are read at is raised by that factor
  // (fixed-Re runs at the revolution's mean Re, and 1.5 times it). Not hgm_vortex with the monotone f_st: it
  // leaves out the 20,000 table (separation.h), so every Re below 40,000 reads the 40,000 table.
  for (const Option& o : {every_option()[0], every_option()[1], every_option()[5]}) {
    SCOPED_TRACE(o.name);
    PerformanceCase c = with(o);
    c.model.time_history = true;
    const PerformanceResult at600 = RotorModel(c).evaluate();
    const std::vector<double>& re = channel(at600.history, "reynolds");
    double mean_re = 0.0;
    for (double x : re) mean_re += x / re.size();
    c.model.time_history = false;
    c.rpm = 900.0;
    const PerformanceResult at900 = RotorModel(c).evaluate();
    c.rpm = 600.0;
    c.rotor.aerofoil_reynolds = mean_re;
    const double fixed_low = RotorModel(c).evaluate().mean.ct;
    c.rotor.aerofoil_reynolds = 1.5 * mean_re;
    const double fixed_high = RotorModel(c).evaluate().mean.ct;
    const double local = at900.mean.ct - at600.mean.ct, fixed = fixed_high - fixed_low;
    std::printf("[ re       ] %s: C_T %.5f -> %.5f (600 -> 900 rpm); fixed Re %.0f -> %.0f: %.5f -> %.5f\n",
                o.name.c_str(), at600.mean.ct, at900.mean.ct, mean_re, 1.5 * mean_re, fixed_low, fixed_high);
    EXPECT_GT(std::abs(local), 1e-3 * at600.mean.ct);  // rpm independence is not expected with tables
    EXPECT_GT(std::abs(fixed), 1e-3 * at600.mean.ct);
    EXPECT_EQ(local > 0, fixed > 0);
  }
}

TEST(TableModels, EachAerofoilGetsItsOwnDerivedTables) {
  // The derived tables are shared while a model holds them (table_support.h). One aerofoil after another,
  // the first released before the second is made (its memory may be reused): each rotor must be the
  // "attached" rotor of its own lift slope (invariant 8), not the other's.
  for (double a0 : {5.2, 4.0, 6.1}) {
    SCOPED_TRACE(a0);
    LinearLimit l = linear_limit("quasi_steady_table", TableAngle::kThreeQuarterChord, 0.05);
    l.attached.rotor.lift_slope_2d_per_rad = a0;
    const RotorGeometry& g = l.attached.rotor;
    const double s = g.lift_slope_3d_per_rad() / a0;
    l.table.rotor.aerofoil = linear_table(a0, g.drag_d0, 0.05 / s);
    l.table.rotor.lift_slope_2d_per_rad = a0;
    const RotorModel held(l.table);  // a model holding the tables while a second one is built
    expect_same_rotor(RotorModel(l.table).evaluate(), RotorModel(l.attached).evaluate(), kRoundOff);
    expect_same_rotor(held.evaluate(), RotorModel(l.attached).evaluate(), kRoundOff);
  }
}

TEST(TableModels, BadSettingsNameTheField) {
  auto why = [](const PerformanceCase& c) {
    try {
      RotorModel m(c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  PerformanceCase c = default_case();
  c.model.aerodynamics = "dynamic_stall";
  c.model.dynamic_stall.t_f0 = 0.0;
  EXPECT_NE(why(c).find("model.dynamic_stall.T_f0"), std::string::npos) << why(c);
  c.model.dynamic_stall.t_f0 = 3.0;
  c.model.dynamic_stall.t_vl = -1.0;
  EXPECT_NE(why(c).find("model.dynamic_stall.T_VL"), std::string::npos) << why(c);
  c.model.dynamic_stall.t_vl = 11.0;
  c.rotor.aerofoil_reynolds = -5.0;
  EXPECT_NE(why(c).find("rotor.aerofoil_reynolds"), std::string::npos) << why(c);
  c.rotor.aerofoil_reynolds.reset();
  Aerofoil bad = *linear_table(5.2, 0.03, 0.1);
  std::swap(bad.polars[0].alpha_deg[3], bad.polars[0].alpha_deg[4]);  // unsorted angles
  c.rotor.aerofoil = std::make_shared<const Aerofoil>(bad);
  EXPECT_NE(why(c).find("rotor.aerofoil"), std::string::npos) << why(c);
  EXPECT_EQ(why(default_case()), "");
}

}  // namespace
}  // namespace cyclo::rotor
