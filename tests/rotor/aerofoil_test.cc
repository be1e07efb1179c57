// Aerofoil tables (MODEL 11.1): readers, validation, mirroring, lookup, derived quantities.
#include "cyclo/rotor/aerofoil.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "cyclo/rotor/aerofoil_io.h"
#include "cyclo/rotor/rotor.h"
#include "stall_test_util.h"

namespace cyclo::rotor {
namespace {

using test::data_path;
using test::slurp;

// Lookups are linear interpolation of tabulated values: exact to round-off.
constexpr double kRoundOff = 1e-12;

std::string polar_csv(int re) {
  char name[64];
  std::snprintf(name, sizeof name, "naca0018_re%06d.csv", re);
  return slurp(std::string(CYCLO_TEST_DATA_DIR) + "/../../optimiser/rotor/data/" + name);
}

// The expected line of an error, read from the message "source:line: ...".
int line_of(const AerofoilError& e) { return e.line(); }

TEST(AerofoilCsv, HalfTableMirroredEqualsTheOracleAirfoilFile) {
  // Independent route: the AeroDyn file the OpenFAST oracle ran on was mirrored from the same CSV by its
  // authors (tests/data/ua/README.md), so our mirror of the CSV must equal its 97 rows.
  const Aerofoil csv = parse_csv(polar_csv(40000), "naca0018_re040000.csv", 4e4);
  const Aerofoil dat = parse_aerodyn(slurp(data_path("ua/naca0018_re040000.dat")), "naca0018_re040000.dat");
  ASSERT_EQ(csv.polars.size(), 1u);
  ASSERT_EQ(dat.polars.size(), 1u);
  const AerofoilPolar& a = csv.polars[0];
  const AerofoilPolar& b = dat.polars[0];
  ASSERT_EQ(a.alpha_deg.size(), 97u);
  ASSERT_EQ(b.alpha_deg.size(), 97u);
  for (std::size_t i = 0; i < 97; ++i) {
    EXPECT_EQ(a.alpha_deg[i], b.alpha_deg[i]) << i;
    EXPECT_NEAR(a.cl[i], b.cl[i], 1e-15) << i;
    EXPECT_NEAR(a.cd[i], b.cd[i], 1e-15) << i;
  }
  EXPECT_FALSE(a.has_cm);
  EXPECT_TRUE(b.has_cm);  // a Cm column of zeros
  EXPECT_DOUBLE_EQ(b.reynolds, 4e4);
  EXPECT_TRUE(b.include_ua_data);
  EXPECT_TRUE(b.ua_coefficients.empty());
  EXPECT_DOUBLE_EQ(dat.relative_thickness, 0.18);
  // Mirrored rows name the line of the row they mirror (row -7 deg is the copy of the 7 deg row).
  const int line_7 = a.row_line[48 + 7];
  EXPECT_EQ(a.row_line[48 - 7], line_7);
  EXPECT_EQ(a.alpha_deg[48 - 7], -7.0);
}

TEST(AerofoilLookup, LinearInAlphaSymmetricAndWrapped) {
  const AerofoilLookup t(parse_csv(polar_csv(40000), "re40k", 4e4));
  const double d = kRadPerDeg;
  // Midway between 7 deg (0.4758) and 8 deg (0.4428).
  auto c = t.lookup(7.5 * d, 4e4);
  EXPECT_NEAR(c.cl, 0.5 * (0.4758 + 0.4428), kRoundOff);
  EXPECT_NEAR(c.cd, 0.5 * (0.0282 + 0.0303), kRoundOff);
  EXPECT_NEAR(c.dcl_dalpha, (0.4428 - 0.4758) / d, 1e-9);
  EXPECT_EQ(c.reynolds_clamped, 0);  // one table: never clamped
  // Symmetry of the mirrored section.
  for (double a : {0.3, 3.7, 11.0, 27.5, 95.0, 172.0}) {
    const auto p = t.lookup(a * d, 4e4), m = t.lookup(-a * d, 4e4);
    EXPECT_NEAR(m.cl, -p.cl, kRoundOff) << a;
    EXPECT_NEAR(m.cd, p.cd, kRoundOff) << a;
  }
  // A full turn changes nothing.
  EXPECT_NEAR(t.lookup(7.5 * d + 2.0 * kPi, 4e4).cl, c.cl, kRoundOff);
  EXPECT_NEAR(t.lookup(7.5 * d - 4.0 * kPi, 4e4).cl, c.cl, kRoundOff);
  // At a table angle the derivative is the segment above (right derivative).
  const auto k = t.lookup(8.0 * d, 4e4);
  EXPECT_NEAR(k.cl, 0.4428, kRoundOff);
  EXPECT_NEAR(k.dcl_dalpha, (0.3544 - 0.4428) / d, 1e-9);
}

TEST(AerofoilLookup, JetDerivativeIsTheSegmentSlope) {
  const AerofoilLookup t(default_aerofoil());
  using J = Jet<2>;
  const double a = 5.3 * kRadPerDeg, re = 3e4;
  const J aj = J::variable(a, 0), rj = J::variable(re, 1);
  const auto c = t.lookup(aj, rj);
  const auto cd = t.lookup(a, re);
  EXPECT_NEAR(c.cl.v, cd.cl, 1e-15);
  EXPECT_NEAR(c.cl.d[0], cd.dcl_dalpha, 1e-12);
  // d/dRe by central differences (the table is linear in log Re inside a bracket).
  const double h = 1.0;
  const double fd = (t.lookup(a, re + h).cl - t.lookup(a, re - h).cl) / (2.0 * h);
  EXPECT_NEAR(c.cl.d[1], fd, 1e-9 * std::abs(fd) + 1e-15);
}

TEST(AerofoilLookup, LinearInLogReynoldsAndClampedOutside) {
  const Aerofoil& a = default_aerofoil();
  const AerofoilLookup t(a);
  const double al = 6.0 * kRadPerDeg;
  const double lo = t.lookup_table(al, 1).cl, hi = t.lookup_table(al, 2).cl;  // 20,000 and 40,000
  // The geometric mean of 2e4 and 4e4 is midway in log Re.
  const auto mid = t.lookup(al, std::sqrt(2e4 * 4e4));
  EXPECT_NEAR(mid.cl, 0.5 * (lo + hi), kRoundOff);
  EXPECT_EQ(mid.reynolds_clamped, 0);
  const double w = std::log(3e4 / 2e4) / std::log(2.0);
  EXPECT_NEAR(t.lookup(al, 3e4).cl, lo + w * (hi - lo), kRoundOff);
  // Outside the range: nearest table, flagged.
  const auto below = t.lookup(al, 5e3), above = t.lookup(al, 1e6);
  EXPECT_EQ(below.reynolds_clamped, -1);
  EXPECT_EQ(above.reynolds_clamped, +1);
  EXPECT_NEAR(below.cl, t.lookup_table(al, 0).cl, kRoundOff);
  EXPECT_NEAR(above.cl, t.lookup_table(al, 4).cl, kRoundOff);
  EXPECT_EQ(t.lookup(al, 1e4).reynolds_clamped, 0);  // at a table's Re: not clamped
  EXPECT_EQ(t.lookup(al, -1.0).reynolds_clamped, -1);  // nonsense Re is clamped, not a crash
}

TEST(AerofoilProperties, DefaultTablesAsTheSourceDescribesThem) {
  const Aerofoil& a = default_aerofoil();
  ASSERT_EQ(a.polars.size(), 5u);
  const double re[] = {1e4, 2e4, 4e4, 8e4, 1.6e5};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(a.polars[i].reynolds, re[i]);
    EXPECT_EQ(a.polars[i].alpha_deg.front(), -180.0);
    EXPECT_EQ(a.polars[i].alpha_deg.back(), 180.0);
  }
  EXPECT_NE(a.description.find("anomalous"), std::string::npos);
  const AerofoilLookup t(a);
  // C_L,max and its angle: the table notes in each CSV header (Re 20k: "peaks at 0.1788 (4-5 deg)").
  struct Peak { std::size_t table; double cl, alpha; };
  for (const Peak& p : {Peak{1, 0.1788, 4.0}, Peak{2, 0.4758, 7.0}, Peak{3, 0.6606, 9.0}, Peak{4, 0.7949, 10.0}}) {
    EXPECT_DOUBLE_EQ(t.properties(p.table).cl_max, p.cl) << p.table;
    EXPECT_DOUBLE_EQ(t.properties(p.table).alpha_cl_max_deg, p.alpha) << p.table;
    EXPECT_DOUBLE_EQ(t.properties(p.table).cl_min, -p.cl) << p.table;  // symmetric section
  }
  // Lift slope at zero lift: OpenFAST derived C_lalpha = 5.36288 /rad from the 40,000 table (ua_params.csv,
  // 5 decimals); it is the least-squares slope through -1, 0, 1 deg, 0.0936 per deg.
  EXPECT_NEAR(t.properties(2).lift_slope_per_rad, 5.36288, 5e-6);
  EXPECT_NEAR(t.properties(2).lift_slope_per_rad, 0.0936 / kRadPerDeg, 1e-12);
  EXPECT_NEAR(t.properties(2).zero_lift_angle_deg, 0.0, 1e-12);
  EXPECT_EQ(t.properties(2).fit_points, 3);
  EXPECT_DOUBLE_EQ(t.properties(2).cd_min, 0.0214);
  // The 10,000 table's lift falls from zero at small positive angles: a negative slope, reported as such.
  EXPECT_LT(t.properties(0).lift_slope_per_rad, 0.0);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_TRUE(t.properties(i).ends_match);
}

TEST(AerofoilProperties, LiftingLineScale) {
  // MODEL 2 defaults: a0 = 5.2 /rad, AR = 0.23 / 0.05 = 4.6; a = a0 / (1 + a0 / (pi AR)) (5.23).
  const double a0 = 5.2, ar = 4.6;
  const double a = a0 / (1.0 + a0 / (kPi * ar));
  EXPECT_NEAR(finite_span_lift_slope(a0, ar), a, 1e-15);
  EXPECT_NEAR(lifting_line_scale(a0, ar), a / a0, 1e-15);
}

// --- Readers: every bad table names its line. ---

struct BadCsv {
  const char* what;
  const char* text;
  double re;
  int line;
  const char* phrase;
};

class BadCsvTable : public ::testing::TestWithParam<BadCsv> {};

TEST_P(BadCsvTable, ErrorNamesTheLine) {
  const BadCsv& c = GetParam();
  try {
    parse_csv(c.text, "t.csv", c.re);
    FAIL() << c.what << ": no error";
  } catch (const AerofoilError& e) {
    EXPECT_EQ(e.source(), "t.csv") << c.what;
    EXPECT_EQ(line_of(e), c.line) << c.what << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(c.phrase), std::string::npos) << c.what << ": " << e.what();
  }
}

