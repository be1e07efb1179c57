// The cyclo binary as a user runs it: exit status, stdout, stderr.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "cyclo/api/operations.h"
#include "cyclo/api/reader.h"

namespace {

struct CliRun {
  int status = -1;
  std::string out, err;
};

CliRun run(const std::string& args, const std::string& input) {
  const char* bin = std::getenv("CYCLO_BIN");
  const std::string dir = bin ? bin : "build/bin";
  // ctest runs tests as parallel processes: file names unique to this process and call.
  static int call = 0;
  const std::string stem = testing::TempDir() + "cyclo_cli_" + std::to_string(getpid()) + "_" + std::to_string(call++);
  const std::string in = stem + ".json", err = stem + ".err";
  std::ofstream(in) << input;
  const std::string cmd = dir + "/cyclo " + args + " < " + in + " 2> " + err;
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream e(err);
  r.err.assign(std::istreambuf_iterator<char>(e), std::istreambuf_iterator<char>());
  std::remove(in.c_str());
  std::remove(err.c_str());
  return r;
}

TEST(Cli, PerformanceWritesTheVortexModelsFlowPictures) {
  const std::string dir = testing::TempDir() + "cyclo_flow_" + std::to_string(getpid());
  const std::string body = R"({"model": {"aerodynamics": "vortex", "vortex": {"steps_per_revolution": 60,
      "min_revolutions": 2, "max_revolutions": 2, "flow_frames": 3}}})";
  const CliRun r = run("performance --compact --flow-svg " + dir, body);
  ASSERT_EQ(r.status, 0) << r.err;
  const cyclo::api::json out = cyclo::api::parse_json(r.out);
  ASSERT_EQ(out["flow"]["files"].size(), 3u);
  EXPECT_FALSE(out["flow"].contains("svg")) << "the files in place of the SVG text";
  for (int k = 0; k < 3; ++k) {
    const std::string file = out["flow"]["files"][k].get<std::string>();
    EXPECT_EQ(file, dir + "/flow-00" + std::to_string(k) + ".svg");
    std::ifstream f(file);
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("</svg>"), std::string::npos) << file;
    std::remove(file.c_str());
  }
  std::remove(dir.c_str());
  // Another model has no flow pictures: a conflict naming the field; another command does not take the option.
  const CliRun attached = run("performance --flow-svg " + dir, "{}");
  EXPECT_EQ(attached.status, 2);
  EXPECT_NE(attached.err.find("/model/aerodynamics"), std::string::npos) << attached.err;
  EXPECT_EQ(run("sensitivity --flow-svg " + dir, "{}").status, 2);
}

TEST(Cli, PerformanceAnswersTheMinimumRequest) {
  const CliRun r = run("performance -", R"({"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}}})");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = cyclo::api::parse_json(r.out);
  EXPECT_GT(j["mean"]["thrust_n"].get<double>(), 0.0);
  EXPECT_EQ(j["vibration"]["labels"][0], "ctx_s_4");
}

TEST(Cli, BadInputExitsTwoWithThePointerOnStderr) {
  const CliRun r = run("performance", R"({"operating_point": {"rpm": "fast"}})");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(r.out.empty());
  const auto j = cyclo::api::parse_json(r.err);
  EXPECT_EQ(j["error"]["pointer"], "/operating_point/rpm");
  EXPECT_EQ(j["error"]["code"], "wrong_type");
}

TEST(Cli, MalformedJsonExitsTwo) {
  const CliRun r = run("performance", "{nope");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(cyclo::api::parse_json(r.err)["error"]["code"], "invalid_json");
}

