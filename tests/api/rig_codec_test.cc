// The experimental loop's documents: records in, reduced harmonics out; runs in, identified matrix and
// single step out.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "cyclo/api/campaign.h"
#include "cyclo/api/performance.h"
#include "cyclo/api/rig.h"

namespace cyclo::api {
namespace {

constexpr double kPi = std::numbers::pi;

// A record in the given units: 600 RPM, Fx = -0.1 - 0.05 cos(4 psi), Fy = 0.56 - 0.06 sin(4 psi).
json record(double time_scale = 1.0, double force_scale = 1.0, bool csv = false) {
  json t = json::array(), fx = json::array(), fy = json::array(), mz = json::array(), pulse = json::array();
  std::ostringstream text;
  text << "time,fx,fy,mz,pulse\n";
  const double rate = 4000, omega = 2 * kPi * 10.0;
  for (int i = 0; i < 8000; ++i) {
    const double ts = i / rate, psi = omega * ts;
    const double x = (-0.1 - 0.05 * std::cos(4 * psi)) / force_scale, y = (0.56 - 0.06 * std::sin(4 * psi)) / force_scale;
    const double p = std::fmod(psi, 2 * kPi) < 0.1 ? 1.0 : 0.0;
    t.push_back(ts / time_scale), fx.push_back(x), fy.push_back(y), mz.push_back(0.047), pulse.push_back(p);
    text << ts / time_scale << "," << x << "," << y << ",0.047," << p << "\n";
  }
  json units = {{"time", time_scale == 1.0 ? "s" : "ms"}, {"force", force_scale == 1.0 ? "N" : "lbf"}, {"torque", "N m"}};
  if (csv) return {{"units", units}, {"csv", text.str()}};
  return {{"units", units}, {"time", t}, {"fx", fx}, {"fy", fy}, {"mz", mz}, {"pulse", pulse}};
}

TEST(RigCodec, ReductionRecoversTheSignalInAnyStatedUnits) {
  for (const auto& [ts, fs, csv] : {std::tuple{1.0, 1.0, false}, std::tuple{1e-3, 4.4482216152605, false},
                                   std::tuple{1.0, 1.0, true}}) {
    const json r = run_reduction({{"record", record(ts, fs, csv)}});
    // 20 revolutions of samples; the pulse at t = 0 has no rising edge and the last lies past the end.
    EXPECT_EQ(r["revolutions"].get<int>(), 18);
    // A step pulse sampled at 4 kHz times each edge to 0.25 ms, 0.25 % of a revolution.
    EXPECT_NEAR(r["speed"]["rpm_mean"].get<double>(), 600.0, 600.0 * 0.0025);
    EXPECT_NEAR(r["mean"]["fy_n"].get<double>(), 0.56, 1e-6);
    const json h4x = r["channels"]["fx"]["harmonics"][3], h4y = r["channels"]["fy"]["harmonics"][3];
    EXPECT_NEAR(h4x["cosine"].get<double>(), -0.05, 2e-4);
    EXPECT_NEAR(h4y["sine"].get<double>(), -0.06, 2e-4);
    EXPECT_EQ(r["vibration"]["labels"][0], "ctx_s_4");
    EXPECT_EQ(r["vibration"]["z"].size(), 16u);
  }
}

// Record plausibility (README "Record plausibility"). The expected speeds are the record's construction
// (10 rev/s), the limits the documented constants.
TEST(RigCodec, ARecordSampledBelowFourSamplesPerSixteenPerRevPeriodIsRefused) {
  // Every 7th sample of the 4 kHz record: 571 Hz, 3.57 samples per 16/Rev period at 600 rpm (160 Hz).
  json slow = record();
  for (const char* k : {"time", "fx", "fy", "mz", "pulse"}) {
    json kept = json::array();
    for (std::size_t i = 0; i < slow[k].size(); i += 7) kept.push_back(slow[k][i]);
    slow[k] = kept;
  }
  try {
    run_reduction({{"record", slow}});
    FAIL() << "a record at 3.6 samples per 16/Rev period was reduced";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.code, code::kOutOfRange);
    EXPECT_EQ(e.pointer, "/record/time");
    EXPECT_NE(e.expected.find("at least 4 samples per 16/Rev period"), std::string::npos) << e.expected;
    EXPECT_EQ(e.got.rfind("571.4", 0), 0u) << e.got;  // 1142 intervals in 1.9985 s
  }
  // Every 6th: 667 Hz, 4.17 samples per period: reduced.
  json ok = record();
  for (const char* k : {"time", "fx", "fy", "mz", "pulse"}) {
    json kept = json::array();
    for (std::size_t i = 0; i < ok[k].size(); i += 6) kept.push_back(ok[k][i]);
    ok[k] = kept;
  }
  EXPECT_NO_THROW(run_reduction({{"record", ok}}));
}

TEST(RigCodec, ARecordsSpeedMustBeTheCampaignsWithinFivePercent) {
  const json r = run_reduction({{"record", record()}});  // 600 rpm
  EXPECT_NO_THROW(check_record_speed(r, 600.0 * (1 + 0.04), "/p"));
  EXPECT_NO_THROW(check_record_speed(r, 600.0 * (1 - 0.04), "/p"));
  for (double campaign_rpm : {600.0 * 1.07, 600.0 / 1.07, 0.6}) {
    try {
      check_record_speed(r, campaign_rpm, "/reduction/record/units/time");
      FAIL() << campaign_rpm;
    } catch (const FieldError& e) {
      EXPECT_EQ(e.code, code::kInvalidValue);
      EXPECT_EQ(e.pointer, "/reduction/record/units/time");
      // A ratio near 1000 names the time unit as the cause, with the fix.
      const bool unit = std::string(e.what()).find("labelled \"ms\" read 1000 times too fast") != std::string::npos;
      EXPECT_EQ(unit, campaign_rpm == 0.6) << e.what();
    }
  }
}

TEST(RigCodec, AThrustFarFromTheModelsIsAWarning) {
  const json r = run_reduction({{"record", record()}});  // mean thrust hypot(0.1, 0.56) = 0.5689 N
  const double thrust = std::hypot(0.1, 0.56);
  EXPECT_TRUE(record_thrust_warnings(r, thrust * 2.9).empty());
  EXPECT_TRUE(record_thrust_warnings(r, thrust / 2.9).empty());
  const json w = record_thrust_warnings(r, thrust / 1000);  // a record in N read as kN
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0]["code"], "implausible_force");
  constexpr double kResampledMeanN = 1e-5;  // the mean over whole resampled revolutions of the 4 kHz record
  EXPECT_NEAR(w[0]["measured_thrust_n"].get<double>(), thrust, kResampledMeanN);
  EXPECT_EQ(record_thrust_warnings(r, thrust * 3.1).size(), 1u);
}

