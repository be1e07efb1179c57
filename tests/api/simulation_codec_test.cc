// The simulated-campaign operation (api/simulation.h): the document the CLI and the service share.
// Anchors: with the plant as the controller model, the exact matrix and no noise, the first control run is the
// plant's own single step (the optimisation operation's, an independent path through the core) and one cam gets
// V down by 90 %; bad settings are field errors at their pointers, before any work; progress and cancellation.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include "cyclo/api/campaign_controller.h"
#include "cyclo/api/hhc.h"
#include "cyclo/api/operations.h"
#include "cyclo/api/simulation.h"

namespace cyclo::api {
namespace {

// A coarser azimuth grid than the default keeps the tests quick; both paths below use the same case.
const char* kPlant = R"({"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}}, "model": {"steps_per_revolution": 180}})";

json request(const std::string& rest) {
  return parse_json(std::string(R"({"plant": )") + kPlant + (rest.empty() ? "" : ", " + rest) + "}");
}

void expect_field_error(const json& body, const std::string& pointer, const std::string& code_expected) {
  for (const char* step : {"validate", "run"}) {
    try {
      if (std::string(step) == "validate")
        operation("campaign_simulation").validate(body, {});
      else
        (void)operation("campaign_simulation").run(body, {});
      ADD_FAILURE() << step << " accepted " << body.dump();
    } catch (const FieldError& e) {
      EXPECT_EQ(e.pointer, pointer) << step << ": " << e.what();
      EXPECT_EQ(e.code, code_expected) << step << ": " << e.what();
      EXPECT_FALSE(e.expected.empty()) << e.what();
      EXPECT_FALSE(e.got.empty()) << e.what();
    }
  }
}