TEST(Cli, HelpOnEverySubcommand) {
  const CliRun top = run("--help", "");
  EXPECT_EQ(top.status, 0);
  EXPECT_NE(top.out.find("performance"), std::string::npos);
  // Every command listed in the overview answers --help with exit 0.
  std::size_t pos = top.out.find("Commands:");
  ASSERT_NE(pos, std::string::npos);
  int listed = 0;
  for (std::size_t line = top.out.find('\n', pos); line != std::string::npos; line = top.out.find('\n', line + 1)) {
    if (top.out.compare(line + 1, 2, "  ") != 0) continue;
    const std::size_t start = line + 3, end = top.out.find(' ', start);
    const std::string name = top.out.substr(start, end - start);
    if (name.empty()) continue;
    const CliRun h = run(name + " --help", "");
    EXPECT_EQ(h.status, 0) << name;
    EXPECT_NE(h.out.find("usage: cyclo " + name), std::string::npos) << name;
    ++listed;
  }
  EXPECT_GE(listed, 1);
}

TEST(Cli, UnknownCommandAndOptionExitTwo) {
  EXPECT_EQ(run("perf", "{}").status, 2);
  EXPECT_EQ(run("performance --fast", "{}").status, 2);
}

TEST(Cli, CalibratePrintsTablesAReductionTakesInline) {
  const CliRun r = run("calibrate --compact", R"({"name": "rig-a", "fx": {"points": [
      {"frequency_hz": 200, "magnitude": 1.2, "phase_deg": -20}, {"frequency_hz": 0, "magnitude": 1, "phase_deg": 0}]}})");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = cyclo::api::parse_json(r.out);
  EXPECT_EQ(j["name"], "rig-a");
  EXPECT_EQ(j["axes"]["fx"]["source"], "table");
  EXPECT_EQ(j["axes"]["fx"]["points"][0]["frequency_hz"], 0);  // sorted by frequency
  EXPECT_EQ(j["axes"]["fx"]["max_hz"], 200);
  const CliRun none = run("calibrate", R"({"name": "rig-a"})");
  EXPECT_EQ(none.status, 2);
  EXPECT_EQ(cyclo::api::parse_json(none.err)["error"]["pointer"], "/fx");
}

// The single step u = T^+ (z_ref - z0) with T^+ the Moore-Penrose pseudo-inverse, computed here by a
// complete orthogonal decomposition (the service's code uses an SVD): the test's own route to the answer.
Eigen::VectorXd moore_penrose_step(const Eigen::MatrixXd& t, const Eigen::VectorXd& z0) {
  return t.completeOrthogonalDecomposition().pseudoInverse() * (-z0);
}

Eigen::VectorXd as_vector(const cyclo::api::json& a) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) v[static_cast<Eigen::Index>(i)] = a[i].get<double>();
  return v;
}

// One 3/Rev input as a request's hhc list.
std::string hhc3(double sine_deg, double cosine_deg) {
  cyclo::api::json h = cyclo::api::json::object();
  h["harmonic"] = 3;
  h["sine_deg"] = sine_deg;
  h["cosine_deg"] = cosine_deg;
  return cyclo::api::json::array({h}).dump();
}

