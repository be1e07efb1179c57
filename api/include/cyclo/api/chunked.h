// Operations split into chunks any process can run on its own (a queue's workers, on several replicas).
// A chunk's result is a pure function of (request, chunk index); the answer is a pure function of the
// chunk results in index order. So a chunked sweep reports the same points, bit for bit, as one run
// in one process (statistics aside: each chunk solves its harmonics' baselines again).
//
//   const api::ChunkedOperation* op = api::chunked_operation("sweep");     // nullptr: not split
//   const long n = op->chunk_count(body, limits);
//   std::vector<json> parts(n);
//   for (long i = 0; i < n; ++i) parts[i] = op->run_chunk(body, i, context);   // on any worker, any order
//   const api::Answer a = op->assemble(body, parts, false, context);           // once, in index order
//
// Sweeps: chunks of kSweepChunkPoints grid points in the flat order of hhc::sweep_grid (harmonics in order,
// amplitude-major within each). A chunk result is {"first", "j": [J or null], "converged": [bool], "work"}.
// Sensitivity matrices by differences: {"first", "columns": [[dz/du per radian] ...], "work"}.
// Campaign simulations: the Monte Carlo seeds in chunks of kSimulationChunkSeeds, then the reported campaign
// (api/simulation.h).
#pragma once

#include <string_view>
#include <vector>

#include "cyclo/api/operations.h"

namespace cyclo::api {

constexpr long kSweepChunkPoints = 50;
/// A sensitivity matrix by differences (forward, central): its columns, 4 to a chunk (2 harmonics' sine and
/// cosine). By its exact derivatives it is one pass: one chunk.
constexpr long kSensitivityChunkColumns = 4;

struct ChunkedOperation {
  const char* name = "";
  /// The chunks a valid request splits into (>= 1).
  std::function<long(const json& body, const Limits& limits)> chunk_count;
  /// One chunk's result. context.cancel stops it at its next point: the result then holds the points done.
  /// Throws the operation's errors (FieldError, hhc::Interrupted from the budget).
  std::function<json(const json& body, long index, const Context& context)> run_chunk;
  /// The answer from the chunk results in index order; null for a chunk never run (allowed only when
  /// `cancelled`: the answer then says cancelled with the points finished). Throws std::invalid_argument
  /// when the chunks do not fit the request (a point missing, or in two chunks).
  std::function<Answer(const json& body, const std::vector<json>& chunks, bool cancelled, const Context& context)>
      assemble;
};

/// The chunked form of the named operation; nullptr when it runs whole (as one chunk).
const ChunkedOperation* chunked_operation(std::string_view name);

}  // namespace cyclo::api