// Full-circle tables with 30-deg steps need 13 rows; these helpers keep the cases readable.
#define CIRCLE_TAIL "-150,0,1\n-120,0,1\n-90,0,1\n-60,0,1\n-30,0,1\n0,0,0.02\n30,0,1\n60,0,1\n90,0,1\n120,0,1\n150,0,1\n180,0,1\n"

INSTANTIATE_TEST_SUITE_P(
    Cases, BadCsvTable,
    ::testing::Values(
        BadCsv{"unsorted", "alpha_deg,cl,cd\n-180,0,1\n" "-150,0,1\n-120,0,1\n-130,0,1\n-90,0,1\n", 1e5, 5, "increasing"},
        BadCsv{"repeated", "# c\nalpha_deg,cl,cd\n-180,0,1\n-150,0,1\n-150,0,1\n", 1e5, 5, "repeated"},
        BadCsv{"nan", "alpha_deg,cl,cd\n-180,0,1\n-150,nan,1\n" CIRCLE_TAIL, 1e5, 3, "C_L is not a finite"},
        BadCsv{"one point", "alpha_deg,cl,cd\n0,0,0.02\n", 1e5, 2, "at least 2 rows"},
        BadCsv{"gap", "alpha_deg,cl,cd\n-180,0,1\n-140,0,1\n", 1e5, 3, "larger than the 30 deg"},
        BadCsv{"zero Re", "alpha_deg,cl,cd\n-180,0,1\n" CIRCLE_TAIL, 0.0, 0, "Reynolds number must be"},
        BadCsv{"negative Re", "alpha_deg,cl,cd\n-180,0,1\n" CIRCLE_TAIL, -3.0, 0, "Reynolds number must be"},
        // Found by fuzz_aerofoil_tables: accepted, then written as 1e-316 in millions, read back as 9.99999984e-311.
        BadCsv{"subnormal Re", "alpha_deg,cl,cd\n-180,0,1\n" CIRCLE_TAIL, 1e-310, 0, "Reynolds number must be at least"},
        BadCsv{"not full circle", "alpha_deg,cl,cd\n-170,0,1\n-150,0,1\n" "-120,0,1\n", 1e5, 2, "first angle must be -180"},
        BadCsv{"short of 180", "alpha_deg,cl,cd\n-180,0,1\n-150,0,1\n-120,0,1\n-90,0,1\n-60,0,1\n-30,0,1\n0,0,1\n"
                               "30,0,1\n60,0,1\n90,0,1\n120,0,1\n150,0,1\n170,0,1\n", 1e5, 14, "last angle must be 180"},
        BadCsv{"asymmetric half", "alpha_deg,cl,cd\n0,0.1,0.02\n30,1,1\n60,1,1\n90,0,1\n120,-1,1\n150,-1,1\n180,0,1\n",
               1e5, 2, "must be 0"},
        BadCsv{"header", "alpha,lift,drag\n0,0,0\n", 1e5, 1, "expected the header"},
        BadCsv{"text value", "alpha_deg,cl,cd\n-180,0,x\n", 1e5, 2, "cd must be a number"},
        BadCsv{"columns", "alpha_deg,cl,cd\n-180,0,1,0\n", 1e5, 2, "expected 3 values"},
        BadCsv{"too many", "-180,0,1,0,9\n", 1e5, 1, "3 or 4 comma-separated"},
        BadCsv{"empty", "# nothing\n", 1e5, 0, "at least 2 rows"},
        BadCsv{"infinite", "alpha_deg,cl,cd\n-180,0,1e999\n" CIRCLE_TAIL, 1e5, 2, "C_D is not a finite"}));