TEST(SimulationOperation, PlantAsControllerModelNeedsOneCamTheSingleStepOfThePlant) {
  // The optimisation operation's single step on the exact matrix of the same case: u = -T^+ z0.
  const json opt = run_optimisation(parse_json(std::string(kPlant).insert(1, R"("optimisation": {"method": "single_step", "harmonics": [3], "sensitivity_scheme": "exact"}, )")));
  const double v_step = opt["optimised"]["vibration"]["v"].get<double>();
  const double v_base = opt["baseline"]["vibration"]["v"].get<double>();
  constexpr double kTol = 1e-6;  // relative: the same model evaluated at the same inputs, warm or cold start
  for (const char* id : {"fixed", "batch", "rls", "kalman"}) {
    const json out = operation("campaign_simulation")
                         .run(request(std::string(R"("controller": {"identification": ")") + id + R"(", "harmonics": [3]})"), {})
                         .document;
    SCOPED_TRACE(id);
    ASSERT_EQ(out["status"], "done");
    const json& c = out["campaign"];
    const json& runs = c["runs"];
    ASSERT_GE(runs.size(), 2u);
    EXPECT_EQ(runs[0]["kind"], "baseline");
    EXPECT_EQ(runs[1]["kind"], "control");
    EXPECT_NEAR(runs[0]["v_true"].get<double>(), v_base, kTol * v_base);
    EXPECT_NEAR(runs[1]["v_true"].get<double>(), v_step, kTol * v_base);
    // No noise: measured is true.
    EXPECT_EQ(runs[1]["v_measured"].get<double>(), runs[1]["v_true"].get<double>());
    EXPECT_EQ(c["totals"]["cams_to_v_reduction"]["50"], 1);
    EXPECT_EQ(c["totals"]["cams_to_v_reduction"]["90"], 1);
    EXPECT_EQ(c["totals"]["start_matrix_error"].get<double>(), 0.0);
    // The first step's inputs are the optimisation's.
    const json& u = runs[1]["inputs"][0];
    const json& uo = opt["inputs"][0];
    EXPECT_NEAR(u["sine_deg"].get<double>(), uo["sine_deg"].get<double>(), 1e-6);
    EXPECT_NEAR(u["cosine_deg"].get<double>(), uo["cosine_deg"].get<double>(), 1e-6);
  }
}

TEST(SimulationOperation, TheControllerModelIsThePlantWithTheMembersGivenChanged) {
  const json same = operation("campaign_simulation").run(request(R"("controller": {"max_iterations": 1})"), {}).document;
  const json other = operation("campaign_simulation")
                         .run(request(R"("controller_model": {"model": {"apparent_mass": false}}, "controller": {"max_iterations": 1})"), {})
                         .document;
  EXPECT_EQ(same["campaign"]["totals"]["start_matrix_error"].get<double>(), 0.0);
  // The pairing the core names no_apparent_mass_model: a matrix error well above round-off.
  EXPECT_GT(other["campaign"]["totals"]["start_matrix_error"].get<double>(), 0.1);
  // A controller model with another z (blade count) is refused.
  expect_field_error(request(R"("controller_model": {"rotor": {"blade_count": 3}})"), "/controller_model", code::kConflict);
  // An error inside the controller model points into it.
  expect_field_error(request(R"("controller_model": {"model": {"aerodynamics": "vortex"}})"), "/controller_model/model/aerodynamics",
                     code::kInvalidValue);
}

TEST(SimulationOperation, BadSettingsAreFieldErrors) {
  expect_field_error(request(R"("controller": {"identification": "rls", "forgetting_factor": 1.5})"),
                     "/controller/forgetting_factor", code::kOutOfRange);
  expect_field_error(request(R"("controller": {"identification": "rls", "forgetting_factor": 0})"),
                     "/controller/forgetting_factor", code::kOutOfRange);
  expect_field_error(request(R"("controller": {"identification": "pid"})"), "/controller/identification", code::kInvalidValue);
  expect_field_error(request(R"("controller": {"update": "bold"})"), "/controller/update", code::kInvalidValue);
  expect_field_error(request(R"("start": {"strategy": "guess"})"), "/start/strategy", code::kInvalidValue);
  expect_field_error(request(R"("rig": {"measurement_sd": -1e-4})"), "/rig/measurement_sd", code::kOutOfRange);
  expect_field_error(request(R"("rig": {"measurement_sd": [1e-4, 1e-4, 1e-4, -1e-4, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]})"),
                     "/rig/measurement_sd/3", code::kOutOfRange);
  expect_field_error(request(R"("rig": {"measurement_sd": [1e-4, 1e-4]})"), "/rig/measurement_sd", code::kOutOfRange);
  expect_field_error(request(R"("rig": {"cam_error_deg": -0.1})"), "/rig/cam_error_deg", code::kOutOfRange);
  expect_field_error(request(R"("controller": {"measurement_sd": 0})"), "/controller/measurement_sd", code::kOutOfRange);
  expect_field_error(request(R"("controller": {"identification": "kalman", "process_sd_matrix_fraction": -0.1})"),
                     "/controller/process_sd_matrix_fraction", code::kOutOfRange);
  expect_field_error(request(R"("controller": {"identification": "batch", "forgetting_factor": 0.9})"),
                     "/controller/forgetting_factor", code::kConflict);
  expect_field_error(request(R"("rig": {"gains": [{"magnitude": 1}]})"), "/rig/gains", code::kOutOfRange);
  expect_field_error(request(R"("seeds": {"count": 0})"), "/seeds/count", code::kOutOfRange);
  expect_field_error(request(R"("seeds": {"count": 1001})"), "/seeds/count", code::kOutOfRange);
  expect_field_error(request(R"("controller": {"max_iterations": 0})"), "/controller/max_iterations", code::kOutOfRange);
  expect_field_error(request(R"("rig": {"noise": 1})"), "/rig/noise", code::kUnknownField);
}

// What ControllerOptions and CampaignSimulationOptions::validate refuse (the decoder keeps the contract's upper
// limits) is a field error at the member's pointer, the given value in the request's unit as sent (degrees,
// per deg^2), not the core's radians.
TEST(SimulationOperation, CoreSettingIssuesAnswerAtTheFieldInTheRequestsUnits) {
  struct Case {
    const char* rest;
    const char* pointer;
    const char* got;
  };
  const Case cases[] = {
      {R"("controller": {"max_amplitude_deg": -4})", "/controller/max_amplitude_deg", "-4"},
      {R"("controller": {"harmonics": [3, 5], "max_step_deg": [1.5, -0.5]})", "/controller/max_step_deg/1", "-0.5"},
      {R"("controller": {"step_weight_per_deg2": -0.02})", "/controller/step_weight_per_deg2", "-0.02"},
      {R"("controller": {"input_weight_per_deg2": [0, -3]})", "/controller/input_weight_per_deg2/1", "-3"},
      {R"("controller": {"output_weights": -1})", "/controller/output_weights", "-1"},
      {R"("controller": {"target_reduction_j": 1})", "/controller/target_reduction_j", "1"},
      {R"("controller": {"stall_tolerance": 1})", "/controller/stall_tolerance", "1"},
      {R"("controller": {"divergence_factor": 1})", "/controller/divergence_factor", "1"},
      {R"("controller": {"rank_tolerance": -1e-3})", "/controller/rank_tolerance", "-0.001"},
      {R"("controller": {"start_matrix_sd_fraction": -1})", "/controller/start_matrix_sd_fraction", "-1"},
      {R"("start": {"strategy": "perturbations", "perturbation_deg": -1.5})", "/start/perturbation_deg", "-1.5"},
      {R"("rig": {"cam_error_deg": -0.1})", "/rig/cam_error_deg", "-0.1"},
      {R"("seeds": {"count": -3})", "/seeds/count", "-3"},
      {R"("controller": {"harmonics": [3, 0]})", "/controller/harmonics/1", "0"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.rest);
    try {
      operation("campaign_simulation").validate(request(c.rest), {});
      ADD_FAILURE() << "accepted";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.pointer, c.pointer) << e.what();
      EXPECT_EQ(e.code, code::kOutOfRange) << e.what();
      EXPECT_EQ(e.got, c.got) << e.what();
    }
  }
  // One output weight for all reads as such (the controller's z has 4 per vibration harmonic).
  EXPECT_NO_THROW(operation("campaign_simulation").validate(request(R"("controller": {"output_weights": 2})"), {}));
}

