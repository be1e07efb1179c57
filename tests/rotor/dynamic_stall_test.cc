// Dynamic stall (MODEL 11.2; invariants 8, 9, 10 of MODEL 11.6): against OpenFAST v4.0.5's UnsteadyAero
// driver (tests/data/ua), the attached limit against indicial.cc, the quasi-static limit against the
// table, exact derivatives against central differences.
#include "cyclo/rotor/dynamic_stall.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "cyclo/rotor/aerofoil_io.h"
#include "cyclo/rotor/indicial.h"
#include "cyclo/rotor/rotor.h"
#include "stall_test_util.h"

namespace cyclo::rotor {
namespace {

using test::data_path;
using test::read_csv;
using test::slurp;

// MODEL 11.6 invariant 10: C_L within 0.05 and C_D within 0.03 of OpenFAST at every sample of the cycle.
constexpr double kInvariantCl = 0.05;
constexpr double kInvariantCd = 0.03;
// With OpenFAST's own integrator, step and inputs the periodic cycle should agree to round-off: the
// measured differences are below 1e-13; 1e-10 leaves room for compilers and libm.
constexpr double kSameIntegrator = 1e-10;
// Over the first cycles the RK4 start differs in how the inputs are interpolated inside a step
// (OpenFAST interpolates the velocity components): measured 2.4e-9.
constexpr double kStartTransient = 1e-7;

Aerofoil oracle_airfoil() { return parse_aerodyn(slurp(data_path("ua/naca0018_re040000.dat")), "naca0018_re040000.dat"); }

struct OracleCase {
  double mean_deg, amplitude_deg;
  int uamod;
  std::string file() const {
    char b[96];
    std::snprintf(b, sizeof b, "ua/sine_k0.1_mean%g_amp%g_uamod%d.csv", mean_deg, amplitude_deg, uamod);
    return b;
  }
  DynamicStallFormulation formulation() const {
    return uamod == 4 ? DynamicStallFormulation::hgm
                      : uamod == 5 ? DynamicStallFormulation::hgm_vortex : DynamicStallFormulation::oye;
  }
};

std::string case_name(const ::testing::TestParamInfo<OracleCase>& i) {
  char b[64];
  std::snprintf(b, sizeof b, "mean%g_amp%g_uamod%d", i.param.mean_deg, i.param.amplitude_deg, i.param.uamod);
  return b;
}

// The driver's case definition (the .dvr files): c = 0.05 m, U = 6.8 m/s, k = 0.1, 1440 steps, 6 cycles.
SinusoidalPitching driver_case(const OracleCase& c) {
  SinusoidalPitching s;
  s.mean_deg = c.mean_deg;
  s.amplitude_deg = c.amplitude_deg;
  s.reduced_frequency = 0.1;
  s.cycles = 6.0;
  s.steps_per_cycle = 1440;
  s.speed_m_s = 6.8;
  s.kinematic_viscosity_m2_s = 1.5e-5;
  return s;
}

constexpr double kChord = 0.05;
constexpr std::size_t kRowsPerCycle = 360;  // every 4th step written: one row per degree of phase

class Oracle : public ::testing::TestWithParam<OracleCase> {};

TEST_P(Oracle, SameModelNumberAndParametersMatchTheDriverOutputs) {
  const OracleCase& c = GetParam();
  const auto csv = read_csv(data_path(c.file()));
  ASSERT_EQ(csv.rows.size(), 6 * kRowsPerCycle);
  const AerofoilTimeSeries ts = sinusoidal_pitching(driver_case(c), kChord);
  ASSERT_EQ(ts.time_s.size(), 4 * csv.rows.size());
  // Same inputs: the rebuilt time series equals the rows' inputs.
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const std::size_t k = 4 * r;
    ASSERT_NEAR(ts.time_s[k], csv.at(r, "time_s"), 1e-12);
    ASSERT_NEAR(ts.alpha_34_rad[k] * kDegPerRad, csv.at(r, "alpha_34_deg"), 1e-11);
    ASSERT_NEAR(ts.alpha_ac_rad[k] * kDegPerRad, csv.at(r, "alpha_ac_deg"), 1e-11);
    ASSERT_NEAR(ts.speed_m_s[k], csv.at(r, "vrel_m_s"), 1e-12);
    ASSERT_NEAR(ts.pitch_rate_rad_s[k], csv.at(r, "omega_rad_s"), 1e-11);
  }
  const DynamicStallModel model(oracle_airfoil(), kChord, DynamicStallOptions::openfast(c.formulation()));
  const auto out = run_time_series(model, ts, 1);
  const bool vortex = c.uamod == 5;
  const std::string fs_col = vortex ? "cn_fs_at_alpha_e" : "cl_fs_at_alpha_e";
  const std::string x3_col = vortex ? "x3_cn_p" : "x3_cl_p";
  double e_cl = 0.0, e_cd = 0.0, e_cm = 0.0, e_trace = 0.0, e_start = 0.0;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const DynamicStallOutput<double>& y = out[4 * r].output;
    const double dcl = std::abs(y.cl - csv.at(r, "cl")), dcd = std::abs(y.cd - csv.at(r, "cd")),
                 dcm = std::abs(y.cm - csv.at(r, "cm"));
    if (r >= 5 * kRowsPerCycle) {  // the periodic (last) cycle
      EXPECT_LT(dcl, kInvariantCl) << "row " << r;
      EXPECT_LT(dcd, kInvariantCd) << "row " << r;
      e_cl = std::max(e_cl, dcl), e_cd = std::max(e_cd, dcd), e_cm = std::max(e_cm, dcm);
      const double traces[] = {
          std::abs(y.alpha_e_rad * kDegPerRad - csv.at(r, "alpha_e_deg")),
          std::abs(y.states[0] - csv.at(r, "x1_rad")),
          std::abs(y.states[1] - csv.at(r, "x2_rad")),
          std::abs(y.states[3] - csv.at(r, "x4_f")),
          std::abs(y.f_st_alpha_e - csv.at(r, "f_st_at_alpha_e")),
          std::abs(y.c_fs_alpha_e - csv.at(r, fs_col)),
          std::abs(y.tu_s - csv.at(r, "tu_s")),
          std::abs(y.ua_weight - csv.at(r, "ua_weight")),
          std::abs(y.cn - csv.at(r, "cn")),
          std::abs(y.cc - csv.at(r, "cc")),
          c.uamod == 6 ? 0.0 : std::abs(y.states[2] - csv.at(r, x3_col)),
          vortex ? std::abs(y.states[4] - csv.at(r, "x5_cn_vortex")) : 0.0,
      };
      for (double t : traces) e_trace = std::max(e_trace, t);
    } else {
      e_start = std::max({e_start, dcl, dcd, dcm});
    }
  }
  EXPECT_LT(e_cl, kSameIntegrator);
  EXPECT_LT(e_cd, kSameIntegrator);
  EXPECT_LT(e_cm, kSameIntegrator);
  EXPECT_LT(e_trace, kSameIntegrator);
  EXPECT_LT(e_start, kStartTransient);
  std::printf("[ oracle   ] %s: last cycle max |dCL| %.2e |dCD| %.2e |dCM| %.2e, states/traces %.2e; cycles 0-4 %.2e\n",
              c.file().c_str(), e_cl, e_cd, e_cm, e_trace, e_start);
  RecordProperty("max_dcl", std::to_string(e_cl));
}

