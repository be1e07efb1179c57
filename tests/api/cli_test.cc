// The cyclo binary as a user runs it: exit status, stdout, stderr.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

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

// A campaign file from model-made runs: the identified single step is the model's HHC optimum (3/Rev,
// thesis 8.4.4); errors point into the file; the cam needs --out.
TEST(Cli, CampaignIdentifiesFromItsRunsAndCutsTheNextCam) {
  const std::string kCase = R"({"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}}})";
  auto model_z = [&](const std::string& hhc) {
    const CliRun r = run("performance --compact", R"({"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}}, "hhc": )" + hhc + "}");
    EXPECT_EQ(r.status, 0) << r.err;
    return cyclo::api::parse_json(r.out)["vibration"]["z"];
  };
  cyclo::api::json runs = cyclo::api::json::array();
  runs.push_back({{"kind", "baseline"}, {"vibration", {{"z", model_z("[]")}}}});
  for (const char* h : {R"([{"harmonic": 3, "sine_deg": 3}])", R"([{"harmonic": 3, "cosine_deg": 3}])"})
    runs.push_back({{"kind", "perturbation"}, {"hhc", cyclo::api::parse_json(h)}, {"vibration", {{"z", model_z(h)}}}});
  cyclo::api::json doc = {{"case", cyclo::api::parse_json(kCase)}, {"harmonics", {3}}, {"runs", runs}};

  const CliRun r = run("campaign --compact --quiet", doc.dump());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto out = cyclo::api::parse_json(r.out);
  EXPECT_EQ(out["baseline_run"], "runs/0");
  EXPECT_EQ(out["perturbation_runs"], cyclo::api::json({"runs/1", "runs/2"}));
  EXPECT_EQ(out["runs"].size(), 3u);
  const auto& step = out["identification"]["single_step"]["inputs"][0];
  // A 3 deg secant of the model: within 0.1 deg and 1 deg of the exact optimum (2.15 deg at 9.1 deg).
  constexpr double kAmplitudeTolDeg = 0.1, kPhaseTolDeg = 1.0;
  EXPECT_NEAR(step["amplitude_deg"].get<double>(), 2.15, kAmplitudeTolDeg);
  EXPECT_NEAR(step["phase_deg"].get<double>(), 9.1, kPhaseTolDeg);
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
