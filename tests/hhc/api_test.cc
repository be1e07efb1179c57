// The HHC documents: field-level errors with JSON pointers, and the response shapes.
#include <gtest/gtest.h>

#include <atomic>

#include "cyclo/api/hhc.h"

namespace cyclo::api {
namespace {

struct BadRequest {
  const char* operation;  // "sensitivity", "optimisation", "sweep"
  const char* body;
  const char* pointer;
  const char* code;
};

class InvalidRequests : public ::testing::TestWithParam<BadRequest> {};

TEST_P(InvalidRequests, GiveFieldLevelErrors) {
  const BadRequest& b = GetParam();
  const json body = json::parse(b.body);
  try {
    const std::string op = b.operation;
    if (op == "sensitivity") decode_sensitivity_request(body);
    else if (op == "optimisation") decode_optimisation_request(body);
    else decode_sweep_request(body);
    FAIL() << "accepted " << b.body;
  } catch (const FieldError& e) {
    EXPECT_EQ(e.pointer, b.pointer) << e.what();
    EXPECT_EQ(e.code, b.code) << e.what();
    EXPECT_FALSE(e.expected.empty());
    EXPECT_FALSE(e.got.empty());
  }
}

INSTANTIATE_TEST_SUITE_P(
    Hhc, InvalidRequests,
    ::testing::Values(
        BadRequest{"optimisation", R"({"optimisation": {"method": "newton"}})", "/optimisation/method", code::kInvalidValue},
        BadRequest{"optimisation", R"({"optimisation": {"harmonics": [0]}})", "/optimisation/harmonics/0", code::kOutOfRange},
        BadRequest{"optimisation", R"({"optimisation": {"harmonics": [3, 3]}})", "/optimisation/harmonics/1", code::kInvalidValue},
        BadRequest{"optimisation", R"({"optimisation": {"harmonics": []}})", "/optimisation/harmonics", code::kOutOfRange},
        BadRequest{"optimisation", R"({"optimisation": {"harmonics": ["3"]}})", "/optimisation/harmonics/0", code::kWrongType},
        BadRequest{"optimisation", R"({"optimisation": {"max_amplitude_deg": -1}})", "/optimisation/max_amplitude_deg", code::kOutOfRange},
        BadRequest{"optimisation", R"({"optimisation": {"harmonics": [3, 5], "max_amplitude_deg": [2, -1]}})", "/optimisation/max_amplitude_deg/1", code::kOutOfRange},
        BadRequest{"optimisation", R"({"optimisation": {"harmonics": [3, 5], "max_amplitude_deg": [2]}})", "/optimisation/max_amplitude_deg", code::kOutOfRange},
        BadRequest{"optimisation", R"({"optimisation": {"reference_z": [0, 0]}})", "/optimisation/reference_z", code::kOutOfRange},
        BadRequest{"optimisation", R"({"optimisation": {"output_weights": -1}})", "/optimisation/output_weights", code::kOutOfRange},
        BadRequest{"optimisation", R"({"optimisation": {"input_weight_per_deg2": [1, 2, 3]}})", "/optimisation/input_weight_per_deg2", code::kOutOfRange},
        BadRequest{"optimisation", R"({"optimisation": {"constraints": {"min_thrust_ratio": -0.5}}})", "/optimisation/constraints/min_thrust_ratio", code::kOutOfRange},
        BadRequest{"optimisation", R"({"optimisation": {"constraints": {"max_thrust": 1}}})", "/optimisation/constraints/max_thrust", code::kUnknownField},
        BadRequest{"optimisation", R"({"optimisation": {"method": "nlopt", "nlopt_algorithm": "LN_PRAXIS"}})", "/optimisation/nlopt_algorithm", code::kInvalidValue},
        BadRequest{"optimisation", R"({"optimisation": {"nlopt_algorithm": "LD_SLSQP"}})", "/optimisation/nlopt_algorithm", code::kConflict},
        BadRequest{"optimisation", R"({"optimisation": {"start": "random"}})", "/optimisation/start", code::kInvalidValue},
        BadRequest{"optimisation", R"({"optimisation": {"gradient": "adjoint"}})", "/optimisation/gradient", code::kInvalidValue},
        BadRequest{"optimisation", R"({"optimisation": {"max_iterations": 0}})", "/optimisation/max_iterations", code::kOutOfRange},
        BadRequest{"optimisation", R"({"optimisation": {"tolerances": 1e-6}})", "/optimisation/tolerances", code::kUnknownField},
        BadRequest{"optimisation", R"({"optimisation": [1]})", "/optimisation", code::kWrongType},
        BadRequest{"optimisation", R"({"optimisation": {}, "extra": 1})", "/extra", code::kUnknownField},
        BadRequest{"optimisation", R"({"operating_point": {"rpm": -5}})", "/operating_point/rpm", code::kOutOfRange},
        BadRequest{"sensitivity", R"({"sensitivity": {"scheme": "backward"}})", "/sensitivity/scheme", code::kInvalidValue},
        BadRequest{"sensitivity", R"({"sensitivity": {"perturbation_deg": 0}})", "/sensitivity/perturbation_deg", code::kOutOfRange},
        BadRequest{"sensitivity", R"({"sensitivity": {"harmonics": [1, 500]}})", "/sensitivity/harmonics/1", code::kOutOfRange},
        BadRequest{"sweep", R"({"sweep": {"amplitudes_deg": {"count": 0}}})", "/sweep/amplitudes_deg/count", code::kOutOfRange},
        BadRequest{"sweep", R"({"sweep": {"amplitudes_deg": {"min": 5, "max": 2}}})", "/sweep/amplitudes_deg/max", code::kOutOfRange},
        BadRequest{"sweep", R"({"sweep": {"phase_count": 3600, "amplitudes_deg": {"count": 1000}}})", "/sweep", code::kOutOfRange},
        BadRequest{"sweep", R"({"sweep": {"harmonics": [0]}})", "/sweep/harmonics/0", code::kOutOfRange}));

// What OptimisationOptions::validate refuses (the decoder keeps only the contract's upper limits) is a field error
// at the member's own pointer, the given value quoted in the request's unit (degrees, per deg^2) as it was sent.
TEST(Documents, CoreOptionIssuesAnswerAtTheFieldInTheRequestsUnits) {
  struct Case {
    const char* body;
    const char* pointer;
    const char* got;
  };
  const Case cases[] = {
      {R"({"optimisation": {"max_amplitude_deg": -2.5}})", "/optimisation/max_amplitude_deg", "-2.5"},
      {R"({"optimisation": {"harmonics": [3, 5], "max_amplitude_deg": [2, 0]}})", "/optimisation/max_amplitude_deg/1", "0"},
      {R"({"optimisation": {"constraints": {"max_abs_pitch_deg": -30}}})", "/optimisation/constraints/max_abs_pitch_deg", "-30"},
      {R"({"optimisation": {"perturbation_deg": -0.5}})", "/optimisation/perturbation_deg", "-0.5"},
      {R"({"optimisation": {"input_weight_per_deg2": -0.25}})", "/optimisation/input_weight_per_deg2", "-0.25"},
      {R"({"optimisation": {"input_weight_per_deg2": [0, 1e-3]}})", "no error", ""},
      {R"({"optimisation": {"input_weight_per_deg2": [0, -1e-3]}})", "/optimisation/input_weight_per_deg2/1", "-0.001"},
      {R"({"optimisation": {"output_weights": -1}})", "/optimisation/output_weights", "-1"},
      {R"({"optimisation": {"output_weights": [1, 1, 1, -2, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]}})", "/optimisation/output_weights/3", "-2"},
      {R"({"optimisation": {"constraints": {"min_power_loading_ratio": -1}}})", "/optimisation/constraints/min_power_loading_ratio", "-1"},
      {R"({"optimisation": {"rank_tolerance": 1}})", "/optimisation/rank_tolerance", "1"},
      {R"({"optimisation": {"max_evaluations": 0}})", "/optimisation/max_evaluations", "0"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.body);
    try {
      decode_optimisation_request(json::parse(c.body));
      EXPECT_STREQ(c.pointer, "no error");
    } catch (const FieldError& e) {
      EXPECT_EQ(e.pointer, c.pointer) << e.what();
      EXPECT_EQ(e.code, code::kOutOfRange) << e.what();
      EXPECT_EQ(e.got, c.got) << e.what();
      EXPECT_FALSE(e.expected.empty());
    }
  }
}

// What SweepOptions and SensitivityOptions::validate refuse (the decoders keep the contract's upper limits and
// the grid's size) is a field error at the member's pointer (a sweep's amplitudes under amplitudes_deg), the
// given value quoted in degrees as sent; a harmonic list's entries are the core's too (>= 1, once each).
TEST(Documents, SweepAndSensitivityIssuesAnswerAtTheFieldInTheRequestsUnits) {
  struct Case {
    const char* operation;
    const char* body;
    const char* pointer;
    const char* code;
    const char* got;
  };
  const Case cases[] = {
      {"sensitivity", R"({"sensitivity": {"perturbation_deg": -0.5}})", "/sensitivity/perturbation_deg", code::kOutOfRange, "-0.5"},
      {"sensitivity", R"({"sensitivity": {"scheme": "exact", "perturbation_deg": 0}})", "/sensitivity/perturbation_deg", code::kOutOfRange, "0"},
      {"sensitivity", R"({"sensitivity": {"harmonics": [3, -2]}})", "/sensitivity/harmonics/1", code::kOutOfRange, "-2"},
      {"sensitivity", R"({"sensitivity": {"harmonics": [4, 3, 4]}})", "/sensitivity/harmonics/2", code::kInvalidValue, "4 (repeated)"},
      {"sweep", R"({"sweep": {"amplitudes_deg": {"min": -1.5}}})", "/sweep/amplitudes_deg/min", code::kOutOfRange, "-1.5"},
      {"sweep", R"({"sweep": {"amplitudes_deg": {"min": 5, "max": 2.5}}})", "/sweep/amplitudes_deg/max", code::kOutOfRange, "2.5"},
      {"sweep", R"({"sweep": {"amplitudes_deg": {"min": 2, "max": 2, "count": 3}}})", "/sweep/amplitudes_deg/count", code::kOutOfRange, "3"},
      {"sweep", R"({"sweep": {"amplitudes_deg": {"min": 2, "max": 2, "count": 1}, "phase_count": 4}})", "no error", code::kOutOfRange, ""},
      {"sweep", R"({"sweep": {"amplitudes_deg": {"count": -4}}})", "/sweep/amplitudes_deg/count", code::kOutOfRange, "-4"},
      {"sweep", R"({"sweep": {"phase_count": 0}})", "/sweep/phase_count", code::kOutOfRange, "0"},
      {"sweep", R"({"sweep": {"harmonics": [2, 2]}})", "/sweep/harmonics/1", code::kInvalidValue, "2 (repeated)"},
      {"optimisation", R"({"optimisation": {"harmonics": [3, 0]}})", "/optimisation/harmonics/1", code::kOutOfRange, "0"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.body);
    const json body = json::parse(c.body);
    const std::string op = c.operation;
    try {
      if (op == "sensitivity") decode_sensitivity_request(body);
      else if (op == "optimisation") decode_optimisation_request(body);
      else decode_sweep_request(body);
      EXPECT_STREQ(c.pointer, "no error");
    } catch (const FieldError& e) {
      EXPECT_EQ(e.pointer, c.pointer) << e.what();
      EXPECT_EQ(e.code, c.code) << e.what();
      EXPECT_EQ(e.got, c.got) << e.what();
      EXPECT_FALSE(e.expected.empty());
    }
  }
  // The contract's own limits stay the decoder's: an amplitude above the limit, a harmonic above the top.
  try {
    decode_sweep_request(json::parse(R"({"sweep": {"amplitudes_deg": {"max": 1000}}})"));
    ADD_FAILURE() << "accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.pointer, "/sweep/amplitudes_deg/max");
    EXPECT_EQ(e.got, "1000");
  }
}

TEST(Documents, OptimisationResponseCarriesEveryPart) {
  const json r = run_optimisation(json::parse(R"({"optimisation": {"method": "ipopt", "harmonics": [3]}})"));
  for (const char* k : {"method", "status", "message", "inputs", "baseline", "optimised", "objective", "reduction",
                        "ratios", "constraints", "statistics"})
    EXPECT_TRUE(r.contains(k)) << k;
  EXPECT_EQ(r["method"], "ipopt");
  EXPECT_EQ(r["status"], "converged");
  ASSERT_EQ(r["inputs"].size(), 1u);
  for (const char* k : {"harmonic", "sine_deg", "cosine_deg", "amplitude_deg", "phase_deg"})
    EXPECT_TRUE(r["inputs"][0].contains(k)) << k;
  for (const char* side : {"baseline", "optimised"})
    for (const char* k : {"pitch", "mean", "vibration"}) EXPECT_TRUE(r[side].contains(k)) << side << "." << k;
  EXPECT_EQ(r["optimised"]["pitch"]["hhc"].size(), 1u);
  EXPECT_GT(r["reduction"]["j"]["value"].get<double>(), 0.9);
  EXPECT_GT(r["reduction"]["v"]["value"].get<double>(), 0.5);
  EXPECT_EQ(r["reduction"]["j"]["definition"], "1 - J_optimised / J_baseline");
  for (const char* k : {"iterations", "model_evaluations", "derivative_evaluations", "wall_time_s", "gradient"})
    EXPECT_TRUE(r["statistics"].contains(k)) << k;
  EXPECT_EQ(r["statistics"]["gradient"], "exact");
  EXPECT_FALSE(r.contains("linear_prediction"));
}

TEST(Documents, SingleStepReportsItsLinearPrediction) {
  const json r = run_optimisation(json::parse(R"({"optimisation": {"harmonics": [3, 5]}})"));
  EXPECT_EQ(r["method"], "single_step");
  ASSERT_TRUE(r.contains("linear_prediction"));
  EXPECT_EQ(r["linear_prediction"]["z"].size(), 16u);
  EXPECT_TRUE(r["linear_prediction"]["reduction"].contains("j"));
  EXPECT_EQ(r["inputs"].size(), 2u);
}

TEST(Documents, SensitivityMatrixPerDegree) {
  const json r = run_sensitivity(json::parse(R"({"sensitivity": {"harmonics": [3, 5], "scheme": "exact"}})"));
  ASSERT_EQ(r["rows"].size(), 16u);
  EXPECT_EQ(r["columns"], json::parse(R"(["3s", "3c", "5s", "5c"])"));
  ASSERT_EQ(r["matrix"].size(), 16u);
  EXPECT_EQ(r["matrix"][0].size(), 4u);
  EXPECT_EQ(r["units"], "per_deg");
  EXPECT_TRUE(r["perturbation_deg"].is_null());
  for (const char* k : {"pitch", "mean", "vibration"}) EXPECT_TRUE(r["baseline"].contains(k)) << k;
  // Per degree: the forward matrix with 1 deg steps is of the same size.
  const json f = run_sensitivity(json::parse(R"({"sensitivity": {"harmonics": [3, 5]}})"));
  const double e = r["matrix"][2][0].get<double>(), d = f["matrix"][2][0].get<double>();
  EXPECT_NEAR(d, e, 0.05 * std::abs(e));
}

TEST(Documents, ThrustRatioToAZeroThrustBaselineIsRejected) {
  const json body = json::parse(
      R"({"operating_point": {"pitch": {"amplitude_deg": 0}}, "optimisation": {"method": "ipopt", "constraints": {"min_thrust_ratio": 1}}})");
  try {
    run_optimisation(body);
    FAIL() << "accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.pointer, "/optimisation/constraints/min_thrust_ratio");
    EXPECT_EQ(e.code, code::kInfeasible);
  }
}

TEST(Documents, SweepResultAndCancellation) {
  const json body = json::parse(R"({"sweep": {"harmonics": [3, 5], "amplitudes_deg": {"max": 4, "count": 3}, "phase_count": 4}})");
  std::vector<double> fractions;
  const json r = run_sweep(body, Limits{}, [&](double f) { fractions.push_back(f); }, nullptr);
  EXPECT_EQ(r["status"], "completed");
  ASSERT_EQ(r["harmonics"].size(), 2u);
  const json& h = r["harmonics"][1];
  EXPECT_EQ(h["harmonic"], 5);
  EXPECT_EQ(h["amplitudes_deg"].size(), 3u);
  EXPECT_EQ(h["phases_deg"].size(), 4u);
  EXPECT_NEAR(h["phases_deg"][1].get<double>(), 18.0, 1e-12);  // 360 / 5 / 4
  EXPECT_EQ(h["j"].size(), 3u);
  EXPECT_EQ(h["j"][0].size(), 4u);
  for (const char* k : {"amplitude_deg", "phase_deg", "sine_deg", "cosine_deg", "j", "v", "reduction_j", "reduction_v"})
    EXPECT_TRUE(h["best"].contains(k)) << k;
  EXPECT_EQ(r["statistics"]["points"], 24);
  EXPECT_EQ(fractions.back(), 1.0);
  std::atomic<bool> cancel{true};
  const json c = run_sweep(body, Limits{}, nullptr, &cancel);
  EXPECT_EQ(c["status"], "cancelled");
  EXPECT_TRUE(c["harmonics"][0]["j"][1][0].is_null());
  // A bad request is rejected before any work.
  EXPECT_THROW(run_sweep(json::parse(R"({"sweep": {"phase_count": 0}})"), Limits{}, nullptr, nullptr), FieldError);
}

}  // namespace
}  // namespace cyclo::api