TEST_P(Oracle, DriverOnTheWrittenRowsWithInterpolatedSubsteps) {
  // A user's time series: the written rows (one per degree of phase) with 4 substeps of linearly
  // interpolated inputs each, as OpenFAST's prescribed-aero mode would run it.
  const OracleCase& c = GetParam();
  const auto csv = read_csv(data_path(c.file()));
  AerofoilTimeSeries ts;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    ts.time_s.push_back(csv.at(r, "time_s"));
    ts.alpha_34_rad.push_back(csv.at(r, "alpha_34_deg") * kRadPerDeg);
    ts.alpha_ac_rad.push_back(csv.at(r, "alpha_ac_deg") * kRadPerDeg);
    ts.speed_m_s.push_back(csv.at(r, "vrel_m_s"));
    ts.pitch_rate_rad_s.push_back(csv.at(r, "omega_rad_s"));
    ts.reynolds.push_back(6.8 * kChord / 1.5e-5);
  }
  const DynamicStallModel model(oracle_airfoil(), kChord, DynamicStallOptions::openfast(c.formulation()));
  const auto out = run_time_series(model, ts, 4);
  double e_cl = 0.0, e_cd = 0.0;
  for (std::size_t r = 5 * kRowsPerCycle; r < csv.rows.size(); ++r) {
    e_cl = std::max(e_cl, std::abs(out[r].output.cl - csv.at(r, "cl")));
    e_cd = std::max(e_cd, std::abs(out[r].output.cd - csv.at(r, "cd")));
  }
  EXPECT_LT(e_cl, kInvariantCl);
  EXPECT_LT(e_cd, kInvariantCd);
  std::printf("[ oracle   ] %s from the rows, 4 interpolated substeps: max |dCL| %.2e |dCD| %.2e\n",
              c.file().c_str(), e_cl, e_cd);
}