TEST(AerofoilCsv, HalfTableAndCmColumnAccepted) {
  const Aerofoil a = parse_csv("alpha_deg,cl,cd,cm\n0,0,0.02,0\n10,1,0.1,-0.01\n30,1,0.5,-0.1\n60,1,1,-0.2\n"
                               "90,0,1.2,-0.3\n120,-1,1,-0.2\n150,-1,0.5,-0.1\n180,0,0.03,0 # end\n",
                               "h.csv", 2e5);
  const AerofoilPolar& p = a.polars[0];
  EXPECT_TRUE(p.has_cm);
  ASSERT_EQ(p.alpha_deg.size(), 15u);
  EXPECT_EQ(p.alpha_deg.front(), -180.0);
  EXPECT_DOUBLE_EQ(p.cm[0 + 7 - 1], 0.01);  // C_M(-10) = -C_M(10)
  EXPECT_DOUBLE_EQ(p.cl[6], -1.0);
}

struct BadDat {
  const char* what;
  std::string text;
  int line;
  const char* phrase;
};

std::string dat_head(const std::string& tables_and_more) {
  return "! header comment\n1 InterpOrd\n0.2 RelThickness\n1 NonDimArea\n0 NumCoords\n" + tables_and_more;
}
std::string dat_rows13(const std::string& cl_at_0 = "0") {
  return "-180 0 1 0\n-150 0 1 0\n-120 0 1 0\n-90 0 1 0\n-60 0 1 0\n-30 0 1 0\n0 " + cl_at_0 +
         " 0.02 0\n30 0 1 0\n60 0 1 0\n90 0 1 0\n120 0 1 0\n150 0 1 0\n180 0 1 0\n";
}

