// The vortex model through the JSON operations (issue 17): model.aerodynamics "vortex" and model.vortex decoded
// with the contract's limits and conflicts, the inflow "none", the march's record and channels in the response,
// its flow pictures, progress and cancellation per revolution, and the sensitivity cache. Small marches (60 steps,
// a few revolutions: well under a second each).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include "cyclo/api/hhc.h"
#include "cyclo/api/performance.h"
#include "cyclo/hhc/response.h"
#include "cyclo/rotor/vortex/rotor.h"

namespace cyclo::api {
namespace {

// A small march: 60 steps (6 deg), `revolutions` of them; time history on.
json small_vortex(int revolutions = 3, int frames = 0) {
  return {{"operating_point", {{"rpm", 600}, {"pitch", {{"amplitude_deg", 30}}}}},
          {"model",
           {{"aerodynamics", "vortex"},
            {"time_history", true},
            {"vortex",
             {{"steps_per_revolution", 60}, {"min_revolutions", 2}, {"max_revolutions", revolutions},
              {"average_revolutions", 1}, {"flow_frames", frames}}}}}};
}

TEST(VortexCodec, DecodesTheSettingsAndTakesInflowNoneWhenAbsent) {
  const json body = parse_json(R"({"model": {"aerodynamics": "vortex", "vortex": {
      "steps_per_revolution": 120, "min_revolutions": 3, "max_revolutions": 7, "average_revolutions": 2,
      "periodicity_tolerance": 0.01, "lesp_critical": 0.2, "leading_edge_shedding": false, "finite_span": false,
      "flow_frames": 5}}})");
  const rotor::ModelOptions m = decode_performance_request(body).rotor_case.model;
  EXPECT_EQ(m.aerodynamics, "vortex");
  EXPECT_EQ(m.inflow, "none");
  EXPECT_EQ(m.vortex.steps_per_revolution, 120);
  EXPECT_EQ(m.vortex.min_revolutions, 3);
  EXPECT_EQ(m.vortex.max_revolutions, 7);
  EXPECT_EQ(m.vortex.average_revolutions, 2);
  EXPECT_DOUBLE_EQ(m.vortex.periodicity_tolerance, 0.01);
  EXPECT_DOUBLE_EQ(m.vortex.lesp_critical, 0.2);
  EXPECT_FALSE(m.vortex.leading_edge_shedding);
  EXPECT_FALSE(m.vortex.finite_span);
  EXPECT_EQ(m.vortex.flow_frames, 5);
  // Without model.vortex: the core's defaults; an explicit "none" is the same.
  const rotor::ModelOptions d =
      decode_performance_request(parse_json(R"({"model": {"aerodynamics": "vortex", "inflow": "none"}})")).rotor_case.model;
  EXPECT_EQ(d.inflow, "none");
  EXPECT_EQ(d.vortex.steps_per_revolution, rotor::VortexModelOptions{}.steps_per_revolution);
  EXPECT_EQ(d.vortex.max_revolutions, rotor::VortexModelOptions{}.max_revolutions);
  // The other models keep the uniform inflow by default.
  EXPECT_EQ(decode_performance_request(json::object()).rotor_case.model.inflow, "uniform");
}

struct BadVortex {
  const char* name;
  const char* model;  // the model member
  const char* code;
  const char* pointer;
};
void PrintTo(const BadVortex& b, std::ostream* os) { *os << b.name << ": " << b.model; }

class InvalidVortexRequest : public ::testing::TestWithParam<BadVortex> {};