TEST_P(Oracle, IndicialIntegratorWithinTheInvariant) {
  // The default integrator (MODEL 4.2's exponential recursions) on the same inputs and parameters.
  const OracleCase& c = GetParam();
  const auto csv = read_csv(data_path(c.file()));
  DynamicStallOptions o = DynamicStallOptions::openfast(c.formulation());
  o.integrator = DynamicStallIntegrator::indicial;
  const DynamicStallModel model(oracle_airfoil(), kChord, o);
  const auto out = run_time_series(model, sinusoidal_pitching(driver_case(c), kChord), 1);
  double e_cl = 0.0, e_cd = 0.0;
  for (std::size_t r = 5 * kRowsPerCycle; r < csv.rows.size(); ++r) {
    e_cl = std::max(e_cl, std::abs(out[4 * r].output.cl - csv.at(r, "cl")));
    e_cd = std::max(e_cd, std::abs(out[4 * r].output.cd - csv.at(r, "cd")));
  }
  EXPECT_LT(e_cl, kInvariantCl);
  EXPECT_LT(e_cd, kInvariantCd);
  std::printf("[ oracle   ] %s, indicial integrator: max |dCL| %.2e |dCD| %.2e\n", c.file().c_str(), e_cl, e_cd);
}

INSTANTIATE_TEST_SUITE_P(Cases, Oracle,
                         ::testing::Values(OracleCase{10, 10, 4}, OracleCase{10, 10, 5}, OracleCase{10, 10, 6},
                                           OracleCase{0, 25, 4}, OracleCase{0, 25, 5}, OracleCase{0, 25, 6}),
                         case_name);

TEST(MonotoneSeparation, NoStronglyNegativeLiftAtPositiveAngles) {
  // OpenFAST's construction gives C_L down to -0.89 on the mean 10 / amplitude 10 case (the oracle;
  // tests/data/ua/README.md caveat 1) although alpha stays between 0 and 20 deg. With f_st held at 0
  // after it first reaches 0 the separated lift is the static C_L there, which is positive; what negative
  // lift remains comes near alpha = 0 on the downstroke from the apparent mass (pi Tu omega = -0.054) and
  // the lag of alpha_E.
  const OracleCase c{10, 10, 4};
  const auto csv = read_csv(data_path(c.file()));
  double oracle_min = 1e9;
  for (std::size_t r = 5 * kRowsPerCycle; r < csv.rows.size(); ++r) oracle_min = std::min(oracle_min, csv.at(r, "cl"));
  EXPECT_LT(oracle_min, -0.85);
  for (auto form : {DynamicStallFormulation::hgm, DynamicStallFormulation::oye}) {
    DynamicStallOptions o = DynamicStallOptions::openfast(form);
    o.construction = SeparationConstruction::monotone;
    const DynamicStallModel model(oracle_airfoil(), kChord, o);
    const auto out = run_time_series(model, sinusoidal_pitching(driver_case(c), kChord), 1);
    double mine_min = 1e9;
    for (std::size_t k = 5 * 1440; k < out.size(); ++k) mine_min = std::min(mine_min, out[k].output.cl);
    EXPECT_GT(mine_min, -0.06) << to_string(form);
  }
}

// --- Invariant 8: the attached limit reproduces MODEL 4.2 (indicial.cc) to round-off. ---

// A linear section table: C_L = a alpha, C_D = d0 + d1 |alpha| + d2 alpha^2, every 5 deg over the circle.
Aerofoil linear_table(double a, double d0, double d1, double d2, double step_deg = 5.0) {
  Aerofoil t;
  t.name = "linear";
  AerofoilPolar p;
  p.reynolds = 4e4;
  for (double deg = -180.0; deg <= 180.0 + 1e-9; deg += step_deg) {
    const double al = deg * kRadPerDeg;
    p.alpha_deg.push_back(deg);
    p.cl.push_back(a * al);
    p.cd.push_back(d0 + d1 * std::abs(al) + d2 * al * al);
    p.cm.push_back(0.0);
  }
  t.polars = {p};
  return t;
}

struct RotorLikeHistory {
  std::vector<double> alpha, speed, rate_half, dt;
};

// One revolution at 1200 RPM, R = 0.1 m, 360 steps: an angle history with two harmonics (about the
// -14 deg virtual-camber offset of MODEL 11.1), a speed varying by 10 %, a mid-chord angle rate.
RotorLikeHistory rotor_like(std::size_t n = 360) {
  RotorLikeHistory h;
  const double omega = 2.0 * kPi * 1200.0 / 60.0, dt = 2.0 * kPi / (omega * n);
  for (std::size_t j = 0; j < n; ++j) {
    const double psi = 2.0 * kPi * j / n;
    h.alpha.push_back((-14.0 + 25.0 * std::sin(psi) + 5.0 * std::sin(2.0 * psi + 0.3)) * kRadPerDeg);
    h.speed.push_back(omega * 0.1 * (1.0 + 0.1 * std::cos(psi)));
    h.rate_half.push_back(omega * (25.0 * std::cos(psi) + 10.0 * std::cos(2.0 * psi + 0.3) - 2.0 * std::sin(psi)) *
                          kRadPerDeg);
    h.dt.push_back(dt);
  }
  return h;
}