TEST(RigCodec, CalibrationCorrectsAndRefusesUncoveredFrequencies) {
  json cal = {{"points", {{{"frequency_hz", 0}, {"magnitude", 2.0}, {"phase_deg", 0}},
                          {{"frequency_hz", 500}, {"magnitude", 2.0}, {"phase_deg", 0}}}}};
  const json r = run_reduction({{"record", record()}, {"calibration", {{"fx", cal}, {"fy", cal}}}});
  EXPECT_NEAR(r["corrected"]["fx"][3]["cosine"].get<double>(), -0.025, 1e-4);  // measured / |H| = 2
  EXPECT_EQ(r["vibration"]["source"], "corrected");
  cal["points"][1]["frequency_hz"] = 100;  // 16/Rev = 160 Hz not covered
  try {
    run_reduction({{"record", record()}, {"calibration", {{"fx", cal}}}});
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.pointer, "/calibration/fx");
    EXPECT_EQ(e.code, code::kInfeasible);
  }
}

// A calibration resolves into tables; the tables, given back inline or found by name, correct exactly as
// the original did.
TEST(RigCodec, ResolvedCalibrationTablesCorrectAsTheOriginal) {
  const json table = {{"points", {{{"frequency_hz", 0}, {"magnitude", 1.0}, {"phase_deg", 0}},
                                  {{"frequency_hz", 80}, {"magnitude", 1.6}, {"phase_deg", -20}},
                                  {{"frequency_hz", 500}, {"magnitude", 0.5}, {"phase_deg", -170}}}}};
  const json resolved = run_calibration({{"name", "rig-a.2026-12_14"}, {"description", "balance"}, {"fx", table}, {"fy", table}});
  EXPECT_EQ(resolved["name"], "rig-a.2026-12_14");
  EXPECT_EQ(resolved["axes"]["fx"]["source"], "table");
  EXPECT_EQ(resolved["axes"]["fx"]["points"].size(), 3u);
  EXPECT_DOUBLE_EQ(resolved["axes"]["fx"]["max_hz"].get<double>(), 500.0);
  EXPECT_FALSE(resolved["axes"].contains("mz"));

  const json direct = run_reduction({{"record", record()}, {"calibration", {{"fx", table}, {"fy", table}}}});
  const json inlined = run_reduction({{"record", record()}, {"calibration", resolved["axes"]}});
  const CalibrationLookup lookup = [&](const std::string& name) -> std::optional<json> {
    if (name == "rig-a.2026-12_14") return resolved["axes"];
    return std::nullopt;
  };
  const json named = run_reduction({{"record", record()}, {"calibration", "rig-a.2026-12_14"}}, {}, lookup);
  EXPECT_EQ(direct["corrected"], inlined["corrected"]);
  EXPECT_EQ(direct["corrected"], named["corrected"]);
  EXPECT_EQ(direct["vibration"], named["vibration"]);
  EXPECT_TRUE(direct["calibration"]["name"].is_null());
  EXPECT_EQ(named["calibration"]["name"], "rig-a.2026-12_14");
  EXPECT_EQ(named["calibration"]["axes"], json::array({"fx", "fy"}));

  auto error_of = [&](const json& body, const CalibrationLookup& l) {
    try {
      run_reduction(body, {}, l);
    } catch (const FieldError& e) {
      return std::pair(e.pointer, e.code);
    }
    return std::pair(std::string("no error"), std::string());
  };
  EXPECT_EQ(error_of({{"record", record()}, {"calibration", "rig-a.2026-12_14"}}, {}),
            std::pair(std::string("/calibration"), std::string(code::kInvalidValue)));  // no store in the CLI
  EXPECT_EQ(error_of({{"record", record()}, {"calibration", "rig-b"}}, lookup),
            std::pair(std::string("/calibration"), std::string(code::kInvalidValue)));
  EXPECT_EQ(error_of({{"record", record()}, {"calibration", "../etc"}}, lookup),
            std::pair(std::string("/calibration"), std::string(code::kInvalidValue)));
  EXPECT_EQ(error_of({{"record", record()}, {"calibration", 7}}, lookup),
            std::pair(std::string("/calibration"), std::string(code::kWrongType)));
  EXPECT_EQ(error_of({{"record", record()}, {"calibration", json::object()}}, lookup),
            std::pair(std::string("/calibration/fx"), std::string(code::kMissingField)));
}

