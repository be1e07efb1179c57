// A sweep split into chunks (api/chunked.h) against the same sweep run whole in one process: the
// single-process run is the oracle, and every point must agree bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>

#include "cyclo/api/chunked.h"
#include "cyclo/api/operations.h"

namespace cyclo::api {
namespace {

// 2 harmonics x 5 amplitudes x 26 phases = 260 points: 6 chunks, the last one short, the baseline points
// (amplitude 0) inside the first chunk of each harmonic.
json sweep_request() {
  return json::parse(R"({"model": {"steps_per_revolution": 72},
                         "sweep": {"harmonics": [2, 3], "amplitudes_deg": {"min": 0, "max": 3, "count": 5},
                                   "phase_count": 26}})");
}

Context context(int threads) {
  Context c;
  c.limits.sweep_threads = threads;
  return c;
}

std::vector<json> run_chunks(const ChunkedOperation& op, const json& body, const Context& c) {
  const long n = op.chunk_count(body, c.limits);
  std::vector<json> parts(n);
  for (long i = n - 1; i >= 0; --i) parts[i] = op.run_chunk(body, i, c);  // any order: here the last first
  return parts;
}

TEST(ChunkedSweep, EqualsTheWholeSweepPointForPoint) {
  const json body = sweep_request();
  const ChunkedOperation* op = chunked_operation("sweep");
  ASSERT_NE(op, nullptr);
  ASSERT_EQ(op->chunk_count(body, {}), 6);
  const Context c = context(2);
  const Answer whole = operation("sweep").run(body, c);
  const Answer chunked = op->assemble(body, run_chunks(*op, body, c), false, c);
  EXPECT_EQ(chunked.status, Status::kDone);
  EXPECT_EQ(chunked.document["status"], "completed");
  // json equality compares the doubles exactly: every J, V, reduction, grid coordinate and best point.
  EXPECT_EQ(chunked.document["harmonics"], whole.document["harmonics"]);
  EXPECT_EQ(chunked.document["baseline"], whole.document["baseline"]);
  EXPECT_EQ(chunked.document["definitions"], whole.document["definitions"]);
  EXPECT_EQ(chunked.document["statistics"]["points"], 260);
  EXPECT_EQ(chunked.document["statistics"]["points_done"], 260);
  // The work differs by the baselines each chunk solves again: one per harmonic a chunk touches.
  EXPECT_GT(chunked.document["statistics"]["model_evaluations"].get<long>(),
            whole.document["statistics"]["model_evaluations"].get<long>());
}

TEST(ChunkedSweep, ChunkResultIsAPureFunctionOfRequestAndIndex) {
  const json body = sweep_request();
  const ChunkedOperation& op = *chunked_operation("sweep");
  const json a = op.run_chunk(body, 2, context(1));
  const json b = op.run_chunk(body, 2, context(4));
  EXPECT_EQ(a, b);
  EXPECT_EQ(a["first"], 2 * kSweepChunkPoints);
  EXPECT_EQ(a["j"].size(), static_cast<std::size_t>(kSweepChunkPoints));
  EXPECT_EQ(op.run_chunk(body, 5, context(1))["j"].size(), 260u - 5 * kSweepChunkPoints);
  EXPECT_THROW(op.run_chunk(body, 6, context(1)), std::invalid_argument);
}

TEST(ChunkedSweep, AMissingOrMisplacedChunkIsRefused) {
  const json body = sweep_request();
  const ChunkedOperation& op = *chunked_operation("sweep");
  const Context c = context(1);
  std::vector<json> parts = run_chunks(op, body, c);
  std::vector<json> missing = parts;
  missing[3] = nullptr;
  EXPECT_THROW(op.assemble(body, missing, false, c), std::invalid_argument);
  std::vector<json> swapped = parts;
  std::swap(swapped[1], swapped[2]);
  EXPECT_THROW(op.assemble(body, swapped, false, c), std::invalid_argument);
  std::vector<json> doubled = parts;
  doubled.push_back(parts.back());
  EXPECT_THROW(op.assemble(body, doubled, false, c), std::invalid_argument);
}

TEST(ChunkedSweep, CancelledAssemblyHasTheFinishedChunksOnly) {
  const json body = sweep_request();
  const ChunkedOperation& op = *chunked_operation("sweep");
  const Context c = context(1);
  std::vector<json> parts = run_chunks(op, body, c);
  parts[4] = parts[5] = nullptr;  // never run
  const Answer a = op.assemble(body, parts, true, c);
  EXPECT_EQ(a.status, Status::kCancelled);
  EXPECT_EQ(a.document["status"], "cancelled");
  // Chunks 0-3 hold the flat points 0..199: harmonic 2 is 0..129, harmonic 3 is 130..259 (its amplitude-0
  // row, 130..155, among them). Flat 199 is harmonic 3's row 2, phase 17; flat 200 is the next.
  EXPECT_EQ(a.document["statistics"]["points_done"], 200);
  const json& j3 = a.document["harmonics"][1]["j"];
  EXPECT_FALSE(j3[2][17].is_null());
  EXPECT_TRUE(j3[2][18].is_null());
  EXPECT_TRUE(j3[4][25].is_null());
}

TEST(ChunkedSweep, ACancelledChunkKeepsThePointsItFinished) {
  const json body = sweep_request();
  const ChunkedOperation& op = *chunked_operation("sweep");
  Context c = context(1);
  std::atomic<bool> cancel{true};
  c.cancel = &cancel;
  const json part = op.run_chunk(body, 1, c);
  EXPECT_EQ(part["j"].size(), static_cast<std::size_t>(kSweepChunkPoints));
  EXPECT_TRUE(std::all_of(part["j"].begin(), part["j"].end(), [](const json& v) { return v.is_null(); }));
}

// A Monte Carlo campaign simulation in chunks of seeds (and the reported campaign last) answers the whole
// simulation's document, member for member.
TEST(ChunkedCampaignSimulation, EqualsTheWholeSimulation) {
  const json body = json::parse(R"({"plant": {"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}},
                                               "model": {"steps_per_revolution": 72}},
                                     "rig": {"measurement_sd": 7e-4, "cam_error_deg": 0.1}, "seeds": {"count": 60}})");
  const ChunkedOperation* op = chunked_operation("campaign_simulation");
  ASSERT_NE(op, nullptr);
  ASSERT_EQ(op->chunk_count(body, {}), 4);  // 25 + 25 + 10 seeds, then the campaign
  const Context c = context(2);
  const Answer whole = operation("campaign_simulation").run(body, c);
  const Answer chunked = op->assemble(body, run_chunks(*op, body, context(1)), false, c);
  EXPECT_EQ(chunked.document, whole.document);
  EXPECT_EQ(chunked.document["monte_carlo"]["finished"], 60);
  std::vector<json> parts = run_chunks(*op, body, c);
  parts.pop_back();
  EXPECT_THROW(op->assemble(body, parts, false, c), std::invalid_argument);
  parts.push_back(nullptr);
  parts[1] = nullptr;
  const Answer cancelled = op->assemble(body, parts, true, c);
  EXPECT_EQ(cancelled.document["status"], "cancelled");
  EXPECT_EQ(cancelled.document["monte_carlo"]["finished"], 35);
  EXPECT_FALSE(cancelled.document.contains("campaign"));
}