TEST(AttachedLimit, HgmWithFHeldAtOneIsModel42) {
  // MODEL 4.2 with the lifting-line slope a = a0 / (1 + a0 / (pi AR)) on MODEL 2's defaults; the table is
  // the 2D one (slope a0) read at alpha a / a0 (MODEL 11.1).
  const double a0 = 5.2, ar = 0.23 / 0.05, c = 0.05;
  const double a = finite_span_lift_slope(a0, ar), scale = lifting_line_scale(a0, ar);
  DynamicStallOptions o;
  o.formulation = DynamicStallFormulation::hgm;
  o.hold_attached = true;
  o.ua_cutout = false;  // MODEL 4.2 has no cutout (the angles here reach 44 deg)
  o.wagner = kJonesWagner;
  o.integrator = DynamicStallIntegrator::indicial;
  const DynamicStallModel model(linear_table(a0, 0.031, 0.0, 2.4), c, o);
  const RotorLikeHistory h = rotor_like();
  const std::size_t n = h.alpha.size();
  std::vector<DynamicStallInput<double>> u(n);
  for (std::size_t j = 0; j < n; ++j) u[j] = {h.alpha[j] * scale, h.speed[j], h.rate_half[j], h.alpha[j], 4e4};
  const auto sol = periodic_solution<double>(model, u, h.dt);
  ASSERT_TRUE(sol.converged);
  EXPECT_EQ(sol.revolutions, 2);  // the closed-form start is already periodic in this limit
  // indicial.cc on the same history: ds[j] from sample j-1 to j.
  std::vector<double> ds(n), ae(n);
  for (std::size_t j = 0; j < n; ++j) ds[j] = (h.speed[j] + h.speed[(j + n - 1) % n]) * h.dt[j] / c;
  periodic_effective_alpha<double>(h.alpha, ds, ae, kJonesWagner);
  double e_ae = 0.0, e_cl = 0.0, cl_max = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double cl42 = a * ae[j] + kPi * c / (2.0 * h.speed[j]) * h.rate_half[j];
    e_ae = std::max(e_ae, std::abs(sol.outputs[j].alpha_e_rad / scale - ae[j]));
    e_cl = std::max(e_cl, std::abs(sol.outputs[j].cl - cl42));
    cl_max = std::max(cl_max, std::abs(cl42));
    EXPECT_DOUBLE_EQ(sol.outputs[j].f, 1.0);
  }
  // Round-off: the two solves order their sums differently; 1e-13 rad and 1e-12 in C_L (C_L ~ 2).
  EXPECT_LT(e_ae, 1e-13);
  EXPECT_LT(e_cl, 1e-12);
  std::printf("[ attached ] hgm, f = 1: max |d alpha_E| %.1e rad, |dC_L| %.1e (C_L up to %.2f)\n", e_ae, e_cl, cl_max);
}

TEST(AttachedLimit, DragIsTheTableDragAtAlphaE) {
  // Without the lifting-line scale (the table slope is MODEL's a), unsteady drag terms off:
  // C_D = d0 + d1 |alpha_E| exactly (piecewise linear, a table angle at 0), and with d2 within the
  // interpolation bound d2 h^2 / 4 of the tabulation.
  const double c = 0.05, a = 4.17;
  for (double d2 : {0.0, 2.4}) {
    DynamicStallOptions o;
    o.hold_attached = true;
    o.ua_cutout = false;
    o.wagner = kJonesWagner;
    o.unsteady_drag = false;
    const double step = 1.0;
    const DynamicStallModel model(linear_table(a, 0.031, 0.05, d2, step), c, o);
    const RotorLikeHistory h = rotor_like();
    const std::size_t n = h.alpha.size();
    std::vector<DynamicStallInput<double>> u(n);
    for (std::size_t j = 0; j < n; ++j) u[j] = {h.alpha[j], h.speed[j], h.rate_half[j], h.alpha[j], 4e4};
    const auto sol = periodic_solution<double>(model, u, h.dt);
    const double bound = d2 * std::pow(step * kRadPerDeg, 2) / 4.0 + 1e-13;  // |f'' h^2 / 8|, f'' = 2 d2
    for (std::size_t j = 0; j < n; ++j) {
      const double ae = sol.outputs[j].alpha_e_rad;
      EXPECT_NEAR(sol.outputs[j].cd, 0.031 + 0.05 * std::abs(ae) + d2 * ae * ae, bound) << j;
    }
  }
}