TEST(RigCodec, CalibrationRequestsAreCheckedField_by_field) {
  const json table = {{"points", {{{"frequency_hz", 0}, {"magnitude", 1.0}, {"phase_deg", 0}},
                                  {{"frequency_hz", 500}, {"magnitude", 1.0}, {"phase_deg", 0}}}}};
  auto error_of = [](const json& body) {
    try {
      run_calibration(body);
    } catch (const FieldError& e) {
      return e.pointer;
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of({{"name", "a"}}), "/fx");                                       // no axis
  EXPECT_EQ(error_of({{"name", "-a"}, {"fx", table}}), "/name");                     // must start alphanumeric
  EXPECT_EQ(error_of({{"name", std::string(65, 'a')}, {"fx", table}}), "/name");     // too long
  EXPECT_EQ(error_of({{"name", "a b"}, {"fx", table}}), "/name");                    // not a path segment
  EXPECT_EQ(error_of({{"name", "a"}, {"fz", table}}), "/fz");                        // unknown axis
  json bad = table;
  bad["points"][1]["magnitude"] = 0;
  EXPECT_EQ(error_of({{"fy", bad}}), "/fy/points/1/magnitude");
  EXPECT_EQ(error_of({{"fx", table}, {"description", std::string(2001, 'x')}}), "/description");
  EXPECT_EQ(error_of({{"fx", table}}), "no error");                                  // the CLI needs no name
}

TEST(RigCodec, MalformedRecordsAreRejectedNamingTheField) {
  struct Case {
    std::function<void(json&)> spoil;
    const char* pointer;
  };
  const std::vector<Case> cases = {
      {[](json& r) { std::swap(r["time"][10], r["time"][11]); }, "/record/time/11"},
      {[](json& r) { r["fy"][42] = nullptr; }, "/record/fy/42"},
      {[](json& r) { r["fx"][7] = "1.0"; }, "/record/fx/7"},
      {[](json& r) { r["units"].erase("force"); }, "/record/units/force"},
      {[](json& r) { r["units"]["force"] = "newton"; }, "/record/units/force"},
      {[](json& r) { r["units"]["volts"] = "V"; }, "/record/units/volts"},
      {[](json& r) { for (auto& p : r["pulse"]) p = 0; }, "/record/pulse"},
      {[](json& r) { r["mz"].erase(r["mz"].size() - 1); }, "/record/mz"},
      {[](json& r) { r.erase("fx"); }, "/record/fx"},
      {[](json& r) { r["csv"] = "time,fx\n0,1\n"; }, "/record/time"},
  };
  for (const auto& c : cases) {
    json r = record();
    c.spoil(r);
    try {
      run_reduction({{"record", r}});
      ADD_FAILURE() << "accepted; expected " << c.pointer;
    } catch (const FieldError& e) {
      EXPECT_EQ(e.pointer, c.pointer) << e.what();
    }
  }
  json bad_csv = record(1.0, 1.0, true);
  bad_csv["csv"] = "time,fx,fy,mz,pulse\n0,1,2,3,0\n0.1,nan,2,3,1\n";
  try {
    run_reduction({{"record", bad_csv}});
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.pointer, "/record/csv");
    EXPECT_NE(e.got.find("line 3"), std::string::npos) << e.got;
  }
}

