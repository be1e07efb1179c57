#include "cyclo/api/chunked.h"

#include <stdexcept>
#include <string>

#include "cyclo/api/hhc.h"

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

}  // namespace

const ChunkedOperation* chunked_operation(std::string_view name) {
  static const std::vector<ChunkedOperation> list = {
      {"sweep", sweep_chunks, sweep_chunk, sweep_assemble},
  };
  for (const auto& op : list)
    if (name == op.name) return &op;
  return nullptr;
}

}  // namespace cyclo::api