TEST(AttachedLimit, OyeWithFHeldAtOneIsTheQuasiSteadyLinearLift) {
  DynamicStallOptions o;
  o.formulation = DynamicStallFormulation::oye;
  o.hold_attached = true;
  o.ua_cutout = false;
  const double a0 = 5.2;
  const DynamicStallModel model(linear_table(a0, 0.031, 0.0, 2.4), 0.05, o);
  const RotorLikeHistory h = rotor_like();
  std::vector<DynamicStallInput<double>> u(h.alpha.size());
  for (std::size_t j = 0; j < u.size(); ++j) u[j] = {h.alpha[j], h.speed[j], h.rate_half[j], h.alpha[j], 4e4};
  const auto sol = periodic_solution<double>(model, u, h.dt);
  for (std::size_t j = 0; j < u.size(); ++j) EXPECT_NEAR(sol.outputs[j].cl, a0 * h.alpha[j], 1e-12);
}

// --- Invariant 9: a slow, quasi-static sweep follows the static table. ---

struct QuasiStatic {
  double max_error = 0.0, cl_max = 0.0;
};

QuasiStatic slow_sweep(DynamicStallFormulation form, double k, bool subtract_cd0_term) {
  DynamicStallOptions o;
  o.formulation = form;
  Aerofoil a = default_aerofoil();
  a.polars = {a.polars[2]};  // Re 40,000
  const DynamicStallModel model(a, kChord, o);
  const AerofoilLookup table(a);
  SinusoidalPitching s;
  s.mean_deg = 0.0;
  s.amplitude_deg = 25.0;
  s.reduced_frequency = k;
  s.speed_m_s = 12.0;
  s.steps_per_cycle = static_cast<int>(2.0 * kPi / (k * 0.5));  // half a semichord per step
  s.cycles = 0.75;  // 0 -> 25 -> -25 deg
  s.kinematic_viscosity_m2_s = s.speed_m_s * kChord / 4e4;
  const AerofoilTimeSeries ts = sinusoidal_pitching(s, kChord);
  const auto out = run_time_series(model, ts, 1);
  QuasiStatic q;
  q.cl_max = table.properties(0).cl_max;
  const double cd0 = model.tables().report()[0].cd0;
  for (std::size_t i = ts.time_s.size() / 100; i < out.size(); ++i) {
    double st = table.lookup(ts.alpha_34_rad[i], 4e4).cl;
    if (subtract_cd0_term) st -= cd0 * std::sin(ts.alpha_ac_rad[i]) * std::cos(ts.alpha_ac_rad[i]);
    q.max_error = std::max(q.max_error, std::abs(out[i].output.cl - st));
  }
  return q;
}

TEST(QuasiStatic, SlowSweepFollowsTheStaticTable) {
  // MODEL 11.6 invariant 9 at k = 1e-4 (<= 0.001) over -25..25 deg on the 40,000 table, C_L,max 0.4758.
  // The remaining error is the lag of the states (about 8 semichords in all) times the steepest static
  // slope (the stall drop, 8 /rad), so it shrinks in proportion to k: at k = 1e-3 it is 4.7 % (hgm).
  const QuasiStatic hgm = slow_sweep(DynamicStallFormulation::hgm, 1e-4, false);
  const QuasiStatic oye = slow_sweep(DynamicStallFormulation::oye, 1e-4, false);
  EXPECT_LT(hgm.max_error, 0.01 * hgm.cl_max);
  EXPECT_LT(oye.max_error, 0.01 * oye.cl_max);
  const QuasiStatic hgm3 = slow_sweep(DynamicStallFormulation::hgm, 3e-4, false);
  EXPECT_NEAR(hgm3.max_error / hgm.max_error, 3.0, 0.9);  // proportional to k: a lag, not a bias
  // hgm_vortex forms C_c from the static C_D (not C_D - C_d0, as OpenFAST does), so its quasi-static C_L is
  // the table's minus C_d0 sin(alpha) cos(alpha) (0.008 at 25 deg): compared with that, 1 %.
  const QuasiStatic vtx = slow_sweep(DynamicStallFormulation::hgm_vortex, 1e-4, true);
  EXPECT_LT(vtx.max_error, 0.01 * vtx.cl_max);
  const QuasiStatic vtx_raw = slow_sweep(DynamicStallFormulation::hgm_vortex, 1e-4, false);
  std::printf("[ static   ] k = 1e-4: hgm %.2f %%, oye %.2f %%, hgm_vortex %.2f %% (%.2f %% against the table "
              "itself); hgm at 3e-4: %.2f %% of C_L,max\n",
              100 * hgm.max_error / hgm.cl_max, 100 * oye.max_error / oye.cl_max, 100 * vtx.max_error / vtx.cl_max,
              100 * vtx_raw.max_error / vtx.cl_max, 100 * hgm3.max_error / hgm.cl_max);
}