TEST(SimulationOperation, ProgressRisesToOneAndACancelEndsTheWork) {
  const json body = request(R"("rig": {"measurement_sd": 7e-4, "cam_error_deg": 0.1}, "controller": {"max_iterations": 3}, "seeds": {"count": 3})");
  std::vector<double> seen;
  const Answer a = operation("campaign_simulation").run(body, {.progress = [&](double f) { seen.push_back(f); }});
  ASSERT_FALSE(seen.empty());
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]);
  EXPECT_EQ(seen.back(), 1.0);
  EXPECT_EQ(a.status, Status::kDone);
  EXPECT_EQ(a.document["monte_carlo"]["seeds"], 3);
  EXPECT_EQ(a.document["monte_carlo"]["finished"], 3);
  EXPECT_EQ(a.document["campaign"]["seed"], 1);

  // Cancelled at the first progress report: the answer says so, with what was finished.
  std::atomic<bool> cancel{false};
  const Answer c = operation("campaign_simulation")
                       .run(body, {.progress = [&](double) { cancel = true; }, .cancel = &cancel});
  EXPECT_EQ(c.status, Status::kCancelled);
  EXPECT_EQ(c.document["status"], "cancelled");
  EXPECT_LT(c.document["monte_carlo"]["finished"].get<int>(), 3);

  // A single campaign cancelled before its first run.
  std::atomic<bool> at_once{true};
  const Answer d = operation("campaign_simulation").run(request(""), {.cancel = &at_once});
  EXPECT_EQ(d.status, Status::kCancelled);
}

}  // namespace
}  // namespace cyclo::api

// A stored campaign's controller (api/campaign_controller.h): settings checked against the campaign; runs
// replayed in order; errors point at the run.
namespace cyclo::api {
namespace {

TEST(CampaignController, SettingsAndRunsAreCheckedWithTheirPointers) {
  const json case_request = parse_json(R"({"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}}, "model": {"steps_per_revolution": 180}})");
  const json harmonics = json::array({3});
  EXPECT_EQ(decode_campaign_controller(parse_json(R"({"identification": "kalman", "start": "perturbations"})"), case_request, harmonics).start,
            hhc::Start::kPerturbations);
  const auto refused = [&](const char* settings, const std::string& pointer) {
    try {
      (void)decode_campaign_controller(parse_json(settings), case_request, harmonics);
      ADD_FAILURE() << "accepted " << settings;
    } catch (const FieldError& e) {
      EXPECT_EQ(e.pointer, pointer) << e.what();
    }
  };
  refused(R"({"identification": "rls", "forgetting_factor": 0})", "/forgetting_factor");
  refused(R"({"max_amplitude_deg": -1})", "/max_amplitude_deg");
  refused(R"({"max_step_deg": [-1]})", "/max_step_deg/0");
  try {
    (void)decode_campaign_controller(parse_json(R"({"step_weight_per_deg2": -0.5})"), case_request, harmonics, {}, "/controller");
    ADD_FAILURE() << "accepted a negative step weight";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.pointer, "/controller/step_weight_per_deg2");
    EXPECT_EQ(e.got, "-0.5");  // per deg^2, as given (the core holds 1641.4 per rad^2)
  }
  refused(R"({"start": "guess"})", "/start");
  refused(R"({"harmonics": [3]})", "/harmonics");
  refused(R"({"lambda": 1})", "/lambda");

  const json settings = parse_json(R"({"identification": "rls"})");
  const json z0 = run_performance(case_request)["vibration"]["z"];
  const auto step = [&](const std::vector<CampaignRunRef>& runs) {
    return run_campaign_controller(case_request, harmonics, settings, runs, {}, {}, {});
  };
  const auto refused_runs = [&](const std::vector<CampaignRunRef>& runs, const std::string& pointer) {
    try {
      (void)step(runs);
      ADD_FAILURE() << "accepted";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.pointer, pointer) << e.what();
    }
  };
  const json at5 = json::array({encode_hhc_input({5, 0.01, 0.0})});
  refused_runs({}, "/runs");
  refused_runs({{"a", RunKind::kBaseline, json::array(), z0}, {"b", RunKind::kBaseline, json::array(), z0}}, "/runs/1/kind");
  refused_runs({{"a", RunKind::kBaseline, json::array(), z0}, {"b", RunKind::kOther, at5, z0}}, "/runs/1/hhc/0/harmonic");
  // One baseline: the controller starts from the model's matrix and proposes its first input.
  const json out = step({{"a", RunKind::kBaseline, json::array(), z0}});
  EXPECT_EQ(out["controller"]["runs_used"], 1);
  EXPECT_EQ(out["controller"]["next"]["status"], "ok");
  EXPECT_EQ(out["controller"]["status"], "running");
}

}  // namespace
}  // namespace cyclo::api
