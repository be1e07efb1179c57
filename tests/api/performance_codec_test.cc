#include <gtest/gtest.h>

#include <cmath>

#include "cyclo/api/issues.h"
#include "cyclo/api/performance.h"

namespace cyclo::api {
namespace {

struct BadRequest {
  const char* name;
  const char* body;
  const char* code;
  const char* pointer;
};

void PrintTo(const BadRequest& b, std::ostream* os) { *os << b.name << ": " << b.body; }

class InvalidPerformanceRequest : public ::testing::TestWithParam<BadRequest> {};

TEST_P(InvalidPerformanceRequest, IsRejectedNamingTheField) {
  const BadRequest& b = GetParam();
  try {
    run_performance(parse_json(b.body));
    FAIL() << "accepted: " << b.body;
  } catch (const FieldError& e) {
    EXPECT_EQ(e.code, b.code) << e.what();
    EXPECT_EQ(e.pointer, b.pointer) << e.what();
    EXPECT_FALSE(e.expected.empty());
    EXPECT_FALSE(e.got.empty());
    EXPECT_NE(std::string(e.what()).find(e.pointer.empty() ? "document" : e.pointer), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, InvalidPerformanceRequest,
    ::testing::Values(
        BadRequest{"invalid_json", R"({"operating_point": )", code::kInvalidJson, ""},
        BadRequest{"trailing_garbage", R"({} x)", code::kInvalidJson, ""},
        BadRequest{"not_an_object", R"([1, 2])", code::kWrongType, ""},
        BadRequest{"unknown_top", R"({"operating_pint": {}})", code::kUnknownField, "/operating_pint"},
        BadRequest{"unknown_nested", R"({"operating_point": {"rpm": 600, "pitch": {"amp": 40}}})", code::kUnknownField,
                   "/operating_point/pitch/amp"},
        BadRequest{"rpm_string", R"({"operating_point": {"rpm": "600"}})", code::kWrongType, "/operating_point/rpm"},
        BadRequest{"rpm_zero", R"({"operating_point": {"rpm": 0}})", code::kOutOfRange, "/operating_point/rpm"},
        BadRequest{"rpm_negative", R"({"operating_point": {"rpm": -5}})", code::kOutOfRange, "/operating_point/rpm"},
        BadRequest{"rpm_huge", R"({"operating_point": {"rpm": 1e9}})", code::kOutOfRange, "/operating_point/rpm"},
        BadRequest{"pitch_not_object", R"({"operating_point": {"pitch": 40}})", code::kWrongType, "/operating_point/pitch"},
        BadRequest{"amplitude_unreachable", R"({"operating_point": {"pitch": {"amplitude_deg": 70}}})", code::kInfeasible,
                   "/operating_point/pitch/amplitude_deg"},
        BadRequest{"amplitude_negative", R"({"operating_point": {"pitch": {"amplitude_deg": -1}}})", code::kOutOfRange,
                   "/operating_point/pitch/amplitude_deg"},
        BadRequest{"eccentricity_toggle", R"({"operating_point": {"pitch": {"eccentricity_mm": 18.5}}})",
                   code::kInfeasible, "/operating_point/pitch/eccentricity_mm"},
        BadRequest{"both_pitch_forms", R"({"operating_point": {"pitch": {"eccentricity_mm": 10, "amplitude_deg": 30}}})",
                   code::kConflict, "/operating_point/pitch/eccentricity_mm"},
        BadRequest{"hhc_not_array", R"({"hhc": {"harmonic": 3}})", code::kWrongType, "/hhc"},
        BadRequest{"hhc_item_not_object", R"({"hhc": [3]})", code::kWrongType, "/hhc/0"},
        BadRequest{"hhc_harmonic_zero", R"({"hhc": [{"harmonic": 0, "amplitude_deg": 1}]})", code::kOutOfRange,
                   "/hhc/0/harmonic"},
        BadRequest{"hhc_harmonic_fraction", R"({"hhc": [{"harmonic": 2.5, "amplitude_deg": 1}]})", code::kWrongType,
                   "/hhc/0/harmonic"},
        BadRequest{"hhc_harmonic_missing", R"({"hhc": [{"amplitude_deg": 1}]})", code::kMissingField, "/hhc/0/harmonic"},
        BadRequest{"hhc_repeated", R"({"hhc": [{"harmonic": 3, "amplitude_deg": 1}, {"harmonic": 3, "sine_deg": 1}]})",
                   code::kInvalidValue, "/hhc/1/harmonic"},
        BadRequest{"hhc_mixed_forms", R"({"hhc": [{"harmonic": 3, "amplitude_deg": 1, "sine_deg": 1}]})",
                   code::kConflict, "/hhc/0/sine_deg"},
        BadRequest{"hhc_amplitude_big", R"({"hhc": [{"harmonic": 3, "amplitude_deg": 31}]})", code::kOutOfRange,
                   "/hhc/0/amplitude_deg"},
        BadRequest{"hhc_phase_without_amplitude", R"({"hhc": [{"harmonic": 3, "phase_deg": 10}]})", code::kMissingField,
                   "/hhc/0/amplitude_deg"},
        BadRequest{"hhc_unknown", R"({"hhc": [{"harmonic": 3, "sine_deg": 1, "gain": 2}]})", code::kUnknownField,
                   "/hhc/0/gain"},
        BadRequest{"rotor_blade_count", R"({"rotor": {"blade_count": 0}})", code::kOutOfRange, "/rotor/blade_count"},
        BadRequest{"rotor_pin_ahead", R"({"rotor": {"pitch_pin_chord_fraction": 0.2}})", code::kOutOfRange,
                   "/rotor/pitch_pin_chord_fraction"},
        BadRequest{"rotor_drag_unknown", R"({"rotor": {"drag": {"d3": 1}}})", code::kUnknownField, "/rotor/drag/d3"},
        BadRequest{"air_temperature", R"({"air": {"temperature_k": -3}})", code::kOutOfRange, "/air/temperature_k"},
        BadRequest{"model_steps_low", R"({"model": {"steps_per_revolution": 20}})", code::kOutOfRange,
                   "/model/steps_per_revolution"},
        BadRequest{"model_steps_vs_harmonics", R"({"model": {"steps_per_revolution": 64, "harmonics": 40}})",
                   code::kOutOfRange, "/model/steps_per_revolution"},
        BadRequest{"model_aero_enum", R"({"model": {"aerodynamics": "cfd"}})", code::kInvalidValue, "/model/aerodynamics"},
        BadRequest{"model_bool", R"({"model": {"time_history": "yes"}})", code::kWrongType, "/model/time_history"},
        BadRequest{"rotor_blade_mass_negative", R"({"rotor": {"blade_mass_kg": -0.01}})", code::kOutOfRange,
                   "/rotor/blade_mass_kg"},
        BadRequest{"rotor_cg_beyond_range", R"({"rotor": {"cg_behind_pitch_axis_m": -2.5}})", code::kOutOfRange,
                   "/rotor/cg_behind_pitch_axis_m"},
        BadRequest{"rotor_pitch_inertia_negative", R"({"rotor": {"pitch_inertia_kg_m2": -1e-6}})", code::kOutOfRange,
                   "/rotor/pitch_inertia_kg_m2"},
        BadRequest{"rotor_pitch_inertia_below_parallel_axis",
                   R"({"rotor": {"blade_mass_kg": 0.04, "cg_behind_pitch_axis_m": 0.02, "pitch_inertia_kg_m2": 1e-6}})",
                   code::kOutOfRange, "/rotor/pitch_inertia_kg_m2"},
        BadRequest{"model_hub_loads_enum", R"({"model": {"hub_loads": "inertial"}})", code::kInvalidValue, "/model/hub_loads"},
        BadRequest{"model_inflow_enum", R"({"model": {"inflow": "vortex"}})", code::kInvalidValue, "/model/inflow"},
        BadRequest{"model_dmst_tubes_zero", R"({"model": {"inflow": "dmst", "dmst_tubes": 0}})", code::kOutOfRange,
                   "/model/dmst_tubes"},
        BadRequest{"escaped_pointer", R"({"a/b~c": 1})", code::kUnknownField, "/a~1b~0c"}),
    [](const ::testing::TestParamInfo<BadRequest>& i) { return std::string(i.param.name); });

TEST(PerformanceCodec, MinimumRequestGivesTheDocumentedFields) {
  const json r = run_performance(parse_json(R"({"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}}})"));
  for (const char* k : {"eccentricity_mm", "peak_deg", "trough_deg"}) EXPECT_TRUE(r["pitch"].contains(k)) << k;
  for (const char* k : {"ct", "ctx", "cty", "cp", "thrust_n", "power_w", "power_loading_n_per_w"})
    EXPECT_TRUE(r["mean"].contains(k)) << k;
  for (const char* s : {"ctx", "cty", "cq"}) {
    ASSERT_EQ(r["harmonics"][s].size(), 16u);
    for (const char* k : {"n", "sine", "cosine", "amplitude", "phase_deg"}) EXPECT_TRUE(r["harmonics"][s][0].contains(k));
  }
  const auto labels = r["vibration"]["labels"];
  ASSERT_EQ(labels.size(), 16u);
  EXPECT_EQ(labels[0], "ctx_s_4");
  EXPECT_EQ(labels[1], "ctx_c_4");
  EXPECT_EQ(labels[2], "cty_s_4");
  EXPECT_EQ(labels[3], "cty_c_4");
  EXPECT_EQ(labels[4], "ctx_s_8");
  EXPECT_NEAR(r["pitch"]["peak_deg"].get<double>(), 40.0, 1e-9);
  EXPECT_TRUE(r["convergence"]["converged"].get<bool>());
}

TEST(PerformanceCodec, HubLoadsAndInflowMembers) {
  // Default: hub_loads aerodynamic, uniform inflow; the response carries the three hub series side by side, and
  // "harmonics" is the aerodynamic one.
  const json a = run_performance(parse_json(R"({"model": {"time_history": true}})"));
  EXPECT_EQ(a["hub_loads"]["vibration_from"], "aerodynamic");
  for (const char* k : {"aerodynamic", "inertial", "total"}) {
    ASSERT_TRUE(a["hub_loads"].contains(k)) << k;
    EXPECT_EQ(a["hub_loads"][k]["ctx"].size(), 16u) << k;
  }
  EXPECT_EQ(a["hub_loads"]["aerodynamic"]["ctx"], a["harmonics"]["ctx"]);
  EXPECT_EQ(a["inflow"]["model"], "uniform");
  EXPECT_EQ(a["time_history"]["inflow"]["x_m_s"].size(), 360u);
  // The inertial 4/Rev is the total's minus the aerodynamic one, and scales with the mass moment m x_g.
  auto four = [](const json& r, const char* s) { return r["hub_loads"][s]["ctx"][3]["amplitude"].get<double>(); };
  const json heavy = run_performance(parse_json(
      R"({"rotor": {"blade_mass_kg": 0.04, "cg_behind_pitch_axis_m": 0.004, "pitch_inertia_kg_m2": 1.2e-5},
          "model": {"hub_loads": "total"}})"));
  const json light = run_performance(parse_json(
      R"({"rotor": {"blade_mass_kg": 0.02, "cg_behind_pitch_axis_m": 0.004, "pitch_inertia_kg_m2": 1.2e-5}})"));
  EXPECT_EQ(heavy["hub_loads"]["vibration_from"], "total");
  EXPECT_EQ(heavy["hub_loads"]["total"]["ctx"], heavy["harmonics"]["ctx"]);
  EXPECT_NEAR(four(heavy, "inertial"), 2.0 * four(light, "inertial"), 1e-12 * four(heavy, "inertial"));
  EXPECT_NE(heavy["vibration"]["z"], light["vibration"]["z"]);
  // A centre of gravity ahead of the pitch axis is accepted and flips the inertial hub load.
  const json ahead = run_performance(parse_json(
      R"({"rotor": {"blade_mass_kg": 0.04, "cg_behind_pitch_axis_m": -0.004, "pitch_inertia_kg_m2": 1.2e-5}})"));
  EXPECT_NEAR(ahead["hub_loads"]["inertial"]["ctx"][3]["sine"].get<double>(),
              -heavy["hub_loads"]["inertial"]["ctx"][3]["sine"].get<double>(), 1e-12 * four(heavy, "inertial"));
  // DMST inflow: the model and its tubes are echoed; the inflow varies along the orbit.
  const json d = run_performance(parse_json(R"({"model": {"inflow": "dmst", "dmst_tubes": 12, "time_history": true}})"));
  EXPECT_EQ(d["inflow"]["model"], "dmst");
  EXPECT_EQ(d["inflow"]["dmst_tubes"], 12);
  const auto& y = d["time_history"]["inflow"]["y_m_s"];
  EXPECT_NE(y[90].get<double>(), y[270].get<double>());
}

TEST(PerformanceCodec, EmptyRequestIsTheDefaultCase) {
  const json a = run_performance(parse_json("{}"));
  const json b = run_performance(parse_json(R"({"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}}})"));
  EXPECT_EQ(a, b);
}