TEST_P(InvalidVortexRequest, IsRefusedNamingTheField) {
  const BadVortex& b = GetParam();
  const json body = {{"model", parse_json(b.model)}};
  try {
    (void)decode_performance_request(body);
    FAIL() << "accepted: " << b.model;
  } catch (const FieldError& e) {
    EXPECT_EQ(e.code, b.code) << e.what();
    EXPECT_EQ(e.pointer, b.pointer) << e.what();
    EXPECT_FALSE(e.expected.empty());
    EXPECT_FALSE(e.got.empty());
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, InvalidVortexRequest,
    ::testing::Values(
        BadVortex{"settings_without_the_model", R"({"vortex": {"steps_per_revolution": 60}})", code::kConflict, "/model/vortex"},
        BadVortex{"settings_with_another_model", R"({"aerodynamics": "dynamic_stall", "vortex": {}})", code::kConflict,
                  "/model/vortex"},
        BadVortex{"uniform_inflow", R"({"aerodynamics": "vortex", "inflow": "uniform"})", code::kConflict, "/model/inflow"},
        BadVortex{"dmst_inflow", R"({"aerodynamics": "vortex", "inflow": "dmst"})", code::kConflict, "/model/inflow"},
        BadVortex{"unknown_inflow", R"({"aerodynamics": "vortex", "inflow": "wake"})", code::kInvalidValue, "/model/inflow"},
        BadVortex{"steps_not_a_divisor", R"({"aerodynamics": "vortex", "vortex": {"steps_per_revolution": 100}})",
                  code::kConflict, "/model/vortex/steps_per_revolution"},
        BadVortex{"grid_not_a_multiple", R"({"aerodynamics": "vortex", "steps_per_revolution": 200})", code::kConflict,
                  "/model/steps_per_revolution"},
        BadVortex{"steps_too_few", R"({"aerodynamics": "vortex", "vortex": {"steps_per_revolution": 20}})",
                  code::kOutOfRange, "/model/vortex/steps_per_revolution"},
        BadVortex{"steps_too_many", R"({"aerodynamics": "vortex", "steps_per_revolution": 3600, "vortex": {"steps_per_revolution": 1800}})",
                  code::kOutOfRange, "/model/vortex/steps_per_revolution"},
        BadVortex{"min_revolutions_one", R"({"aerodynamics": "vortex", "vortex": {"min_revolutions": 1}})", code::kOutOfRange,
                  "/model/vortex/min_revolutions"},
        BadVortex{"max_below_min", R"({"aerodynamics": "vortex", "vortex": {"min_revolutions": 8, "max_revolutions": 6}})",
                  code::kConflict, "/model/vortex/max_revolutions"},
        BadVortex{"max_revolutions_huge", R"({"aerodynamics": "vortex", "vortex": {"max_revolutions": 1000}})",
                  code::kOutOfRange, "/model/vortex/max_revolutions"},
        BadVortex{"tolerance_zero", R"({"aerodynamics": "vortex", "vortex": {"periodicity_tolerance": 0}})",
                  code::kOutOfRange, "/model/vortex/periodicity_tolerance"},
        BadVortex{"lesp_negative", R"({"aerodynamics": "vortex", "vortex": {"lesp_critical": -0.1}})", code::kOutOfRange,
                  "/model/vortex/lesp_critical"},
        BadVortex{"shedding_not_boolean", R"({"aerodynamics": "vortex", "vortex": {"leading_edge_shedding": 1}})",
                  code::kWrongType, "/model/vortex/leading_edge_shedding"},
        BadVortex{"frames_too_many", R"({"aerodynamics": "vortex", "vortex": {"flow_frames": 73}})", code::kOutOfRange,
                  "/model/vortex/flow_frames"},
        BadVortex{"frames_past_the_steps", R"({"aerodynamics": "vortex", "vortex": {"steps_per_revolution": 60, "flow_frames": 61}})",
                  code::kOutOfRange, "/model/vortex/flow_frames"},
        BadVortex{"unknown_member", R"({"aerodynamics": "vortex", "vortex": {"steps": 60}})", code::kUnknownField,
                  "/model/vortex/steps"},
        BadVortex{"not_an_object", R"({"aerodynamics": "vortex", "vortex": 60})", code::kWrongType, "/model/vortex"},
        BadVortex{"unknown_periodicity", R"({"aerodynamics": "vortex", "vortex": {"periodicity": "sometimes"}})",
                  code::kInvalidValue, "/model/vortex/periodicity"},
        BadVortex{"standard_error_tolerance_zero", R"({"aerodynamics": "vortex", "vortex": {"standard_error_tolerance": 0}})",
                  code::kOutOfRange, "/model/vortex/standard_error_tolerance"},
        BadVortex{"transient_negative", R"({"aerodynamics": "vortex", "vortex": {"transient_revolutions": -1}})",
                  code::kOutOfRange, "/model/vortex/transient_revolutions"},
        // The core's rule (three averaged revolutions at least), answered at its field.
        BadVortex{"too_few_revolutions_for_a_standard_error",
                  R"({"aerodynamics": "vortex", "vortex": {"periodicity": "standard_error", "transient_revolutions": 4, "max_revolutions": 6}})",
                  code::kOutOfRange, "/model/vortex/max_revolutions"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(VortexCodec, InflowNoneWorksWithTheAttachedModel) {
  // "none": still air at the blades, no unknowns; the hub load is then the kernel's at zero inflow.
  const json body = parse_json(R"({"model": {"inflow": "none"}})");
  const json r = run_performance(body);
  EXPECT_EQ(r["inflow"]["model"], "none");
  EXPECT_EQ(r["inflow"]["velocity_m_s"].get<double>(), 0.0);
  const PerformanceRequest req = decode_performance_request(body);
  const rotor::RotorModel model(req.rotor_case);
  const auto hub = model.revolution<double>(std::span<const rotor::HarmonicInput>(req.rotor_case.harmonics), 0.0, 0.0);
  const double fx = hub.mean_fx;
  EXPECT_NEAR(r["mean"]["fx_n"].get<double>(), fx, 1e-9 * std::max(1.0, std::abs(fx)));
}

TEST(VortexPerformance, ReportsTheMarchItsChannelsAndItsFlowPictures) {
  const json r = run_performance(small_vortex(3, 3));
  EXPECT_EQ(r["aerodynamics"]["model"], "vortex");
  EXPECT_EQ(r["inflow"]["model"], "none");
  EXPECT_EQ(r["convergence"]["periodic_solution"], "march");
  const int revs = r["convergence"]["periodic_revolutions"].get<int>();
  EXPECT_GE(revs, 2);
  EXPECT_LE(revs, 3);
  EXPECT_EQ(r["aerodynamics"]["revolutions"].get<int>(), revs);
  EXPECT_EQ(r["aerodynamics"]["last_change"].get<double>(), r["convergence"]["periodic_residual"].get<double>());
  EXPECT_EQ(r["convergence"]["periodic_tolerance"].get<double>(), rotor::VortexModelOptions{}.periodicity_tolerance);
  EXPECT_GT(r["aerodynamics"]["free_vortices"].get<long>(), 0);
  EXPECT_EQ(r["aerodynamics"]["vortex"]["steps_per_revolution"], 60);
  // The channels on the model's 360-step grid; the LEV flags are 0 or 1, and their mean is the reported fraction
  // (each march step covers six grid samples).
  const json& blade = r["time_history"]["blade"];
  ASSERT_EQ(blade["lesp"].size(), 360u);
  ASSERT_EQ(blade["lev"].size(), 360u);
  ASSERT_EQ(blade["alpha_effective_deg"].size(), 360u);
  double shed = 0;
  for (const auto& v : blade["lev"]) {
    EXPECT_TRUE(v.get<double>() == 0.0 || v.get<double>() == 1.0);
    shed += v.get<double>();
  }
  const double fraction = r["aerodynamics"]["lev_fraction"].get<double>();
  EXPECT_NEAR(fraction, shed / 360.0, 1e-12);
  EXPECT_GT(fraction, 0.0) << "30 deg sheds at the leading edge somewhere on the orbit";
  // The LESP channel is A0 of the march, held at the critical value while a leading-edge vortex is shed.
  const double crit = rotor::VortexModelOptions{}.lesp_critical;
  double top = 0;
  for (const auto& v : blade["lesp"]) top = std::max(top, std::abs(v.get<double>()));
  EXPECT_GT(top, 0.5 * crit);
  // Three frames, evenly spaced in blade 1's azimuth (0, 120, 240 deg), each an SVG document.
  const json& flow = r["flow"];
  ASSERT_EQ(flow["frames"], 3);
  ASSERT_EQ(flow["svg"].size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(flow["azimuth_deg"][k].get<double>(), 120.0 * k, 1e-9);
    EXPECT_GT(flow["vortices"][k].get<long>(), 0);
    const std::string svg = flow["svg"][k].get<std::string>();
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    EXPECT_NE(svg.find("</svg>"), std::string::npos);
  }
  EXPECT_FALSE(run_performance(small_vortex(2, 0)).contains("flow")) << "no frames asked for, none drawn";
}

TEST(VortexPerformance, TheStandardErrorCriterionIsReportedAsTheResidual) {
  // periodicity "standard_error": every revolution after the transient enters the phase average, and the march
  // stops once the average's standard error is below the tolerance (1 here, the largest the contract takes:
  // met as soon as the criterion may stop, with three averaged revolutions, the fewest it takes, vortex/rotor.h).
  // The residual reported is that error.
  json body = small_vortex(5);
  body["model"]["vortex"]["periodicity"] = "standard_error";
  body["model"]["vortex"]["transient_revolutions"] = 1;
  body["model"]["vortex"]["standard_error_tolerance"] = 1.0;
  const json r = run_performance(body);
  const json& conv = r["convergence"];
  const json& a = r["aerodynamics"];
  EXPECT_EQ(conv["periodic_criterion"], "standard_error");
  EXPECT_EQ(conv["periodic_tolerance"].get<double>(), 1.0);
  EXPECT_TRUE(conv["periodic_converged"].get<bool>());
  const int revs = conv["periodic_revolutions"].get<int>();
  EXPECT_EQ(revs, 4) << "one transient revolution, then three averaged";
  EXPECT_EQ(conv["averaged_revolutions"].get<int>(), revs - 1);
  EXPECT_EQ(a["averaged_revolutions"].get<int>(), revs - 1);
  EXPECT_EQ(conv["periodic_residual"].get<double>(), a["standard_error"].get<double>());
  EXPECT_GT(a["standard_error"].get<double>(), 0.0);
  EXPECT_LT(a["standard_error"].get<double>(), 1.0);
  EXPECT_GE(a["standard_error_ct"].get<double>(), 0.0);
  EXPECT_GE(a["standard_error_blade_passage"].get<double>(), 0.0);
  EXPECT_EQ(a["vortex"]["periodicity"], "standard_error");
  // The default criterion reports the change as the residual, and a standard error beside it.
  const json d = run_performance(small_vortex(3));
  EXPECT_EQ(d["convergence"]["periodic_criterion"], "change");
  EXPECT_EQ(d["convergence"]["periodic_residual"].get<double>(), d["aerodynamics"]["last_change"].get<double>());
}

TEST(VortexPerformance, ProgressPerRevolutionAndACancelStopsTheMarch) {
  // A 1e-12 tolerance keeps the march going to its four revolutions.
  PerformanceRequest all = decode_performance_request(small_vortex(4));
  all.rotor_case.model.vortex.periodicity_tolerance = 1e-12;
  std::vector<double> seen;
  (void)run_performance(all, {}, [&](double f) { seen.push_back(f); });
  // Before each of the four revolutions: 0, 1/4, 2/4, 3/4 of the one evaluation.
  ASSERT_EQ(seen.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(seen[k], k / 4.0);

  // A budget cancelled after two revolutions: the march stops at the next one (hhc::Interrupted, cancelled).
  hhc::Budget budget;
  std::vector<double> before_cancel;
  budget.cancelled = [&] { return before_cancel.size() >= 2; };
  Limits limits;
  limits.budget = &budget;
  try {
    (void)run_performance(all, limits, [&](double f) { before_cancel.push_back(f); });
    FAIL() << "the cancelled march finished";
  } catch (const hhc::Interrupted& e) {
    EXPECT_EQ(e.reason, hhc::Interrupted::Reason::kCancelled);
  }
  EXPECT_EQ(before_cancel.size(), 2u) << "two revolutions began; the third was refused";
}

TEST(VortexPerformance, TheWorkEstimateIsTheMeasuredDefaultCase) {
  rotor::PerformanceCase c;
  EXPECT_EQ(estimated_evaluation_cpu_s(c), 0.0) << "the blade-element models cost milliseconds";
  c.model.aerodynamics = "vortex";
  c.model.inflow = "none";
  // README, "The vortex model": 11.6 s of CPU for the default case (12 revolutions of 180 steps, 4 blades).
  EXPECT_DOUBLE_EQ(estimated_evaluation_cpu_s(c), 11.6);
  // Half the revolutions: a quarter (the vortices shed grow with the revolutions marched).
  c.model.vortex.max_revolutions = 6;
  EXPECT_DOUBLE_EQ(estimated_evaluation_cpu_s(c), 11.6 / 4);
}

// A sensitivity request on the small march, one harmonic (two columns).
json small_sensitivity(double rpm) {
  json b = small_vortex(2);
  b["model"]["time_history"] = false;
  b["operating_point"]["rpm"] = rpm;
  b["sensitivity"] = {{"harmonics", {3}}, {"scheme", "forward"}, {"perturbation_deg", 1}};
  return b;
}

TEST(SensitivityCache, ASecondIdenticalRequestReusesTheMatrixAndAnotherCaseDoesNot) {
  SensitivityCache::instance().clear();
  const json first = run_sensitivity(small_sensitivity(600));
  ASSERT_TRUE(first.contains("sensitivity"));
  EXPECT_FALSE(first["sensitivity"]["cached"].get<bool>());
  // The baseline and two forward differences (no warm start with inflow "none"; the reported baseline's re-run
  // is not in the response's counters).
  EXPECT_EQ(first["statistics"]["model_evaluations"].get<long>(), 3);
  EXPECT_EQ(first["scheme"], "forward");

  const json again = run_sensitivity(small_sensitivity(600));
  EXPECT_TRUE(again["sensitivity"]["cached"].get<bool>());
  EXPECT_EQ(again["sensitivity"]["key"], first["sensitivity"]["key"]);
  EXPECT_EQ(again["statistics"]["model_evaluations"].get<long>(), 0) << "no model evaluation for a cached matrix";
  EXPECT_EQ(again["matrix"], first["matrix"]);
  EXPECT_EQ(again["baseline"], first["baseline"]);

  // Another case (a different speed): computed, and a different key.
  const json other = run_sensitivity(small_sensitivity(650));
  EXPECT_FALSE(other["sensitivity"]["cached"].get<bool>());
  EXPECT_NE(other["sensitivity"]["key"], first["sensitivity"]["key"]);
  EXPECT_GT(other["statistics"]["model_evaluations"].get<long>(), 0);
  EXPECT_NE(other["matrix"], first["matrix"]);

  // Exact derivatives asked for: the vortex model has none, so the same forward matrix, with the reason.
  json exact = small_sensitivity(600);
  exact["sensitivity"]["scheme"] = "exact";
  const json e = run_sensitivity(exact);
  EXPECT_TRUE(e["sensitivity"]["cached"].get<bool>());
  EXPECT_EQ(e["scheme"], "forward");
  EXPECT_NE(e.value("note", "").find("forward differences"), std::string::npos);

  // A single step on the same case shares the entry (its default: exact, which falls back to forward at 1 deg).
  json step = small_sensitivity(600);
  step.erase("sensitivity");
  step["optimisation"] = {{"method", "single_step"}, {"harmonics", {3}}};
  const json s = run_optimisation(step);
  EXPECT_TRUE(s["sensitivity"]["cached"].get<bool>());
  // Only the optimised inputs' response is run (the cache holds the baseline).
  EXPECT_EQ(s["statistics"]["model_evaluations"].get<long>(), 1);
  const std::size_t bounded = SensitivityCache::kCapacity;
  EXPECT_LE(SensitivityCache::instance().size(), bounded);
}

TEST(SensitivityCache, IsBoundedDroppingTheLeastRecentlyUsed) {
  SensitivityCache& cache = SensitivityCache::instance();
  cache.clear();
  for (std::size_t i = 0; i < SensitivityCache::kCapacity + 3; ++i) cache.put("k" + std::to_string(i), {});
  EXPECT_EQ(cache.size(), SensitivityCache::kCapacity);
  EXPECT_EQ(cache.find("k0"), nullptr);
  EXPECT_EQ(cache.find("k2"), nullptr);
  EXPECT_NE(cache.find("k3"), nullptr);
  // k3 is now the most recent: one more entry drops k4 instead.
  cache.put("extra", {});
  EXPECT_NE(cache.find("k3"), nullptr);
  EXPECT_EQ(cache.find("k4"), nullptr);
  cache.clear();
}

TEST(SensitivityCache, AttachedModelsAreNotCached) {
  SensitivityCache::instance().clear();
  const json r = run_sensitivity(parse_json(R"({"sensitivity": {"harmonics": [3], "scheme": "forward"}})"));
  EXPECT_FALSE(r.contains("sensitivity"));
  EXPECT_EQ(SensitivityCache::instance().size(), 0u);
}

}  // namespace
}  // namespace cyclo::api
