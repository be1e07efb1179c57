// The aerofoil-response operation (issue 14 item 7) against OpenFAST v4.0.5's UnsteadyAero driver outputs in
// tests/data/ua, through the request document: the sinusoidal shorthand rebuilds the driver's inputs (the .dvr
// case: c = 0.05 m, U = 6.8 m/s, k = 0.1, 1440 steps per cycle, 6 cycles, nu = 1.5e-5), the settings are the
// driver's (f_st "openfast", integrator "abm4", OpenFAST's Tu limits), the table is the oracle's AeroDyn file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../rotor/stall_test_util.h"
#include "cyclo/api/aerofoil_response.h"
#include "cyclo/rotor/aerofoil_io.h"

namespace cyclo::api {
namespace {

using rotor::test::data_path;
using rotor::test::read_csv;
using rotor::test::slurp;

// The stand-alone oracle test's tolerances (tests/rotor/dynamic_stall_test.cc): the same integrator, step and
// inputs agree to round-off over the periodic cycle (measured below 1e-13), and within 1e-7 over the start.
constexpr double kSameIntegrator = 1e-10;
constexpr double kStartTransient = 1e-7;
constexpr std::size_t kRowsPerCycle = 360;  // every 4th step written

struct Case {
  double mean_deg, amplitude_deg;
  int uamod;
};

class AerofoilResponseOracle : public ::testing::TestWithParam<Case> {};

TEST_P(AerofoilResponseOracle, TheOperationReproducesTheDriverOutputs) {
  const Case& c = GetParam();
  char file[96];
  std::snprintf(file, sizeof file, "ua/sine_k0.1_mean%g_amp%g_uamod%d.csv", c.mean_deg, c.amplitude_deg, c.uamod);
  const auto csv = read_csv(data_path(file));
  ASSERT_EQ(csv.rows.size(), 6 * kRowsPerCycle);
  const char* form = c.uamod == 4 ? "hgm" : c.uamod == 5 ? "hgm_vortex" : "oye";
  const json body = {
      {"aerodynamics", "dynamic_stall"},
      {"dynamic_stall", {{"formulation", form}, {"f_st", "openfast"}, {"integrator", "abm4"}, {"openfast_tu_limits", true}}},
      {"aerofoil", {{"format", "aerodyn"}, {"name", "naca0018_re040000.dat"}, {"text", slurp(data_path("ua/naca0018_re040000.dat"))}}},
      {"chord_m", 0.05},
      {"kinematic_viscosity_m2_s", 1.5e-5},
      {"sinusoidal", {{"mean_deg", c.mean_deg}, {"amplitude_deg", c.amplitude_deg}, {"reduced_frequency", 0.1},
                      {"cycles", 6}, {"steps_per_cycle", 1440}, {"speed_m_s", 6.8}}}};
  const json r = run_aerofoil_response(body);
  const json& s = r["series"];
  ASSERT_EQ(r["samples"].get<std::size_t>(), 4 * csv.rows.size());
  double e_in = 0, e_out = 0, e_states = 0, e_start = 0;
  for (std::size_t row = 0; row < csv.rows.size(); ++row) {
    const std::size_t k = 4 * row;
    const auto v = [&](const char* m) { return s[m][k].get<double>(); };
    // The same inputs as the driver's.
    e_in = std::max({e_in, std::abs(v("time_s") - csv.at(row, "time_s")), std::abs(v("alpha_deg") - csv.at(row, "alpha_34_deg")),
                     std::abs(v("alpha_ac_deg") - csv.at(row, "alpha_ac_deg")), std::abs(v("speed_m_s") - csv.at(row, "vrel_m_s")),
                     std::abs(v("pitch_rate_deg_s") * rotor::kRadPerDeg - csv.at(row, "omega_rad_s"))});
    const double d = std::max({std::abs(v("cl") - csv.at(row, "cl")), std::abs(v("cd") - csv.at(row, "cd")),
                               std::abs(v("cm") - csv.at(row, "cm"))});
    if (row >= 5 * kRowsPerCycle) {
      e_out = std::max(e_out, d);
      e_states = std::max({e_states, std::abs(v("alpha_e_deg") - csv.at(row, "alpha_e_deg")),
                           std::abs(v("x1_rad") - csv.at(row, "x1_rad")), std::abs(v("x2_rad") - csv.at(row, "x2_rad")),
                           std::abs(v("x4_f") - csv.at(row, "x4_f")), std::abs(v("cn") - csv.at(row, "cn")),
                           std::abs(v("cc") - csv.at(row, "cc")), std::abs(v("ua_weight") - csv.at(row, "ua_weight"))});
      if (c.uamod == 4) e_states = std::max(e_states, std::abs(v("x3") - csv.at(row, "x3_cl_p")));
      if (c.uamod == 5) e_states = std::max({e_states, std::abs(v("x3") - csv.at(row, "x3_cn_p")),
                                             std::abs(v("x5_cn_vortex") - csv.at(row, "x5_cn_vortex"))});
    } else {
      e_start = std::max(e_start, d);
    }
  }
  EXPECT_LT(e_in, 1e-9);
  EXPECT_LT(e_out, kSameIntegrator);
  EXPECT_LT(e_states, kSameIntegrator);
  EXPECT_LT(e_start, kStartTransient);
  std::printf("[ oracle   ] %s through the operation: inputs %.1e, last cycle C_L/C_D/C_M %.2e, states %.2e, cycles 0-4 %.2e\n",
              file, e_in, e_out, e_states, e_start);
}

INSTANTIATE_TEST_SUITE_P(DriverCases, AerofoilResponseOracle,
                         ::testing::Values(Case{0, 25, 4}, Case{0, 25, 5}, Case{0, 25, 6}, Case{10, 10, 4}, Case{10, 10, 5},
                                           Case{10, 10, 6}),
                         [](const auto& i) {
                           char b[48];
                           std::snprintf(b, sizeof b, "mean%g_amp%g_uamod%d", i.param.mean_deg, i.param.amplitude_deg, i.param.uamod);
                           return std::string(b);
                         });

// The time series as JSON arrays and as CSV text are the same request; quasi-steady, each sample at a table
// angle reads that row of the table exactly.
TEST(AerofoilResponse, CsvAndArraysAgreeAndTheQuasiSteadyTableReadsItsRows) {
  const rotor::Aerofoil& foil = rotor::default_aerofoil();
  const auto& p = foil.polars[2];  // Re 40 000
  ASSERT_EQ(p.reynolds, 40000.0);
  json t = json::array(), a = json::array(), v = json::array(), w = json::array();
  std::string csv = "time_s,alpha_deg,speed_m_s,pitch_rate_deg_s,reynolds\n";
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < p.alpha_deg.size(); ++i)
    if (std::abs(p.alpha_deg[i]) <= 30) rows.push_back(i);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    t.push_back(0.01 * k), a.push_back(p.alpha_deg[rows[k]]), v.push_back(6.8), w.push_back(0.0);
    char line[128];
    std::snprintf(line, sizeof line, "%.17g,%.17g,6.8,0,40000\n", 0.01 * k, p.alpha_deg[rows[k]]);
    csv += line;
  }
  const json arrays = {{"aerodynamics", "quasi_steady_table"}, {"reynolds", 40000},
                       {"time_series", {{"time_s", t}, {"alpha_deg", a}, {"speed_m_s", v}, {"pitch_rate_deg_s", w}}}};
  const json text = {{"aerodynamics", "quasi_steady_table"}, {"time_series", {{"csv", csv}}}};
  const json ra = run_aerofoil_response(arrays), rt = run_aerofoil_response(text);
  EXPECT_EQ(ra["series"]["cl"], rt["series"]["cl"]);
  EXPECT_EQ(ra["series"]["cd"], rt["series"]["cd"]);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(ra["series"]["cl"][k].get<double>(), p.cl[rows[k]]) << p.alpha_deg[rows[k]];
    EXPECT_EQ(ra["series"]["cd"][k].get<double>(), p.cd[rows[k]]) << p.alpha_deg[rows[k]];
  }
  EXPECT_EQ(ra["reynolds_clamped_samples"], 0);
}