// --- Periodic solution and exact derivatives. ---

template <typename T>
std::vector<DynamicStallInput<T>> rotor_inputs(const T& mean, const T& amp, const T& speed_scale, const T& rate_scale,
                                               std::size_t n = 180) {
  using std::cos;
  using std::sin;
  const double omega = 2.0 * kPi * 1200.0 / 60.0;
  std::vector<DynamicStallInput<T>> u(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double psi = 2.0 * kPi * j / n;
    const T al = mean + amp * std::sin(psi) + 3.1 * kRadPerDeg * std::sin(2.0 * psi);
    const T v = speed_scale * (omega * 0.1 * (1.0 + 0.08 * std::cos(psi)));
    u[j].alpha_34_rad = al;
    u[j].alpha_ac_rad = al - 2.0 * kRadPerDeg;
    u[j].speed_m_s = v;
    u[j].pitch_rate_rad_s = rate_scale * (omega * amp * std::cos(psi));
    u[j].reynolds = v * 0.05 / 1.5e-5;  // 2.8e4 .. 3.6e4: between the 20,000 and 40,000 tables
  }
  return u;
}

std::vector<double> rotor_dt(std::size_t n = 180) {
  const double omega = 2.0 * kPi * 1200.0 / 60.0;
  return std::vector<double>(n, 2.0 * kPi / (omega * n));
}

TEST(PeriodicSolution, ConvergesAndReportsRevolutionsAndResidual) {
  for (auto form : {DynamicStallFormulation::hgm, DynamicStallFormulation::oye, DynamicStallFormulation::hgm_vortex}) {
    DynamicStallOptions o;
    o.formulation = form;
    const DynamicStallModel model(default_aerofoil(), 0.05, o);
    const auto u = rotor_inputs<double>(5.0 * kRadPerDeg, 15.0 * kRadPerDeg, 1.0, 1.0);
    const auto dt = rotor_dt();
    const auto sol = periodic_solution<double>(model, u, dt);
    EXPECT_TRUE(sol.converged) << to_string(form) << " residual " << sol.residual;
    EXPECT_LT(sol.residual, 1e-8);
    EXPECT_GE(sol.revolutions, 2);
    if (form != DynamicStallFormulation::hgm_vortex) {
      // The closed-form start is the periodic solution of the indicial recursions (no cutout here): the
      // second revolution only confirms it, to round-off.
      EXPECT_EQ(sol.revolutions, 2) << to_string(form);
      EXPECT_LT(sol.residual, 1e-13) << to_string(form);
    }
    // Periodic: one more revolution from the reported start reproduces the outputs.
    DynamicStallState<double> s = sol.start;
    double d = 0.0;
    for (std::size_t j = 0; j < u.size(); ++j) {
      d = std::max(d, std::abs(model.output(s, u[j]).cl - sol.outputs[j].cl));
      model.advance(s, u[j], u[(j + 1) % u.size()], dt[j]);
    }
    EXPECT_LT(d, 1e-8) << to_string(form);
    // A warm start from the solution's own start state needs only the two checking revolutions.
    const auto warm = periodic_solution<double>(model, u, dt, sol.start);
    EXPECT_TRUE(warm.converged) << to_string(form);
    EXPECT_EQ(warm.revolutions, 2) << to_string(form);
    double fmin = 1.0;
    for (const auto& y : sol.outputs) fmin = std::min(fmin, y.f);
    EXPECT_LT(fmin, 0.2) << to_string(form) << ": the case should stall";
    std::printf("[ periodic ] %s: %d revolutions, residual %.1e\n", to_string(form), sol.revolutions, sol.residual);
  }
}