TEST(AerofoilDat, BadFilesNameTheLine) {
  const std::string ok_table = "0.1 Re\n0 UserProp\nFalse InclUAdata\n13 NumAlf\n" + dat_rows13();
  // Line numbers: the head above is lines 1-5; NumTabs is line 6; a table then starts on line 7.
  const std::vector<BadDat> cases = {
      {"missing NumTabs", dat_head("0.1 Re\n"), 6, "expected a line 'value NumTabs'"},
      {"NumTabs zero", dat_head("0 NumTabs\n"), 6, "NumTabs must be >= 1"},
      {"cubic", "3 InterpOrd\n1 NonDimArea\n0 NumCoords\n1 NumTabs\n", 1, "cubic splines"},
      {"Re text", dat_head("1 NumTabs\nabc Re\n"), 7, "Re must be a number"},
      {"Re zero", dat_head("1 NumTabs\n0 Re\n0 UserProp\nFalse InclUAdata\n13 NumAlf\n" + dat_rows13()), 7,
       "Reynolds number must be"},
      // A normal Re (1e-304) whose value in millions, as the file gives it, is subnormal.
      {"Re subnormal in millions", dat_head("1 NumTabs\n1e-310 Re\n0 UserProp\nFalse InclUAdata\n13 NumAlf\n" + dat_rows13()),
       7, "Reynolds number must be at least 2.225073859e-302"},
      {"NumAlf too large", dat_head("1 NumTabs\n0.1 Re\n0 UserProp\nFalse InclUAdata\n14 NumAlf\n" + dat_rows13()),
       23, "the file ends after 13 of the NumAlf = 14"},
      {"short row", dat_head("1 NumTabs\n0.1 Re\n0 UserProp\nFalse InclUAdata\n2 NumAlf\n-180 0\n180 0 1\n"), 11,
       "expected a table row"},
      {"unknown UA line", dat_head("1 NumTabs\n0.1 Re\n0 UserProp\nTrue InclUAdata\n3.0 T_f0\n1 Tf9\n"), 11,
       "expected a UA coefficient line or NumAlf"},
      {"twice", dat_head("1 NumTabs\n0.1 Re\n0 UserProp\nTrue InclUAdata\n3.0 T_f0\n4 t_f0\n"), 11, "given twice"},
      {"bad UA value", dat_head("1 NumTabs\n0.1 Re\n0 UserProp\nTrue InclUAdata\nfast T_f0\n"), 10,
       "T_f0 must be a finite number"},
      {"bad logical", dat_head("1 NumTabs\n0.1 Re\n0 UserProp\nmaybe InclUAdata\n"), 9, "True or False"},
      {"repeated angle", dat_head("1 NumTabs\n0.1 Re\n0 UserProp\nFalse InclUAdata\n3 NumAlf\n-180 0 1\n-180 0 1\n180 0 1\n"),
       12, "repeated"},
      {"gap", dat_head("1 NumTabs\n0.1 Re\n0 UserProp\nFalse InclUAdata\n2 NumAlf\n-180 0 1\n180 0 1\n"), 12,
       "larger than the 30 deg"},
      {"mixed columns", dat_head("1 NumTabs\n0.1 Re\n0 UserProp\nFalse InclUAdata\n2 NumAlf\n-180 0 1 0\n180 0 1\n"), 12,
       "columns"},
      {"same Re twice", dat_head("2 NumTabs\n" + ok_table + ok_table), 24, "same Reynolds number"},
      {"Re decreasing", dat_head("2 NumTabs\n" + ok_table + "0.05 Re\n0 UserProp\nFalse InclUAdata\n13 NumAlf\n" +
                                   dat_rows13()),
       24, "increasing order of Reynolds"},
      {"trailing data", dat_head("1 NumTabs\n" + ok_table + "5 Extra\n"), 24, "unexpected data after the last"},
      {"include", "@other.dat\n", 1, "include files"},
      {"NaN in row", dat_head("1 NumTabs\n0.1 Re\n0 UserProp\nFalse InclUAdata\n13 NumAlf\n" +
                              std::string("-180 0 1 0\n-150 NaN 1 0\n") + dat_rows13().substr(22)),
       12, "C_L is not a finite"},
      {"half table asymmetric", dat_head("1 NumTabs\n0.1 Re\n0 UserProp\nFalse InclUAdata\n7 NumAlf\n0 0.2 0.02 0\n"
                                         "30 1 1 0\n60 1 1 0\n90 0 1 0\n120 -1 1 0\n150 -1 1 0\n180 0 1 0\n"),
       11, "must be 0"},
  };
  for (const BadDat& c : cases) {
    try {
      parse_aerodyn(c.text, "f.dat");
      ADD_FAILURE() << c.what << ": no error";
    } catch (const AerofoilError& e) {
      EXPECT_EQ(e.source(), "f.dat") << c.what;
      EXPECT_EQ(e.line(), c.line) << c.what << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(c.phrase), std::string::npos) << c.what << ": " << e.what();
    }
  }
}