cyclo::api::json as_json(const Eigen::VectorXd& v) {
  cyclo::api::json a = cyclo::api::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// Analytic anchor: runs made by a known linear plant z = z0 + T u (16 outputs, the 3s and 3c inputs in
// degrees). Least squares on exact data identifies T itself, so the campaign's single step must be
// T^+ (-z0), computed here; the expected values come from the plant the test chose, not from the model.
TEST(Cli, CampaignSingleStepOfAKnownLinearPlant) {
  constexpr int kOutputs = 16;  // the model's vibration vector at the default 4 blades: 4 harmonics x 4
  Eigen::MatrixXd t(kOutputs, 2);
  Eigen::VectorXd z0(kOutputs);
  for (int i = 0; i < kOutputs; ++i) {
    z0[i] = 1e-3 * std::sin(0.7 * i + 0.3);
    t(i, 0) = 2e-4 * std::cos(0.4 * i + 1.0);
    t(i, 1) = 3e-4 * std::sin(1.3 * i - 0.2);
  }
  cyclo::api::json runs = cyclo::api::json::array();
  runs.push_back({{"kind", "baseline"}, {"vibration", {{"z", as_json(z0)}}}});
  const Eigen::Vector2d us[2] = {{3.0, 0.0}, {0.0, 3.0}};
  for (const auto& u : us)
    runs.push_back({{"kind", "perturbation"},
                    {"hhc", cyclo::api::parse_json(hhc3(u[0], u[1]))},
                    {"vibration", {{"z", as_json(z0 + t * u)}}}});
  const cyclo::api::json doc = {{"case", cyclo::api::json::object()}, {"harmonics", {3}}, {"runs", runs}};
  const CliRun r = run("campaign --compact --quiet", doc.dump());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto out = cyclo::api::parse_json(r.out);
  const Eigen::VectorXd expected = moore_penrose_step(t, z0);
  const auto& step = out["identification"]["single_step"]["inputs"][0];
  // Exact data: only round-off separates the two routes (inputs of order 1 deg).
  constexpr double kRoundOffDeg = 1e-9;
  EXPECT_NEAR(step["sine_deg"].get<double>(), expected[0], kRoundOffDeg);
  EXPECT_NEAR(step["cosine_deg"].get<double>(), expected[1], kRoundOffDeg);
  EXPECT_NEAR(out["identification"]["fit"]["residual_rms"].get<double>(), 0.0, 1e-15);
}

// A campaign file from model-made runs (3 deg secant perturbations, as a rig campaign would make them).
// The expected single step is computed here by another route: a central-difference sensitivity matrix
// from `cyclo performance` runs at +-0.25 deg, and its Moore-Penrose step. Errors point into the file;
// the cam needs --out.
TEST(Cli, CampaignIdentifiesFromItsRunsAndCutsTheNextCam) {
  const std::string kCase = R"({"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}}})";
  auto model_z = [&](const std::string& hhc) {
    const CliRun r = run("performance --compact", R"({"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}}, "hhc": )" + hhc + "}");
    EXPECT_EQ(r.status, 0) << r.err;
    return cyclo::api::parse_json(r.out)["vibration"]["z"];
  };
  cyclo::api::json runs = cyclo::api::json::array();
  const cyclo::api::json z_base = model_z("[]");
  runs.push_back({{"kind", "baseline"}, {"vibration", {{"z", z_base}}}});
  for (const std::string& h : {hhc3(3, 0), hhc3(0, 3)})
    runs.push_back({{"kind", "perturbation"}, {"hhc", cyclo::api::parse_json(h)}, {"vibration", {{"z", model_z(h)}}}});
  cyclo::api::json doc = {{"case", cyclo::api::parse_json(kCase)}, {"harmonics", {3}}, {"runs", runs}};

  const CliRun r = run("campaign --compact --quiet", doc.dump());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto out = cyclo::api::parse_json(r.out);
  EXPECT_EQ(out["baseline_run"], "runs/0");
  EXPECT_EQ(out["perturbation_runs"], cyclo::api::json({"runs/1", "runs/2"}));
  EXPECT_EQ(out["runs"].size(), 3u);

  // The test's own tangent: central differences of the model at +-0.25 deg per input.
  constexpr double kStepDeg = 0.25;
  const Eigen::VectorXd z0 = as_vector(z_base);
  Eigen::MatrixXd t(z0.size(), 2);
  t.col(0) = (as_vector(model_z(hhc3(kStepDeg, 0))) - as_vector(model_z(hhc3(-kStepDeg, 0)))) / (2 * kStepDeg);
  t.col(1) = (as_vector(model_z(hhc3(0, kStepDeg))) - as_vector(model_z(hhc3(0, -kStepDeg)))) / (2 * kStepDeg);
  const Eigen::VectorXd expected = moore_penrose_step(t, z0);
  const auto& step = out["identification"]["single_step"]["inputs"][0];
  // The campaign's 3 deg secant and the 0.25 deg tangent differ by the model's curvature over 3 deg:
  // within 0.02 deg on each component of an input of about 2 deg (measured: 0.006 deg sine, 0.0004 deg cosine).
  constexpr double kSecantVsTangentDeg = 0.02;
  EXPECT_NEAR(step["sine_deg"].get<double>(), expected[0], kSecantVsTangentDeg);
  EXPECT_NEAR(step["cosine_deg"].get<double>(), expected[1], kSecantVsTangentDeg);
  EXPECT_LT(out["identification"]["model"]["relative_difference"].get<double>(), 0.05);

  cyclo::api::json bad = doc;
  bad["runs"][1]["vibration"]["z"] = {1, 2};
  const CliRun e = run("campaign --quiet", bad.dump());
  EXPECT_EQ(e.status, 2);
  EXPECT_EQ(cyclo::api::parse_json(e.err)["error"]["pointer"], "/runs/1/vibration/z");

  doc["order_cam"] = true;
  const CliRun no_out = run("campaign --quiet", doc.dump());
  EXPECT_EQ(no_out.status, 2);
  EXPECT_EQ(cyclo::api::parse_json(no_out.err)["error"]["pointer"], "/order_cam");
  const std::string dir = testing::TempDir() + "cyclo_campaign_cam_" + std::to_string(getpid());
  const CliRun cut = run("campaign --compact --quiet --out " + dir, doc.dump());
  ASSERT_EQ(cut.status, 0) << cut.err;
  EXPECT_TRUE(cyclo::api::parse_json(cut.out)["cam"]["passed"].get<bool>());
  EXPECT_TRUE(std::ifstream(dir + "/cam.stl").good());
}

