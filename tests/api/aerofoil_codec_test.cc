// Stored aerofoils in the api: the definition document in its three formats, and rotor.aerofoil as a stored
// name, resolved before the core sees it (the same model as the table given inline; an error without a store).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cyclo/api/aerofoil.h"
#include "cyclo/api/performance.h"
#include "cyclo/rotor/aerofoil_io.h"

namespace cyclo::api {
namespace {

// A symmetric half table (0..180 deg, steps under 30 deg) with C_M, as CSV text and as JSON arrays.
const std::vector<double> kAlpha = {0, 10, 20, 30, 60, 90, 120, 150, 170, 180};
double cl_of(double a) { return a == 0 || a == 180 ? 0.0 : std::sin(2 * a * rotor::kRadPerDeg); }
double cd_of(double a) { return 0.02 + 1.8 * std::pow(std::sin(a * rotor::kRadPerDeg), 2); }
double cm_of(double a) { return a == 0 || a == 180 ? 0.0 : -0.1 * std::sin(a * rotor::kRadPerDeg); }

std::string g17(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string csv_text() {
  std::string t = "alpha_deg,cl,cd,cm\n";
  for (double a : kAlpha) t += g17(a) + "," + g17(cl_of(a)) + "," + g17(cd_of(a)) + "," + g17(cm_of(a)) + "\n";
  return t;
}

json json_table(double re) {
  json alpha = json::array(), cl = json::array(), cd = json::array(), cm = json::array();
  for (double a : kAlpha) {
    alpha.push_back(a);
    cl.push_back(cl_of(a));
    cd.push_back(cd_of(a));
    cm.push_back(cm_of(a));
  }
  return {{"reynolds", re}, {"alpha_deg", alpha}, {"cl", cl}, {"cd", cd}, {"cm", cm}};
}

TEST(AerofoilDefinition, CsvAndJsonArraysOfTheSameTableStoreTheSameTables) {
  const AerofoilDefinition c = decode_aerofoil_definition(
      {{"name", "t"}, {"format", "csv"}, {"reynolds", 50000}, {"text", csv_text()}});
  const AerofoilDefinition j = decode_aerofoil_definition({{"name", "t"}, {"format", "json"}, {"tables", {json_table(50000)}}});
  const rotor::Aerofoil a = stored_aerofoil(c.aerodyn, "t"), b = stored_aerofoil(j.aerodyn, "t");
  ASSERT_EQ(a.polars.size(), 1u);
  ASSERT_EQ(b.polars.size(), 1u);
  EXPECT_EQ(a.polars[0].alpha_deg, b.polars[0].alpha_deg);
  EXPECT_EQ(a.polars[0].cl, b.polars[0].cl);
  EXPECT_EQ(a.polars[0].cd, b.polars[0].cd);
  EXPECT_EQ(a.polars[0].cm, b.polars[0].cm);
  EXPECT_EQ(a.polars[0].alpha_deg.front(), -180.0);  // mirrored
  EXPECT_EQ(a.polars[0].alpha_deg.size(), 2 * kAlpha.size() - 1);
  EXPECT_EQ(c.summary["tables"][0]["rows"], 2 * kAlpha.size() - 1);
  // Mirrored: C_L(-a) = -C_L(a), C_M(-a) = -C_M(a), C_D(-a) = C_D(a).
  const auto& p = a.polars[0];
  const std::size_t n = p.alpha_deg.size();
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(p.cl[i], -p.cl[n - 1 - i]);
    EXPECT_EQ(p.cd[i], p.cd[n - 1 - i]);
    EXPECT_EQ(p.cm[i], -p.cm[n - 1 - i]);
  }
}

TEST(AerofoilDefinition, BadTablesNameTheLineOrRow) {
  std::string text = csv_text();
  text.replace(text.find("\n20,"), 4, "\n5,");  // line 4 (the header is line 1) goes back from 10 (line 3) to 5 deg
  try {
    decode_aerofoil_definition({{"name", "t"}, {"format", "csv"}, {"reynolds", 5e4}, {"text", text}});
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.pointer, "/text");
    // One of the two rows out of order: the mirrored half reads -10 after -5, and names the 10 deg row's line.
    EXPECT_TRUE(e.got.rfind("line 3:", 0) == 0 || e.got.rfind("line 4:", 0) == 0) << e.got;
  }
  json t = json_table(5e4);
  t["cd"][6] = nullptr;
  try {
    decode_aerofoil_definition({{"name", "t"}, {"format", "json"}, {"tables", {t}}});
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.pointer, "/tables/0/cd/6") << e.what();
  }
  try {
    decode_aerofoil_definition({{"name", "t"}, {"format", "json"}, {"tables", {json_table(5e4), json_table(5e4)}}});
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.pointer, "/tables") << e.what();
  }
  EXPECT_THROW(decode_aerofoil_definition({{"name", "a b"}, {"format", "csv"}, {"reynolds", 5e4}, {"text", csv_text()}}), FieldError);
  EXPECT_THROW(decode_aerofoil_definition({{"format", "csv"}, {"reynolds", 5e4}, {"text", csv_text()}}), FieldError);
}

TEST(StoredAerofoilName, ResolvesToTheStoredTablesAndIsAnErrorWithoutAStore) {
  const json by_name = {{"rotor", {{"aerofoil", "n18"}}}, {"model", {{"aerodynamics", "quasi_steady_table"}}}};
  try {
    decode_performance_request(by_name);  // the CLI: no store
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.code, code::kInvalidValue);
    EXPECT_EQ(e.pointer, "/rotor/aerofoil");
  }
  const std::string stored = rotor::write_aerodyn(rotor::default_aerofoil());
  Limits limits;
  limits.aerofoils = [&](const std::string& name) -> std::optional<std::string> {
    if (name == "n18") return stored;
    return std::nullopt;
  };
  const PerformanceRequest r = decode_performance_request(by_name, limits);
  ASSERT_TRUE(r.rotor_case.rotor.aerofoil);
  const auto& got = *r.rotor_case.rotor.aerofoil;
  const auto& want = rotor::default_aerofoil();
  ASSERT_EQ(got.polars.size(), want.polars.size());
  for (std::size_t i = 0; i < want.polars.size(); ++i) {
    EXPECT_EQ(got.polars[i].reynolds, want.polars[i].reynolds);
    EXPECT_EQ(got.polars[i].cl, want.polars[i].cl);
    EXPECT_EQ(got.polars[i].cd, want.polars[i].cd);
  }
  // The same answer as the inline AeroDyn text of the same tables.
  const json inline_body = {{"rotor", {{"aerofoil", {{"format", "aerodyn"}, {"text", stored}}}}},
                            {"model", {{"aerodynamics", "quasi_steady_table"}}}};
  EXPECT_EQ(run_performance(by_name, limits)["mean"], run_performance(inline_body)["mean"]);
  try {
    decode_performance_request({{"rotor", {{"aerofoil", "n19"}}}}, limits);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.pointer, "/rotor/aerofoil");
    EXPECT_NE(e.got.find("no aerofoil of that name"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cyclo::api