TEST(AerofoilDat, TwoReynoldsTablesRoundTrip) {
  // Two tables (20,000 and 40,000) with UA coefficient lines, one with C_M; written and read back.
  Aerofoil a = default_aerofoil();
  a.polars = {a.polars[1], a.polars[2]};
  a.name = "roundtrip";
  a.description = "two tables\nsecond line";
  a.polars[0].include_ua_data = true;
  a.polars[0].ua_coefficients = {{"alpha0", 0.0, 0}, {"T_f0", std::nullopt, 0}, {"Cn1", 0.4, 0}};
  a.polars[1].has_cm = true;
  for (std::size_t i = 0; i < a.polars[1].cm.size(); ++i) a.polars[1].cm[i] = -0.01 * std::sin(a.polars[1].alpha_deg[i] * kRadPerDeg);
  a.polars[1].user_prop = 0.5;
  const std::string text = write_aerodyn(a);
  const Aerofoil b = parse_aerodyn(text, "roundtrip");
  EXPECT_EQ(b.description, a.description);
  EXPECT_DOUBLE_EQ(b.relative_thickness, a.relative_thickness);
  ASSERT_EQ(b.polars.size(), 2u);
  for (std::size_t t = 0; t < 2; ++t) {
    const AerofoilPolar& p = a.polars[t];
    const AerofoilPolar& q = b.polars[t];
    EXPECT_EQ(q.reynolds, p.reynolds) << t;  // Re in millions reads back to the same double
    EXPECT_EQ(q.user_prop, p.user_prop);
    EXPECT_EQ(q.has_cm, p.has_cm);
    EXPECT_EQ(q.include_ua_data, p.include_ua_data);
    ASSERT_EQ(q.alpha_deg.size(), p.alpha_deg.size());
    for (std::size_t i = 0; i < p.alpha_deg.size(); ++i) {
      EXPECT_EQ(q.alpha_deg[i], p.alpha_deg[i]);
      EXPECT_EQ(q.cl[i], p.cl[i]);
      EXPECT_EQ(q.cd[i], p.cd[i]);
      EXPECT_EQ(q.cm[i], p.cm[i]);
    }
    ASSERT_EQ(q.ua_coefficients.size(), p.ua_coefficients.size());
    for (std::size_t i = 0; i < p.ua_coefficients.size(); ++i) {
      EXPECT_EQ(q.ua_coefficients[i].name, p.ua_coefficients[i].name);
      EXPECT_EQ(q.ua_coefficients[i].value, p.ua_coefficients[i].value);
    }
  }
  // And once more: the written text is a fixed point.
  EXPECT_EQ(write_aerodyn(b), text);
}