TEST(Cli, PerturbationCamsCutSineAndCosineAtEachAmplitude) {
  const std::string dir = testing::TempDir() + "cyclo_pcams_" + std::to_string(getpid());
  const CliRun r = run("perturbation-cams --compact --quiet --out " + dir,
                       R"({"case": {"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}}},
                           "harmonic": 3, "amplitudes_deg": [2, 4]})");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto out = cyclo::api::parse_json(r.out);
  ASSERT_EQ(out["items"].size(), 4u);
  EXPECT_EQ(out["items"][1]["component"], "cosine");
  EXPECT_DOUBLE_EQ(out["items"][1]["hhc"][0]["cosine_deg"].get<double>(), 2.0);
  for (const auto& item : out["items"]) EXPECT_TRUE(std::ifstream(dir + "/" + item["dir"].get<std::string>() + "/cam.stl").good());
  // Confirmation cams: one per amplitude at the constant phase.
  const CliRun conf = run("confirmation-cams --compact --quiet --out " + dir,
                          R"({"case": {}, "harmonic": 3, "phase_deg": 9.12, "amplitudes_deg": [1.1, 2.2]})");
  ASSERT_EQ(conf.status, 0) << conf.err;
  const auto c = cyclo::api::parse_json(conf.out);
  ASSERT_EQ(c["items"].size(), 2u);
  constexpr double kRoundTripDeg = 1e-9;
  EXPECT_NEAR(c["items"][1]["hhc"][0]["amplitude_deg"].get<double>(), 2.2, kRoundTripDeg);
  EXPECT_NEAR(c["items"][1]["hhc"][0]["phase_deg"].get<double>(), 9.12, kRoundTripDeg);
  EXPECT_TRUE(std::ifstream(dir + "/amplitude-3-2.2deg/cam.stl").good());
  const CliRun e = run("perturbation-cams --quiet --out " + dir,
                       R"({"case": {}, "harmonics": [3], "harmonic": 5, "amplitudes_deg": [2]})");
  EXPECT_EQ(e.status, 2);
  EXPECT_EQ(cyclo::api::parse_json(e.err)["error"]["pointer"], "/harmonic");
}

}  // namespace

