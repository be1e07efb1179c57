// Dynamic-stall parameters and the static separation function (MODEL 11.2), against OpenFAST v4.0.5's own
// derivation (tests/data/ua: ua_params.csv, afi_tables_uamod4/5.csv) and an independent inversion.
#include "cyclo/rotor/separation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cyclo/rotor/aerofoil_io.h"
#include "cyclo/rotor/jet.h"
#include "cyclo/rotor/rotor.h"
#include "stall_test_util.h"

namespace cyclo::rotor {
namespace {

using test::data_path;
using test::read_csv;
using test::slurp;

// afi_tables_*.csv print 6 decimals, ua_params.csv 5: half a unit of the last digit.
constexpr double kAfiPrinted = 0.5e-6 + 1e-12;
constexpr double kParamsPrinted = 0.5e-5 + 1e-12;

Aerofoil oracle_airfoil() { return parse_aerodyn(slurp(data_path("ua/naca0018_re040000.dat")), "naca0018_re040000.dat"); }

Aerofoil csv_airfoil() {
  return parse_csv(slurp(std::string(CYCLO_TEST_DATA_DIR) + "/../../optimiser/rotor/data/naca0018_re040000.csv"),
                   "naca0018_re040000.csv", 4e4);
}

struct AfiCase {
  DynamicStallFormulation form;
  const char* file;
  const char* fs_col;
  const char* fa_col;
};

class OpenFastTables : public ::testing::TestWithParam<AfiCase> {};

TEST_P(OpenFastTables, EqualAirfoilInfoInternalTables) {
  const AfiCase& c = GetParam();
  const UaTableParameters p = derive_ua_parameters(oracle_airfoil().polars[0], c.form, SeparationConstruction::openfast);
  const auto t = read_csv(data_path(std::string("ua/") + c.file));
  ASSERT_EQ(t.rows.size(), p.f_st.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    EXPECT_NEAR(t.at(i, "alpha"), p.alpha_rad[i] * kDegPerRad, 1e-9);
    EXPECT_NEAR(t.at(i, "f_st"), p.f_st[i], kAfiPrinted) << "alpha " << t.at(i, "alpha");
    EXPECT_NEAR(t.at(i, c.fs_col), p.c_fs[i], kAfiPrinted) << "alpha " << t.at(i, "alpha");
    EXPECT_NEAR(t.at(i, c.fa_col), p.c_fa[i], kAfiPrinted) << "alpha " << t.at(i, "alpha");
    EXPECT_NEAR(t.at(i, "cn"), p.cn[i], kAfiPrinted) << "alpha " << t.at(i, "alpha");
    worst = std::max({worst, std::abs(t.at(i, "f_st") - p.f_st[i]), std::abs(t.at(i, c.fs_col) - p.c_fs[i]),
                      std::abs(t.at(i, c.fa_col) - p.c_fa[i])});
  }
  RecordProperty("max_abs_difference", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(UAMod, OpenFastTables,
                         ::testing::Values(AfiCase{DynamicStallFormulation::hgm, "afi_tables_uamod4.csv", "cl_fullysep", "dummy"},
                                           AfiCase{DynamicStallFormulation::hgm_vortex, "afi_tables_uamod5.csv",
                                                   "cn_fullysep", "cn_fullyatt"}));

TEST(OpenFastTables, ReproduceTheLiftDipCaveat) {
  // tests/data/ua/README.md, caveat 1: f_st falls to 0.0026 at 10 deg, rises to 0.60 at 12 deg and 0.38 at
  // 14 deg, forced to 0 only from 25 deg; C_L,fs(12 deg) = -1.68.
  const UaTableParameters p =
      derive_ua_parameters(oracle_airfoil().polars[0], DynamicStallFormulation::hgm, SeparationConstruction::openfast);
  auto row = [&](double deg) {
    for (std::size_t i = 0; i < p.alpha_rad.size(); ++i)
      if (std::abs(p.alpha_rad[i] * kDegPerRad - deg) < 1e-9) return i;
    return std::size_t(0);
  };
  EXPECT_NEAR(p.f_st[row(10)], 0.0026, 5e-5);
  EXPECT_NEAR(p.f_st[row(12)], 0.60, 5e-3);
  EXPECT_NEAR(p.f_st[row(14)], 0.38, 5e-3);
  EXPECT_NEAR(p.c_fs[row(12)], -1.68, 5e-3);
  EXPECT_GT(p.f_st[row(22)], 0.0);
  EXPECT_EQ(p.f_st[row(25)], 0.0);
  EXPECT_NEAR(p.alpha_break_upper * kDegPerRad, 25.0, 1e-9);
}

class DerivedParameters : public ::testing::TestWithParam<int> {};

TEST_P(DerivedParameters, EqualWhatOpenFastDerived) {
  const int uamod = GetParam();
  const auto form = uamod == 4 ? DynamicStallFormulation::hgm
                    : uamod == 5 ? DynamicStallFormulation::hgm_vortex
                                 : DynamicStallFormulation::oye;
  const UaTableParameters p = derive_ua_parameters(oracle_airfoil().polars[0], form, SeparationConstruction::openfast);
  const auto m = test::read_ua_params(uamod);
  const double d = kDegPerRad;
  EXPECT_TRUE(p.usable);
  EXPECT_NEAR(p.alpha0 * d, m.at("alpha0"), kParamsPrinted);
  EXPECT_NEAR(p.alpha1 * d, m.at("alpha1"), kParamsPrinted);
  EXPECT_NEAR(p.alpha2 * d, m.at("alpha2"), kParamsPrinted);
  EXPECT_NEAR(p.c_nalpha, m.at("C_nalpha"), kParamsPrinted);
  EXPECT_NEAR(p.c_lalpha, m.at("C_lalpha"), kParamsPrinted);
  EXPECT_NEAR(p.cn1, m.at("Cn1"), kParamsPrinted);
  EXPECT_NEAR(p.cn2, m.at("Cn2"), kParamsPrinted);
  EXPECT_NEAR(p.cd0, m.at("Cd0"), kParamsPrinted);
  EXPECT_NEAR(p.cm0, m.at("Cm0"), kParamsPrinted);
  EXPECT_NEAR(p.alpha_lower * d, m.at("alphaLower"), kParamsPrinted);
  EXPECT_NEAR(p.alpha_upper * d, m.at("alphaUpper"), kParamsPrinted);
  EXPECT_NEAR(p.c_alpha_lower, m.at("c_alphaLower"), kParamsPrinted);
  EXPECT_NEAR(p.c_alpha_upper, m.at("c_alphaUpper"), kParamsPrinted);
  EXPECT_NEAR(p.alpha_break_upper * d, m.at("alphaBreakUpper"), kParamsPrinted);
  EXPECT_NEAR(p.alpha_break_lower * d, m.at("alphaBreakLower"), kParamsPrinted);
  EXPECT_NEAR(p.cn_break_upper, m.at("CnBreakUpper"), kParamsPrinted);
  EXPECT_NEAR(p.cn_break_lower, m.at("CnBreakLower"), kParamsPrinted);
  EXPECT_NEAR(p.ua_cutout * d, m.at("UACutout"), kParamsPrinted);
  EXPECT_NEAR(p.ua_cutout_delta * d, m.at("UACutout_delta"), kParamsPrinted);
  if (uamod == 5) {
    EXPECT_NEAR(p.alpha0_reverse_flow * d, m.at("alpha0ReverseFlow"), kParamsPrinted);
  }
}

INSTANTIATE_TEST_SUITE_P(UAMod, DerivedParameters, ::testing::Values(4, 5, 6));

// The test's own Kirchhoff inversion of the CSV polar (C_L,alpha and alpha_0 as OpenFAST derived them),
// walking out from zero lift and holding f_st at 0 from the first angle where the ratio reaches 1/4.
struct Inversion {
  double f, fs;
};
Inversion own_inversion(const AerofoilPolar& pol, double alpha_rad, double cla, bool reached_zero) {
  // linear interpolation of the polar, the test's own
  const double deg = alpha_rad * kDegPerRad;
  std::size_t i = 0;
  while (i + 2 < pol.alpha_deg.size() && pol.alpha_deg[i + 1] <= deg) ++i;
  const double t = (deg - pol.alpha_deg[i]) / (pol.alpha_deg[i + 1] - pol.alpha_deg[i]);
  const double cl = pol.cl[i] + t * (pol.cl[i + 1] - pol.cl[i]);
  const double L = cla * alpha_rad;
  if (reached_zero) return {0.0, cl};
  if (std::abs(alpha_rad) < 1e-12) return {1.0, cl / 2.0};
  const double r = cl / L;
  if (r <= 0.25) return {0.0, cl};
  const double f = std::min(1.0, (2.0 * std::sqrt(r) - 1.0) * (2.0 * std::sqrt(r) - 1.0));
  if (f >= 1.0) return {1.0, cl / 2.0};
  return {f, (cl - L * f) / (1.0 - f)};
}

TEST(MonotoneSeparation, IsTheKirchhoffInversionHeldAtZeroAfterItReachesZero) {
  const Aerofoil a = csv_airfoil();
  const DynamicStallTables tables(a, DynamicStallFormulation::hgm, SeparationConstruction::monotone);
  const auto pa = tables.parameters(4e4);
  const double cla = test::read_ua_params(4).at("C_lalpha");  // OpenFAST's value, 5 decimals
  const AerofoilPolar& pol = a.polars[0];
  // Walk both ways from 0 deg on a fine grid.
  for (int side : {+1, -1}) {
    bool zero = false;
    for (int k = 1; k <= 3600; ++k) {
      const double al = side * k * 0.05 * kRadPerDeg;
      const Inversion own = own_inversion(pol, al, cla, zero);
      if (own.f == 0.0) zero = true;
      const auto s = tables.at(al, pa);
      // cla from ua_params carries 5 decimals: the inversion is then good to ~1e-6 relative.
      EXPECT_NEAR(s.f_st, own.f, 2e-5) << "alpha " << al * kDegPerRad;
      if (own.f < 1.0 - 1e-3) {
        EXPECT_NEAR(s.c_fs, own.fs, 2e-4 * std::max(1.0, std::abs(own.fs))) << al * kDegPerRad;
      }
    }
    EXPECT_TRUE(zero);
  }
  // The first zero lies between 9 and 10 deg (ratio 0.42 at 9 deg, 0.225 at 10 deg).
  const auto& rep = tables.report()[0];
  EXPECT_GT(rep.alpha_f_zero_upper * kDegPerRad, 9.0);
  EXPECT_LT(rep.alpha_f_zero_upper * kDegPerRad, 10.0);
  EXPECT_NEAR(rep.alpha_f_zero_lower, -rep.alpha_f_zero_upper, 1e-12);
}

TEST(MonotoneSeparation, AgreesWithOpenFastUpToTheFirstZeroAndStaysZeroAfter) {
  for (auto [form, file, col] : {std::tuple{DynamicStallFormulation::hgm, "afi_tables_uamod4.csv", "cl_fullysep"},
                                 std::tuple{DynamicStallFormulation::hgm_vortex, "afi_tables_uamod5.csv", "cn_fullysep"}}) {
    const UaTableParameters m = derive_ua_parameters(oracle_airfoil().polars[0], form, SeparationConstruction::monotone);
    const auto t = read_csv(data_path(std::string("ua/") + file));
    int beyond_nonzero_in_openfast = 0;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      const double al = m.alpha_rad[i];
      if (al < m.alpha_f_zero_upper && al > m.alpha_f_zero_lower) {
        EXPECT_NEAR(m.f_st[i], t.at(i, "f_st"), kAfiPrinted) << to_string(form) << " alpha " << al * kDegPerRad;
        EXPECT_NEAR(m.c_fs[i], t.at(i, col), kAfiPrinted) << to_string(form) << " alpha " << al * kDegPerRad;
      } else {
        EXPECT_EQ(m.f_st[i], 0.0) << to_string(form) << " alpha " << al * kDegPerRad;
        if (t.at(i, "f_st") > 0.01) ++beyond_nonzero_in_openfast;
      }
    }
    // OpenFAST's f_st rises again there: 0.60 at 12 deg (hgm), the hump to 0.06 near 35 deg (hgm_vortex).
    EXPECT_GT(beyond_nonzero_in_openfast, 0) << to_string(form);
  }
}

TEST(MonotoneSeparation, QuasiStaticMixReproducesTheTableAtEveryAngle) {
  // f C_fa + (1 - f) C_fs equals the static C_L (hgm) or C_n (hgm_vortex) wherever f < 1, also between
  // table angles, at each table's Reynolds number.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ua(-kPi, kPi);
  const double res[] = {2e4, 4e4, 8e4, 1.6e5};
  for (auto form : {DynamicStallFormulation::hgm, DynamicStallFormulation::hgm_vortex}) {
    const DynamicStallTables t(default_aerofoil(), form, SeparationConstruction::monotone);
    int checked = 0;
    for (int k = 0; k < 4000; ++k) {
      const double al = ua(rng), re = res[k % 4];
      const auto p = t.parameters(re);
      const auto s = t.at(al, p);
      if (s.f_st >= 1.0) continue;
      const double target = uses_normal_force(form) ? s.cn : s.coefficients.cl;
      EXPECT_NEAR(s.f_st * s.c_fa + (1.0 - s.f_st) * s.c_fs, target, 1e-12) << al << " " << re;
      ++checked;
    }
    EXPECT_GT(checked, 3000);
  }
}

TEST(MonotoneSeparation, ContinuousInAlphaBetweenTables) {
  // At Re = 30,000 (between the 20,000 and 40,000 tables, whose first zeros differ by about 3 deg) f_st
  // must not jump: on a 0.001 deg grid no step exceeds what its slope allows.
  for (auto form : {DynamicStallFormulation::hgm, DynamicStallFormulation::hgm_vortex}) {
    const DynamicStallTables t(default_aerofoil(), form, SeparationConstruction::monotone);
    const auto p = t.parameters(3e4);
    double prev = t.at(0.0, p).f_st, worst = 0.0;
    for (int k = 1; k <= 30000; ++k) {
      const double f = t.at(k * 0.001 * kRadPerDeg, p).f_st;
      worst = std::max(worst, std::abs(f - prev));
      prev = f;
    }
    EXPECT_LT(worst, 2e-3) << to_string(form);  // a step of 0.001 deg at |df/dalpha| up to ~100 /rad
  }
}

TEST(MonotoneSeparation, FirstZerosLieOutsideTheAttachedRangeOfEveryDefaultTable) {
  // Regression: a zero-lift angle a round-off below a table angle must not make that angle the first zero.
  for (auto form : {DynamicStallFormulation::hgm, DynamicStallFormulation::hgm_vortex}) {
    const DynamicStallTables t(default_aerofoil(), form, SeparationConstruction::monotone);
    for (const UaTableParameters& p : t.report()) {
      if (!p.usable) continue;
      EXPECT_GT(p.alpha_f_zero_upper, p.alpha_upper) << to_string(form) << " Re " << p.reynolds;
      EXPECT_LT(p.alpha_f_zero_lower, p.alpha_lower) << to_string(form) << " Re " << p.reynolds;
      EXPECT_GT(p.alpha_f_zero_upper, 5.0 * kRadPerDeg) << to_string(form) << " Re " << p.reynolds;
      EXPECT_GT(p.alpha1, p.alpha_upper) << to_string(form) << " Re " << p.reynolds;
      EXPECT_LT(p.alpha1, p.alpha_f_zero_upper) << to_string(form) << " Re " << p.reynolds;
    }
  }
}

TEST(DynamicStallTables, SeparationPointAloneIsTheFullLookupsToTheBit) {
  // f_st_at (the march's and the closed form's target) reads C_L only; it must be at().f_st exactly, values
  // and derivatives, for every formulation and construction, inside, between and outside the tables' Re, and
  // the C_L-only table read must be lookup_table's C_L. Angles over the whole circle and beyond it (wrapped).
  for (auto form : {DynamicStallFormulation::hgm, DynamicStallFormulation::hgm_vortex, DynamicStallFormulation::oye}) {
    for (auto c : {SeparationConstruction::monotone, SeparationConstruction::openfast}) {
      const DynamicStallTables t(default_aerofoil(), form, c);
      for (double re : {1.5e4, 2e4, 3e4, 5.5e4, 1e5, 1e7}) {
        const auto p = t.parameters(re);
        const auto pj = t.parameters(Jet<2>::variable(re, 1));
        for (int k = -4000; k <= 4000; ++k) {
          const double a = k * 0.0011;  // -4.4 .. 4.4 rad, off the table angles
          ASSERT_EQ(t.f_st_at(a, p), t.at(a, p).f_st) << to_string(form) << " Re " << re << " alpha " << a;
          const Jet<2> aj = Jet<2>::variable(a, 0);
          const Jet<2> fj = t.f_st_at(aj, pj), gj = t.at(aj, pj).f_st;
          ASSERT_EQ(fj.v, gj.v) << to_string(form) << " Re " << re << " alpha " << a;
          ASSERT_EQ(fj.d[0], gj.d[0]) << to_string(form) << " Re " << re << " alpha " << a;
          ASSERT_EQ(fj.d[1], gj.d[1]) << to_string(form) << " Re " << re << " alpha " << a;
          for (std::size_t i = 0; i < t.lookup().table_count(); ++i)
            ASSERT_EQ(t.lookup().lookup_table_cl(a, i), t.lookup().lookup_table(a, i).cl) << i << " alpha " << a;
        }
      }
    }
  }
}

TEST(DynamicStallTables, TablesWithoutAPositiveLiftSlopeAreLeftOut) {
  const DynamicStallTables t(default_aerofoil(), DynamicStallFormulation::hgm, SeparationConstruction::monotone);
  ASSERT_EQ(t.report().size(), 5u);
  EXPECT_FALSE(t.report()[0].usable);  // Re 10,000: C_L negative from 1 to 12 deg
  EXPECT_NE(t.report()[0].reason.find("lift slope"), std::string::npos);
  for (std::size_t i = 1; i < 5; ++i) EXPECT_TRUE(t.report()[i].usable) << i;
  EXPECT_EQ(t.lookup().table_count(), 4u);
  EXPECT_DOUBLE_EQ(t.lookup().min_reynolds(), 2e4);
  EXPECT_EQ(t.parameters(1.5e4).re.clamped, -1);
  // No usable table at all is an error, not a silent model.
  Aerofoil only10k = default_aerofoil();
  only10k.polars = {only10k.polars[0]};
  EXPECT_THROW(DynamicStallTables(only10k, DynamicStallFormulation::hgm, SeparationConstruction::monotone),
               std::invalid_argument);
}

TEST(DynamicStallTables, GivenCoefficientsReplaceDerivedOnes) {
  Aerofoil a = oracle_airfoil();
  a.polars[0].ua_coefficients = {{"C_lalpha", 6.0, 0}, {"Cn1", 0.5, 0}, {"alphaUpper", 3.0, 0}};
  const UaTableParameters p = derive_ua_parameters(a.polars[0], DynamicStallFormulation::hgm, SeparationConstruction::openfast);
  EXPECT_DOUBLE_EQ(p.c_lalpha, 6.0);
  EXPECT_DOUBLE_EQ(p.cn1, 0.5);
  EXPECT_NEAR(p.alpha_upper, 3.0 * kRadPerDeg, 1e-15);
}

}  // namespace
}  // namespace cyclo::rotor