TEST(AerofoilDat, OptionalLinesAndFortranNumbers) {
  const Aerofoil a = parse_aerodyn("!c\n\"DEFAULT\" InterpOrd ! x\n1 NonDimArea\n2 NumCoords\n0.25 0\n0.1 0.05\n"
                                   "\"unused\" BL_file\n1 NumTabs\n1.0D-01 Re\n0 Ctrl\nTrue InclUAdata\n"
                                   "-2.0 alpha0\ndefault T_p\n13 NumAlf\n" + dat_rows13(),
                                   "o.dat");
  EXPECT_DOUBLE_EQ(a.polars[0].reynolds, 1e5);
  ASSERT_TRUE(a.polars[0].ua_value("alpha0").has_value());
  EXPECT_DOUBLE_EQ(*a.polars[0].ua_value("alpha0"), -2.0);
  EXPECT_FALSE(a.polars[0].ua_value("T_p").has_value());  // "default"
  EXPECT_EQ(a.polars[0].ua_coefficients.size(), 2u);
}

TEST(AerofoilReaders, NeverCrashOnMutatedInput) {
  // A small deterministic fuzz: random byte edits of a valid file either parse or raise AerofoilError.
  const std::string base = slurp(data_path("ua/naca0018_re040000.dat"));
  const std::string csv = polar_csv(20000);
  std::mt19937 rng(12345);
  const char alphabet[] = "0123456789.-+eEdD \t\n!#,\"'xNaNinf@";
  int parsed = 0, rejected = 0;
  for (int iter = 0; iter < 400; ++iter) {
    std::string t = iter % 2 ? base : csv;
    const int edits = 1 + static_cast<int>(rng() % 6);
    for (int e = 0; e < edits && !t.empty(); ++e) {
      const std::size_t pos = rng() % t.size();
      switch (rng() % 3) {
        case 0: t[pos] = alphabet[rng() % (sizeof alphabet - 1)]; break;
        case 1: t.erase(pos, 1 + rng() % 20); break;
        default: t.insert(pos, 1, alphabet[rng() % (sizeof alphabet - 1)]); break;
      }
    }
    try {
      if (iter % 2) {
        parse_aerodyn(t, "fuzz.dat");
      } else {
        parse_csv(t, "fuzz.csv", 2e4);
      }
      ++parsed;
    } catch (const AerofoilError&) {
      ++rejected;
    }
  }
  EXPECT_EQ(parsed + rejected, 400);
  EXPECT_GT(rejected, 0);
}

TEST(AerofoilValidation, BuiltInCodeNamesTheRow) {
  Aerofoil a;
  a.name = "code";
  AerofoilPolar p;
  p.reynolds = 1e5;
  p.alpha_deg = {-180, -150, -150, 180};
  p.cl = p.cd = p.cm = {0, 0, 0, 0};
  a.polars = {p};
  try {
    validate_aerofoil(a);
    FAIL();
  } catch (const AerofoilError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_NE(std::string(e.what()).find("(row 3)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cyclo::rotor