// A sensitivity matrix by differences, 4 columns a chunk: every entry as the whole computation's.
TEST(ChunkedSensitivity, ColumnsByDifferencesEqualTheWholeMatrix) {
  for (const char* scheme : {"forward", "central"}) {
    const json body = {{"model", {{"steps_per_revolution", 72}}},
                       {"sensitivity", {{"harmonics", {2, 3, 4}}, {"scheme", scheme}}}};
    const ChunkedOperation* op = chunked_operation("sensitivity");
    ASSERT_NE(op, nullptr);
    ASSERT_EQ(op->chunk_count(body, {}), 2);  // 6 columns: 4 + 2
    const Context c = context(1);
    const Answer whole = operation("sensitivity").run(body, c);
    const Answer chunked = op->assemble(body, run_chunks(*op, body, c), false, c);
    for (const char* member : {"matrix", "rows", "columns", "baseline", "scheme", "perturbation_deg", "units"})
      EXPECT_EQ(chunked.document[member], whole.document[member]) << scheme << " " << member;
  }
  const json exact = {{"model", {{"steps_per_revolution", 72}}}, {"sensitivity", {{"harmonics", {2, 3, 4}}, {"scheme", "exact"}}}};
  EXPECT_EQ(chunked_operation("sensitivity")->chunk_count(exact, {}), 1);
}

}  // namespace
}  // namespace cyclo::api
