#include "cyclo/api/chunked.h"

#include <chrono>
#include <stdexcept>
#include <string>

#include "cyclo/api/hhc.h"
#include "cyclo/api/simulation.h"

namespace cyclo::api {
namespace {

json work_doc(const hhc::Counters& c) {
  return {{"solves", c.solves}, {"derivative_passes", c.derivative_passes}, {"revolutions", c.revolutions}};
}

hhc::Counters work_of(const json& w) {
  hhc::Counters c;
  c.solves = w.at("solves").get<long>();
  c.derivative_passes = w.at("derivative_passes").get<long>();
  c.revolutions = w.at("revolutions").get<long>();
  return c;
}

long sweep_chunks(const json& body, const Limits& limits) {
  const long points = decode_sweep_request(body, limits).options.point_count();
  return std::max(1L, (points + kSweepChunkPoints - 1) / kSweepChunkPoints);
}

json sweep_chunk(const json& body, long index, const Context& context) {
  const SweepRequest req = decode_sweep_request(body, context.limits);
  hhc::SweepOptions options = req.options;
  options.budget = context.limits.budget;
  const long total = options.point_count();
  const long first = index * kSweepChunkPoints;
  if (index < 0 || first >= std::max(total, 1L))
    throw std::invalid_argument("sweep chunk " + std::to_string(index) + " is past the grid's end");
  const rotor::RotorModel model(req.performance.rotor_case);
  const hhc::SweepChunk c =
      hhc::run_sweep_chunk(model, options, first, std::min(kSweepChunkPoints, total - first), context.cancel);
  json j = json::array(), converged = json::array();
  for (std::size_t k = 0; k < c.j.size(); ++k) {
    j.push_back(c.done[k] ? json(c.j[k]) : json(nullptr));
    converged.push_back(c.done[k] && c.converged[k]);
  }
  return {{"first", c.first}, {"j", j}, {"converged", converged}, {"work", work_doc(c.work)}};
}

Answer sweep_assemble(const json& body, const std::vector<json>& chunks, bool cancelled, const Context& context) {
  const SweepRequest req = decode_sweep_request(body, context.limits);
  hhc::SweepOptions options = req.options;
  options.budget = context.limits.budget;
  const long total = options.point_count();
  const long expected = std::max(1L, (total + kSweepChunkPoints - 1) / kSweepChunkPoints);
  if (static_cast<long>(chunks.size()) != expected)
    throw std::invalid_argument("a sweep of " + std::to_string(total) + " points has " + std::to_string(expected) +
                                " chunks, not " + std::to_string(chunks.size()));
  std::vector<hhc::SweepChunk> parts;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    const json& d = chunks[i];
    if (d.is_null()) {
      if (!cancelled) throw std::invalid_argument("sweep chunk " + std::to_string(i) + " has no result");
      continue;
    }
    hhc::SweepChunk c;
    c.first = d.at("first").get<long>();
    if (c.first != static_cast<long>(i) * kSweepChunkPoints)
      throw std::invalid_argument("sweep chunk " + std::to_string(i) + " starts at point " + std::to_string(c.first));
    const json& j = d.at("j");
    const json& conv = d.at("converged");
    if (conv.size() != j.size()) throw std::invalid_argument("sweep chunk " + std::to_string(i) + " is malformed");
    for (std::size_t k = 0; k < j.size(); ++k) {
      c.done.push_back(!j[k].is_null());
      c.j.push_back(j[k].is_null() ? 0.0 : j[k].get<double>());
      c.converged.push_back(conv[k].get<bool>());
    }
    c.work = work_of(d.at("work"));
    parts.push_back(std::move(c));
  }
  const rotor::RotorModel model(req.performance.rotor_case);
  const hhc::SweepSummary s = hhc::assemble_sweep(model, options, parts, cancelled);
  json document = encode_sweep_result(req, model, s, context.limits);
  Answer a;
  a.model_evaluations = document["statistics"].value("model_evaluations", 1LL);
  a.status = s.cancelled ? Status::kCancelled : Status::kDone;
  a.document = std::move(document);
  return a;
}

// ---- sensitivity matrices by differences: kSensitivityChunkColumns columns a chunk ----

// The vortex model's matrices run whole on one replica: each chunk would march the baseline again (~10 s),
// and the whole matrix is what its cache (SensitivityCache) keeps.
bool by_columns(const SensitivityRequest& req) {
  return req.options.scheme != hhc::Scheme::kExact && req.performance.rotor_case.model.aerodynamics != "vortex";
}

long sensitivity_chunks(const json& body, const Limits& limits) {
  const SensitivityRequest req = decode_sensitivity_request(body, limits);
  if (!by_columns(req)) return 1;
  const long k = 2 * static_cast<long>(req.options.harmonics.size());
  return (k + kSensitivityChunkColumns - 1) / kSensitivityChunkColumns;
}

json sensitivity_chunk(const json& body, long index, const Context& context) {
  const SensitivityRequest req = decode_sensitivity_request(body, context.limits);
  if (!by_columns(req)) return run_sensitivity(body, context.limits);  // exact: one pass, one chunk
  const rotor::RotorModel model(req.performance.rotor_case);
  const hhc::RotorResponse response(model, req.options.harmonics,
                                    {.warm_start = true, .pitch_extrema = false, .budget = context.limits.budget});
  const int k = response.input_count();
  const long first = index * kSensitivityChunkColumns;
  if (index < 0 || first >= k) throw std::invalid_argument("sensitivity chunk " + std::to_string(index) + " is past the last column");
  const int count = static_cast<int>(std::min<long>(kSensitivityChunkColumns, k - first));
  const hhc::Evaluation at_u0 = response.Evaluate(Eigen::VectorXd::Zero(k), nullptr);
  const Eigen::MatrixXd cols =
      hhc::sensitivity_columns(response, at_u0, req.options.scheme, req.options.perturbation_rad, static_cast<int>(first), count);
  json columns = json::array();
  for (Eigen::Index j = 0; j < cols.cols(); ++j)
    columns.push_back(std::vector<double>(cols.col(j).data(), cols.col(j).data() + cols.rows()));
  return {{"first", first}, {"columns", columns}, {"work", work_doc(response.counters())}};
}

Answer sensitivity_assemble(const json& body, const std::vector<json>& chunks, bool cancelled, const Context& context) {
  const SensitivityRequest req = decode_sensitivity_request(body, context.limits);
  Answer a;
  if (!by_columns(req)) {
    if (chunks.size() != 1 || chunks[0].is_null()) {
      if (cancelled) return a;  // nothing to show
      throw std::invalid_argument("a sensitivity matrix by its exact derivatives is one chunk");
    }
    a.document = chunks[0];
  } else {
    const auto t0 = std::chrono::steady_clock::now();
    const long expected = sensitivity_chunks(body, context.limits);
    if (static_cast<long>(chunks.size()) != expected)
      throw std::invalid_argument("this sensitivity matrix has " + std::to_string(expected) + " chunks, not " +
                                  std::to_string(chunks.size()));
    const rotor::RotorModel model(req.performance.rotor_case);
    const hhc::RotorResponse response(model, req.options.harmonics,
                                      {.warm_start = true, .pitch_extrema = false, .budget = context.limits.budget});
    const int k = response.input_count(), m = response.output_count();
    hhc::SensitivitySummary s;
    s.scheme = req.options.scheme;
    s.baseline = response.Evaluate(Eigen::VectorXd::Zero(k), nullptr);
    s.matrix = Eigen::MatrixXd::Zero(m, k);
    s.rows = response.output_labels();
    s.columns = hhc::input_labels(req.options.harmonics);
    for (std::size_t i = 0; i < chunks.size(); ++i) {
      const json& d = chunks[i];
      if (d.is_null()) {
        // A matrix with columns missing is no answer: a cancelled one has no result.
        if (cancelled) return Answer{};
        throw std::invalid_argument("sensitivity chunk " + std::to_string(i) + " has no result");
      }
      const long first = d.at("first").get<long>();
      if (first != static_cast<long>(i) * kSensitivityChunkColumns)
        throw std::invalid_argument("sensitivity chunk " + std::to_string(i) + " starts at column " + std::to_string(first));
      const json& cols = d.at("columns");
      for (std::size_t j = 0; j < cols.size(); ++j) {
        if (static_cast<long>(cols[j].size()) != m || first + static_cast<long>(j) >= k)
          throw std::invalid_argument("sensitivity chunk " + std::to_string(i) + " is malformed");
        for (int r = 0; r < m; ++r) s.matrix(r, first + static_cast<long>(j)) = cols[j][r].get<double>();
      }
      const hhc::Counters w = work_of(d.at("work"));
      s.work.solves += w.solves, s.work.derivative_passes += w.derivative_passes, s.work.revolutions += w.revolutions;
    }
    const hhc::Counters w = response.counters();
    s.work.solves += w.solves, s.work.derivative_passes += w.derivative_passes, s.work.revolutions += w.revolutions;
    s.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    a.document = encode_sensitivity_result(req, model, s, context.limits);
  }
  a.model_evaluations = a.document["statistics"].value("model_evaluations", 1LL);
  return a;
}

}  // namespace

const ChunkedOperation* chunked_operation(std::string_view name) {
  static const std::vector<ChunkedOperation> list = {
      {"sweep", sweep_chunks, sweep_chunk, sweep_assemble},
      {"sensitivity", sensitivity_chunks, sensitivity_chunk, sensitivity_assemble},
      {"campaign_simulation", simulation_chunk_count,
       [](const json& b, long i, const Context& c) { return run_simulation_chunk(b, i, c.limits, c.progress, c.cancel); },
       [](const json& b, const std::vector<json>& parts, bool cancelled, const Context& c) {
         Answer a;
         a.document = assemble_simulation(b, parts, cancelled, c.limits);
         a.model_evaluations = a.document["statistics"].value("model_evaluations", 1LL);
         a.status = a.document["status"] == "cancelled" ? Status::kCancelled : Status::kDone;
         return a;
       }},
  };
  for (const auto& op : list)
    if (name == op.name) return &op;
  return nullptr;
}

}  // namespace cyclo::api