TEST(PeriodicSolution, ClosedFormIsTheMarchedSolutionWhereItIsExact) {
  // PeriodicOptions::closed_form: hgm and oye without a cutout blend take the closed-form states at every
  // sample (0 revolutions), and they are the march's periodic solution: every output within 1e-12 of the
  // marched ones (round-off of the recursions summed in another order), derivatives (Jet<2>: the mean angle
  // and the pitch-rate scale) within 1e-10 relative. hgm_vortex (switched vortex) and a case reaching the cutout
  // (|alpha_ac| up to 47 deg) march as without the option.
  constexpr double kOutputs = 1e-12, kDerivatives = 1e-10;
  PeriodicOptions closed;
  closed.closed_form = true;
  for (auto form : {DynamicStallFormulation::hgm, DynamicStallFormulation::oye, DynamicStallFormulation::hgm_vortex}) {
    SCOPED_TRACE(to_string(form));
    DynamicStallOptions o;
    o.formulation = form;
    const DynamicStallModel model(default_aerofoil(), 0.05, o);
    const auto dt = rotor_dt();
    using J = Jet<2>;
    const auto u = rotor_inputs<J>(J::variable(5.0 * kRadPerDeg, 0), 15.0 * kRadPerDeg, 1.0, J::variable(1.0, 1));
    const auto marched = periodic_solution<J>(model, u, dt);
    const auto cf = periodic_solution<J>(model, u, dt, closed);
    ASSERT_TRUE(cf.converged);
    ASSERT_EQ(cf.outputs.size(), marched.outputs.size());
    if (form == DynamicStallFormulation::hgm_vortex) {
      EXPECT_EQ(cf.revolutions, marched.revolutions);
    } else {
      EXPECT_EQ(cf.revolutions, 0);
    }
    double worst = 0.0, worst_d = 0.0;
    for (std::size_t j = 0; j < u.size(); ++j) {
      for (auto m : {&DynamicStallOutput<J>::cl, &DynamicStallOutput<J>::cd, &DynamicStallOutput<J>::cm}) {
        const J& a = cf.outputs[j].*m;
        const J& b = marched.outputs[j].*m;
        worst = std::max(worst, std::abs(a.v - b.v));
        for (int k = 0; k < 2; ++k) worst_d = std::max(worst_d, std::abs(a.d[k] - b.d[k]) / (1.0 + std::abs(b.d[k])));
      }
    }
    EXPECT_LT(worst, kOutputs);
    EXPECT_LT(worst_d, kDerivatives);
    std::printf("[ closed   ] %s: %d revolutions (march %d), outputs %.1e, derivatives %.1e\n", to_string(form),
                cf.revolutions, marched.revolutions, worst, worst_d);
  }
  // Into the cutout (40..45 deg of |alpha_ac|): not exact, so it marches.
  DynamicStallOptions o;
  const DynamicStallModel model(default_aerofoil(), 0.05, o);
  const auto u = rotor_inputs<double>(20.0 * kRadPerDeg, 27.0 * kRadPerDeg, 1.0, 1.0);
  const auto dt = rotor_dt();
  std::vector<PreparedInput<double>> q;
  for (const auto& v : u) q.push_back(model.prepare(v));
  std::vector<std::array<double, 5>> states;
  EXPECT_FALSE(model.periodic_states<double>(q, dt, &states));
  const auto marched = periodic_solution<double>(model, u, dt);
  const auto cf = periodic_solution<double>(model, u, dt, closed);
  EXPECT_GE(cf.revolutions, 2);
  EXPECT_EQ(cf.revolutions, marched.revolutions);
  EXPECT_EQ(cf.outputs.back().cl, marched.outputs.back().cl);
}

class ExactDerivatives : public ::testing::TestWithParam<DynamicStallFormulation> {};

TEST_P(ExactDerivatives, AgreeWithCentralDifferences) {
  // d(C_L, C_D, C_M at every sample of the periodic cycle) / d(mean angle, amplitude, speed, rate), by Jet
  // and by central differences of the double solve; entries above 1e-3 of the largest within 1 %.
  DynamicStallOptions o;
  o.formulation = GetParam();
  const DynamicStallModel model(default_aerofoil(), 0.05, o);
  const auto dt = rotor_dt();
  PeriodicOptions po;
  po.tolerance = 1e-14;
  po.max_revolutions = 400;
  using J = Jet<4>;
  // Mean and amplitude chosen so that no sample falls on a table angle: there the tables have a kink, the
  // Jet takes the segment above (the right derivative) and a central difference straddles both.
  const double p0[4] = {5.3 * kRadPerDeg, 14.9 * kRadPerDeg, 1.0, 1.0};
  const auto uj = rotor_inputs<J>(J::variable(p0[0], 0), J::variable(p0[1], 1), J::variable(p0[2], 2),
                                  J::variable(p0[3], 3));
  const auto sj = periodic_solution<J>(model, uj, dt, po);
  ASSERT_TRUE(sj.converged) << sj.residual;
  const std::size_t n = dt.size();
  std::vector<std::array<double, 3>> fd[4];
  for (int k = 0; k < 4; ++k) {
    double pp[4], pm[4];
    std::copy(p0, p0 + 4, pp);
    std::copy(p0, p0 + 4, pm);
    const double h = 1e-6 * std::max(1.0, std::abs(p0[k]));
    pp[k] += h, pm[k] -= h;
    const auto a = periodic_solution<double>(model, rotor_inputs<double>(pp[0], pp[1], pp[2], pp[3]), dt, po);
    const auto b = periodic_solution<double>(model, rotor_inputs<double>(pm[0], pm[1], pm[2], pm[3]), dt, po);
    for (std::size_t j = 0; j < n; ++j) {
      fd[k].push_back({(a.outputs[j].cl - b.outputs[j].cl) / (2 * h), (a.outputs[j].cd - b.outputs[j].cd) / (2 * h),
                       (a.outputs[j].cm - b.outputs[j].cm) / (2 * h)});
    }
  }
  double largest = 0.0;
  for (std::size_t j = 0; j < n; ++j)
    for (int k = 0; k < 4; ++k)
      for (int m = 0; m < 3; ++m) largest = std::max(largest, std::abs(fd[k][j][m]));
  int checked = 0, bad = 0;
  double worst = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const J* y[3] = {&sj.outputs[j].cl, &sj.outputs[j].cd, &sj.outputs[j].cm};
    for (int k = 0; k < 4; ++k) {
      for (int m = 0; m < 3; ++m) {
        const double e = y[m]->d[k], f = fd[k][j][m];
        if (std::abs(f) < 1e-3 * largest) continue;
        ++checked;
        const double rel = std::abs(e - f) / std::abs(f);
        worst = std::max(worst, rel);
        if (rel > 0.01) ++bad;
      }
    }
  }
  EXPECT_EQ(bad, 0) << "of " << checked;
  EXPECT_GT(checked, 500);
  std::printf("[ jet      ] %s: %d entries above 1e-3 of the largest, worst relative difference %.1e\n",
              to_string(GetParam()), checked, worst);
}