// The reduction's settings: ReductionOptions::validate's issues at the member's pointer (harmonics below half the
// bins is a conflict reported at bins), the contract's own limits (36 to 7200 bins) the decoder's.
TEST(RigCodec, ReductionSettingsAreCheckedOnceNamingTheField) {
  struct Case {
    json reduction;
    const char* pointer;
    const char* code;
    const char* got;
  };
  const std::vector<Case> cases = {
      {{{"harmonics", 0}}, "/reduction/harmonics", code::kOutOfRange, "0"},
      {{{"bins", 60}, {"harmonics", 30}}, "/reduction/bins", code::kConflict, "60"},
      {{{"min_revolutions", 0}}, "/reduction/min_revolutions", code::kOutOfRange, "0"},
      {{{"bins", 20}}, "/reduction/bins", code::kOutOfRange, "20"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.reduction.dump());
    try {
      run_reduction({{"record", record()}, {"reduction", c.reduction}});
      ADD_FAILURE() << "accepted";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.pointer, c.pointer) << e.what();
      EXPECT_EQ(e.code, c.code) << e.what();
      EXPECT_EQ(e.got, c.got) << e.what();
    }
  }
}

// A campaign whose "measurements" are the model's own answers: identification then recovers the model's
// matrix up to the nonlinearity of a 2 deg perturbation, and the single step reduces the vibration.
TEST(RigCodec, IdentificationFromModelRunsMatchesTheModel) {
  const json base = {{"operating_point", {{"rpm", 600}, {"pitch", {{"amplitude_deg", 40}}}}}};
  auto measure = [&](json hhc) {
    json req = base;
    req["hhc"] = hhc;
    return run_performance(req)["vibration"];
  };
  json runs = json::array();
  for (double a : {2.0, -2.0}) {
    runs.push_back({{"hhc", {{{"harmonic", 3}, {"sine_deg", a}}}}, {"z", measure({{{"harmonic", 3}, {"sine_deg", a}}})["z"]}});
    runs.push_back({{"hhc", {{{"harmonic", 3}, {"cosine_deg", a}}}}, {"z", measure({{{"harmonic", 3}, {"cosine_deg", a}}})["z"]}});
  }
  json req = base;
  req["identification"] = {{"harmonics", {3}}, {"baseline", measure(json::array())}, {"runs", runs}};
  const json r = run_identification(req);
  EXPECT_EQ(r["columns"], json({"3s", "3c"}));
  EXPECT_EQ(r["matrix"].size(), 16u);
  EXPECT_LT(r["model"]["relative_difference"].get<double>(), 0.05);  // central-difference-like fit at 2 deg
  EXPECT_NEAR(r["fit"]["condition_number"].get<double>(), 1.0, 1e-9);
  EXPECT_GT(r["single_step"]["reduction"]["j"].get<double>(), 0.5);
  // The model run at the single-step inputs also reduces the vibration.
  const double j0 = measure(json::array())["j"].get<double>();
  EXPECT_LT(r["model"]["at_single_step"]["j"].get<double>(), 0.5 * j0);
}

TEST(RigCodec, IdentificationRejectsTooFewOrCollinearRuns) {
  const json z = run_performance(json::object())["vibration"];
  json req = {{"identification", {{"harmonics", {3}}, {"baseline", z},
                                  {"runs", {{{"hhc", {{{"harmonic", 3}, {"sine_deg", 2}}}}, {"z", z["z"]}}}}}}};
  try {
    run_identification(req);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.pointer, "/identification/runs");
    EXPECT_NE(std::string(e.what()).find("too few"), std::string::npos);
  }
  req["identification"]["runs"].push_back({{"hhc", {{{"harmonic", 3}, {"sine_deg", 4}}}}, {"z", z["z"]}});
  try {
    run_identification(req);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos);
  }
  req["identification"]["runs"][1]["hhc"][0]["harmonic"] = 5;
  try {
    run_identification(req);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.pointer, "/identification/runs/1/hhc/0/harmonic");
  }
}

}  // namespace
}  // namespace cyclo::api