// `cyclo simulate-campaign` prints the operation's document (the one POST /v1/campaign-simulations answers as a
// job's result); a bad setting exits 2 naming its field.
TEST(Cli, SimulateCampaignPrintsTheOperationsDocument) {
  const std::string body =
      R"({"plant": {"model": {"steps_per_revolution": 180}}, "rig": {"measurement_sd": 7e-4, "cam_error_deg": 0.1},
          "controller": {"identification": "kalman", "max_iterations": 4}, "seeds": {"count": 3}})";
  const CliRun r = run("simulate-campaign --quiet", body);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const auto printed = cyclo::api::parse_json(r.out);
  const auto expected = cyclo::api::operation("campaign_simulation").run(cyclo::api::parse_json(body), {}).document;
  EXPECT_EQ(printed, expected);
  const CliRun bad = run("simulate-campaign --quiet", R"({"controller": {"identification": "rls", "forgetting_factor": 1.5}})");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(cyclo::api::parse_json(bad.err)["error"]["pointer"], "/controller/forgetting_factor");
}

// The named example examples/simulations/thesis-inertia.json (the thesis's situation: the balance measures the
// total hub load, blade inertia included, the controller's model has the aerodynamic load only), through the CLI
// with few seeds. Checked against theory, not against its own output: (1) the start matrix error is the relative
// Frobenius norm ||T_total - T_aero|| / ||T_total|| of the two models' exact matrices at u = 0, each computed here
// by the sensitivity operation from the plant's document and the plant's document with the example's patch
// applied (RFC 7386, the JSON library's own merge patch); (2) with the patch undone and no rig error, the
// controller's model is the plant, so the start matrix is exact (error 0) and one cam reaches the target.
TEST(Cli, ThesisInertiaExampleAgainstTheTwoModelsMatrices) {
  const std::string path = std::string(CYCLO_SOURCE_DIR) + "/examples/simulations/thesis-inertia.json";
  std::ifstream file(path);
  ASSERT_TRUE(file) << path;
  cyclo::api::json example = cyclo::api::json::parse(file);
  ASSERT_EQ(example["plant"]["model"]["hub_loads"], "total");
  ASSERT_EQ(example["controller_model"]["model"]["hub_loads"], "aerodynamic");
  example["seeds"]["count"] = 2;

  const CliRun r = run("simulate-campaign --quiet", example.dump());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto out = cyclo::api::parse_json(r.out);
  const auto& totals = out["campaign"]["totals"];
  ASSERT_TRUE(totals["start_matrix_error"].is_number()) << totals.dump();
  EXPECT_EQ(out["monte_carlo"]["seeds"], 2);

  auto matrix = [](cyclo::api::json doc) {
    doc["sensitivity"] = {{"harmonics", {3}}, {"scheme", "exact"}};
    const auto s = cyclo::api::operation("sensitivity").run(doc, {}).document;
    const auto& m = s["matrix"];
    Eigen::MatrixXd t(m.size(), m[0].size());
    for (std::size_t i = 0; i < m.size(); ++i)
      for (std::size_t j = 0; j < m[i].size(); ++j) t(i, j) = m[i][j].get<double>();
    return t;
  };
  cyclo::api::json controller_doc = example["plant"];
  controller_doc.merge_patch(example["controller_model"]);
  const Eigen::MatrixXd t_total = matrix(example["plant"]);
  const Eigen::MatrixXd t_aero = matrix(controller_doc);
  const double expected = (t_total - t_aero).norm() / t_total.norm();
  // Both sides are exact derivatives of the same periodic solutions; they differ by the solver's convergence.
  constexpr double kMatrixErrorTolerance = 1e-6;
  EXPECT_NEAR(totals["start_matrix_error"].get<double>(), expected, kMatrixErrorTolerance);
  EXPECT_GT(expected, 0.1);  // the inertial load is not a small correction (README, "The model")

  cyclo::api::json back = example;
  back["controller_model"] = {{"model", {{"hub_loads", "total"}}}};
  back["rig"] = cyclo::api::json::object();
  back["seeds"]["count"] = 1;
  const CliRun b = run("simulate-campaign --quiet", back.dump());
  ASSERT_EQ(b.status, 0) << b.err;
  const auto bo = cyclo::api::parse_json(b.out);
  EXPECT_EQ(bo["campaign"]["totals"]["start_matrix_error"], 0.0);
  EXPECT_EQ(bo["campaign"]["totals"]["cams"], 1);
  EXPECT_EQ(bo["campaign"]["status"], "target_reached");
}