TEST(PerformanceCodec, EccentricityAndAmplitudeFormsAgree) {
  const json a = run_performance(parse_json(R"({"operating_point": {"pitch": {"amplitude_deg": 35}}})"));
  const double e = a["pitch"]["eccentricity_mm"].get<double>();
  const json b = run_performance(json{{"operating_point", {{"pitch", {{"eccentricity_mm", e}}}}}});
  EXPECT_NEAR(b["pitch"]["amplitude_deg"].get<double>(), 35.0, 1e-9);
  EXPECT_NEAR(b["mean"]["ct"].get<double>(), a["mean"]["ct"].get<double>(), 1e-12);
}

TEST(PerformanceCodec, HhcFormsAgree) {
  // theta_ns = A cos(n phi), theta_nc = A sin(n phi)
  const double A = 2.0, phi = 10.0, n = 3;
  const double s = A * std::cos(n * phi * M_PI / 180), c = A * std::sin(n * phi * M_PI / 180);
  const json a = run_performance(parse_json(R"({"hhc": [{"harmonic": 3, "amplitude_deg": 2, "phase_deg": 10}]})"));
  const json b = run_performance(json{{"hhc", {{{"harmonic", 3}, {"sine_deg", s}, {"cosine_deg", c}}}}});
  EXPECT_NEAR(a["mean"]["ct"].get<double>(), b["mean"]["ct"].get<double>(), 1e-12);
  const json h = a["pitch"]["hhc"][0];
  EXPECT_NEAR(h["sine_deg"].get<double>(), s, 1e-12);
  EXPECT_NEAR(h["cosine_deg"].get<double>(), c, 1e-12);
  EXPECT_NEAR(h["amplitude_deg"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(h["phase_deg"].get<double>(), 10.0, 1e-12);
}

TEST(PerformanceCodec, TimeHistoryOnlyWhenAsked) {
  EXPECT_FALSE(run_performance(parse_json("{}")).contains("time_history"));
  const json r = run_performance(parse_json(R"({"model": {"time_history": true}})"));
  ASSERT_TRUE(r.contains("time_history"));
  EXPECT_EQ(r["time_history"]["azimuth_deg"].size(), 360u);
  EXPECT_EQ(r["time_history"]["blade"]["cl"].size(), 360u);
}

// A core issue's path becomes the request's pointer under the document's base, with the documents' names
// where they differ from the core's members (api/issues.h).
TEST(CoreIssues, MapToTheRequestPointerUnderTheBase) {
  const auto pointer = [](std::vector<std::string> path, const std::string& base) {
    return issue_pointer(rotor::FieldIssue{std::move(path), "e", "g", "m"}, base);
  };
  EXPECT_EQ(pointer({"rotor", "blade_mass_kg"}, ""), "/rotor/blade_mass_kg");
  EXPECT_EQ(pointer({"model", "harmonic_count"}, ""), "/model/harmonics");
  EXPECT_EQ(pointer({"model", "vibration_harmonic_count"}, "/case"), "/case/model/vibration_harmonics");
  EXPECT_EQ(pointer({"model", "dynamic_stall", "t_vl"}, ""), "/model/dynamic_stall/T_VL");
  EXPECT_EQ(pointer({"drag_d2"}, "/rig/rotor"), "/rig/rotor/drag/d2");
  EXPECT_EQ(pointer({"rpm"}, "/plant"), "/plant/operating_point/rpm");
  const FieldError e = field_error(rotor::FieldIssue{{"gamma"}, "a number > 1", "1", "gamma must be > 1"}, "/air");
  EXPECT_EQ(e.code, code::kOutOfRange);
  EXPECT_EQ(e.pointer, "/air/gamma");
  EXPECT_EQ(std::string(e.what()), "/air/gamma: expected a number > 1, got 1");
}

// The checks the decoders left to the core still refuse with the same pointer and code, in a nested document too.
TEST(CoreIssues, NestedDocumentsPointUnderTheirBase) {
  const json body = parse_json(R"({"case": {"model": {"inflow_relaxation": 0}}})");
  Reader root(body);
  Reader c = root.object("case");
  try {
    (void)decode_case(c);
    FAIL() << "accepted a relaxation of 0";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.code, code::kOutOfRange);
    EXPECT_EQ(e.pointer, "/case/model/inflow_relaxation");
    EXPECT_NE(e.expected.find("(0, 1]"), std::string::npos) << e.expected;
  }
}

}  // namespace
}  // namespace cyclo::api
