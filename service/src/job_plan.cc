// How the queue the replicas share (pg_queue.h) splits, runs and assembles a job of each kind: the operations
// api/chunked.h splits (sweeps, campaign simulations) in chunks, every other job kind as one chunk holding its
// whole answer.
#include "cyclo/api/chunked.h"
#include "service_impl.h"

namespace cyclo::service {

ChunkPlan Service::Impl::chunk_plan() {
  ChunkPlan plan;
  plan.chunks = [this](const std::string& kind, const json& request) -> long {
    if (const api::ChunkedOperation* op = api::chunked_operation(kind)) return op->chunk_count(request, config.limits);
    return 1;
  };
  plan.run = [this](const std::string& kind, const json& request, long index,
                    const std::function<void(double)>& progress, const std::atomic<bool>* cancel) -> json {
    hhc::Budget budget;  // each chunk within the job deadline (a whole job: as in process)
    budget.deadline = Clock::now() + std::chrono::seconds(config.job_deadline_s);
    budget.cancelled = [cancel] { return cancel && cancel->load(); };
    api::Context context{.limits = config.limits, .calibrations = {}, .progress = progress, .cancel = cancel};
    context.limits.budget = &budget;
    context.limits.sweep_threads = 1;  // a chunk is one worker's; the replica runs --sweep-threads workers
    try {
      if (const api::ChunkedOperation* op = api::chunked_operation(kind)) {
        json part = op->run_chunk(request, index, context);
        if (part.contains("work")) metrics.count_evaluations(kind, part["work"].value("solves", 0L));
        return part;
      }
      api::Answer a = api::operation(kind).run(request, context);
      metrics.count_evaluations(kind, a.model_evaluations);
      return a.document;
    } catch (const hhc::Interrupted& e) {
      if (e.reason == hhc::Interrupted::Reason::kCancelled) throw;
      throw HttpError(422, "too_much_work",
                      "a chunk of the job stopped at its deadline of " + std::to_string(config.job_deadline_s) +
                          " s (--job-deadline-s) after " + std::to_string(e.evaluations) + " model evaluations; " +
                          smaller_advice());
    }
  };
  plan.points = [](const std::string& kind, const json& part) -> long {
    if (kind == "sweep" && part.contains("j")) return static_cast<long>(part["j"].size());
    if (kind == "campaign_simulation" && part.contains("seeds")) return static_cast<long>(part["seeds"].size());
    return 0;
  };
  plan.assemble = [this](const std::string& kind, const json& request, const std::vector<json>& parts,
                         bool cancelled) -> json {
    if (const api::ChunkedOperation* op = api::chunked_operation(kind)) {
      api::Context context{.limits = config.limits};
      return op->assemble(request, parts, cancelled, context).document;
    }
    return parts.empty() ? json(nullptr) : parts[0];
  };
  return plan;
}

}  // namespace cyclo::service