INSTANTIATE_TEST_SUITE_P(Formulations, ExactDerivatives,
                         ::testing::Values(DynamicStallFormulation::hgm, DynamicStallFormulation::oye,
                                           DynamicStallFormulation::hgm_vortex),
                         [](const auto& i) { return std::string(to_string(i.param)); });

// --- Cutout and bad inputs. ---

TEST(DynamicStall, BeyondTheCutoutTheOutputsAreStatic) {
  const DynamicStallModel model(oracle_airfoil(), kChord, DynamicStallOptions::openfast(DynamicStallFormulation::hgm));
  const AerofoilLookup table(oracle_airfoil());
  const DynamicStallInput<double> u{50.0 * kRadPerDeg, 10.0, 3.0, 50.0 * kRadPerDeg, 4e4};
  DynamicStallState<double> x = model.steady_state(u);
  x.x[3] = 0.3;  // far from steady
  const auto y = model.output(x, u);
  EXPECT_DOUBLE_EQ(y.ua_weight, 0.0);
  const auto st = table.lookup(u.alpha_ac_rad, 4e4);
  EXPECT_NEAR(y.cl, st.cl, 1e-15);
  EXPECT_NEAR(y.cd, st.cd, 1e-15);
  // At 42.5 deg (half way into the 40..45 deg blend) the weight is 1/2.
  DynamicStallInput<double> h = u;
  h.alpha_ac_rad = 42.5 * kRadPerDeg;
  EXPECT_NEAR(model.output(x, h).ua_weight, 0.5, 1e-12);
}

TEST(DynamicStall, BadInputsAreRefused) {
  const DynamicStallModel model(default_aerofoil(), kChord);
  AerofoilTimeSeries ts = sinusoidal_pitching(SinusoidalPitching{}, kChord);
  ts.time_s.resize(10);
  EXPECT_THROW(run_time_series(model, ts), std::invalid_argument);
  ts = sinusoidal_pitching(SinusoidalPitching{}, kChord);
  ts.time_s[5] = ts.time_s[4];
  EXPECT_THROW(run_time_series(model, ts), std::invalid_argument);
  ts = sinusoidal_pitching(SinusoidalPitching{}, kChord);
  ts.speed_m_s[3] = 0.0;
  EXPECT_THROW(run_time_series(model, ts), std::invalid_argument);
  ts = sinusoidal_pitching(SinusoidalPitching{}, kChord);
  ts.alpha_34_rad[3] = std::nan("");
  EXPECT_THROW(run_time_series(model, ts), std::invalid_argument);
  EXPECT_THROW(run_time_series(model, AerofoilTimeSeries{}), std::invalid_argument);
  DynamicStallOptions o;
  o.T_f0 = -1.0;
  EXPECT_THROW(DynamicStallModel(default_aerofoil(), kChord, o), std::invalid_argument);
  EXPECT_THROW(DynamicStallModel(default_aerofoil(), 0.0), std::invalid_argument);
  const auto u = rotor_inputs<double>(0.0, 0.1, 1.0, 1.0, 10);
  std::vector<double> dt(10, 1e-4);
  dt[4] = 0.0;
  EXPECT_THROW(periodic_solution<double>(model, u, dt), std::invalid_argument);
  EXPECT_THROW(periodic_solution<double>(model, u, std::vector<double>(9, 1e-4)), std::invalid_argument);
  SinusoidalPitching s;
  s.reduced_frequency = 0.0;
  EXPECT_THROW(sinusoidal_pitching(s, kChord), std::invalid_argument);
}

}  // namespace
}  // namespace cyclo::rotor