TEST(AerofoilResponse, BadRequestsNameTheField) {
  const auto pointer_of = [](const json& body) -> std::string {
    try {
      run_aerofoil_response(body);
    } catch (const FieldError& e) {
      return e.pointer;
    }
    return "accepted";
  };
  EXPECT_EQ(pointer_of(json::object()), "/time_series");
  EXPECT_EQ(pointer_of({{"sinusoidal", json::object()}, {"time_series", json::object()}}), "/sinusoidal");
  EXPECT_EQ(pointer_of({{"time_series", {{"time_s", {0, 0.01, 0.005}}, {"alpha_deg", {0, 1, 2}}, {"speed_m_s", {6, 6, 6}},
                                         {"pitch_rate_deg_s", {0, 0, 0}}}}}),
            "/time_series/time_s/2");
  EXPECT_EQ(pointer_of({{"time_series", {{"time_s", {0, 0.01}}, {"alpha_deg", {0, 1}}, {"speed_m_s", {6}},
                                         {"pitch_rate_deg_s", {0, 0}}}}}),
            "/time_series/speed_m_s");
  EXPECT_EQ(pointer_of({{"time_series", {{"csv", "time_s,alpha_deg,speed_m_s,pitch_rate_deg_s\n0,0,6,0\n0.1,x,6,0\n"}}}}),
            "/time_series/csv");
  EXPECT_EQ(pointer_of({{"aerodynamics", "quasi_steady_table"}, {"dynamic_stall", json::object()}, {"sinusoidal", json::object()}}),
            "/dynamic_stall");
  EXPECT_EQ(pointer_of({{"aerofoil", "n18"}, {"sinusoidal", json::object()}}), "/aerofoil");  // no store here
  // The time constants' > 0 is the core's (DynamicStallOptions::validate), answered at the constant's field.
  for (const char* name : {"T_f0", "T_p", "T_V0", "T_VL"}) {
    for (double bad : {0.0, -2.0}) {
      try {
        run_aerofoil_response({{"dynamic_stall", {{name, bad}}}, {"sinusoidal", json::object()}});
        ADD_FAILURE() << name << " = " << bad << " was accepted";
      } catch (const FieldError& e) {
        EXPECT_EQ(e.pointer, std::string("/dynamic_stall/") + name);
        EXPECT_EQ(e.code, code::kOutOfRange) << name;
        EXPECT_EQ(e.got, rotor::quote(bad)) << name;
      }
    }
  }
}

}  // namespace
}  // namespace cyclo::api
