// Model operations (performance, sensitivity, optimisations, sweeps) and the experimental loop's stateless
// steps (reductions, identifications): each decodes, runs and encodes in api/; the route takes a compute slot
// and a budget, or queues a job.
#include "cyclo/api/hhc.h"
#include "cyclo/api/operations.h"
#include "../service_impl.h"

#include <cstdio>

namespace cyclo::service {

/// A model operation: read the body, take a compute slot, run the api function under the request's
/// budget, count its model evaluations, answer 200 with its document. With a job kind, a request that
/// says Prefer: respond-async is validated and queued as a job instead (202).
void Service::Impl::add_model_operation(const std::string& path, ModelOperation mo) {
  add("POST", path, Access::kWrite, [this, mo](const auto& req, auto& res, const auto&) {
    const api::Operation& op = *mo.op;
    const json body = body_of(req);
    if (mo.job && prefers_async(req)) {
      if (op.validate) op.validate(body, config.limits);
      const JobRecord job = jobs->submit(op.name, body, job_work(op));
      res.set_header("Location", "/v1/jobs/" + job.id);
      res.set_header("Preference-Applied", "respond-async");
      send_json(res, 202, job_doc(job));
      return;
    }
    if (mo.sync_check) mo.sync_check(body);
    auto ticket = compute_slot();
    api::Answer a = budgeted(mo.job ? async_advice() : smaller_advice(),
                             [&](const api::Limits& limits) { return op.run(body, {.limits = limits}); });
    metrics.count_evaluations(op.name, a.model_evaluations);
    send_json(res, 200, a.document);
  });
}

void Service::Impl::add_model_routes() {
  // A vortex-model request whose estimated work (api::estimated_evaluation_cpu_s x the evaluations it takes)
  // passes the synchronous deadline is refused before any work, pointing at the job path; other models cost
  // milliseconds an evaluation and stay bounded by the request's budget alone.
  const auto vortex_check = [this](const rotor::PerformanceCase& c, long evaluations) {
    const double each = api::estimated_evaluation_cpu_s(c);
    const double total = each * static_cast<double>(evaluations);
    if (!(total > static_cast<double>(config.request_deadline_s))) return;
    char text[400];
    std::snprintf(text, sizeof text,
                  "/model/aerodynamics: the vortex model's march takes about %.3g s of CPU an evaluation (%d steps x "
                  "%d revolutions at most) and this request %ld evaluation%s, about %.3g s: more than the %d s a "
                  "synchronous request may compute (--request-deadline-s); ",
                  each, c.model.vortex.steps_per_revolution, c.model.vortex.max_revolutions, evaluations,
                  evaluations == 1 ? "" : "s", total, config.request_deadline_s);
    throw HttpError(422, "too_much_work", text + async_advice(), "/model/aerodynamics");
  };
  const api::Limits& limits = config.limits;
  // -- model operations (synchronous; as a job with Prefer: respond-async) --
  add_model_operation("/v1/performance",
                      {.op = &api::operation("performance"), .job = true, .sync_check = [vortex_check, &limits](const json& body) {
                         vortex_check(api::decode_performance_request(body, limits).rotor_case, 1);
                       }});
  // -- measured data (the experimental loop's stateless steps; a reduction runs no model) --
  add("POST", "/v1/reductions", Access::kWrite, [this](const auto& req, auto& res, const auto&) {
    const json body = body_of(req);
    auto ticket = compute_slot();
    send_json(res, 200, api::operation("reduction").run(body, {.limits = config.limits, .calibrations = calibration_lookup()}).document);
  });
  add_model_operation("/v1/identifications", {.op = &api::operation("identification")});
  // The aerofoil on its own (issue 14 item 7): the chosen aerodynamics driven by a time series.
  add_model_operation("/v1/aerofoil-responses", {.op = &api::operation("aerofoil_response")});
  add_model_operation("/v1/sensitivity",
                      {.op = &api::operation("sensitivity"), .job = true, .sync_check = [vortex_check, &limits](const json& body) {
                         const api::SensitivityRequest r = api::decode_sensitivity_request(body, limits);
                         vortex_check(r.performance.rotor_case, api::expected_evaluations(r));
                       }});
  // A synchronous optimisation may not ask for more evaluations than its budget allows: refused at once,
  // before any work, pointing at the member to lower (or at the job path).
  const auto sync_check = [this, &limits, vortex_check](const json& body) {
    const api::OptimisationRequest request = api::decode_optimisation_request(body, limits);
    const hhc::OptimisationOptions& op = request.options;
    vortex_check(request.performance.rotor_case, api::expected_evaluations(request));
    const long budget = config.request_max_evaluations;
    const bool nlopt = op.method == hhc::Method::kNlopt, ipopt = op.method == hhc::Method::kIpopt;
    if ((nlopt && op.max_evaluations > budget) || (ipopt && op.max_iterations > budget)) {
      const char* member = nlopt ? "max_evaluations" : "max_iterations";
      const long asked = nlopt ? op.max_evaluations : op.max_iterations;
      throw HttpError(422, "too_much_work",
                      std::string("/optimisation/") + member + ": " + std::to_string(asked) +
                          (nlopt ? " evaluations are" : " iterations (each evaluates the model at least once) are") +
                          " more than the " + std::to_string(budget) +
                          " model evaluations a synchronous request may run (--request-max-evaluations); ask for at most " +
                          std::to_string(budget) + ", or " + async_advice(),
                      std::string("/optimisation/") + member);
    }
  };
  add_model_operation("/v1/optimisations", {.op = &api::operation("optimisation"), .job = true, .sync_check = sync_check});
  // A sweep is validated now (422 at once for a bad request), then run as a job within the job deadline;
  // a cancel returns the points finished so far.
  // The sweep handles its cancel flag itself (it answers the points done), so its budget has only a deadline.
  add("POST", "/v1/sweeps", Access::kWrite, [this, &limits](const auto& req, auto& res, const auto&) {
    const json body = body_of(req);
    const api::Operation& sweep = api::operation("sweep");
    sweep.validate(body, limits);
    const JobRecord job = jobs->submit("sweep", body, [this, &sweep](const json& request, const auto& progress,
                                                                    const std::atomic<bool>* cancel) {
      hhc::Budget budget;
      budget.deadline = Clock::now() + std::chrono::seconds(config.job_deadline_s);
      api::Context context{.limits = config.limits, .calibrations = {}, .progress = progress, .cancel = cancel};
      context.limits.budget = &budget;
      try {
        api::Answer a = sweep.run(request, context);
        metrics.count_evaluations("sweep", a.model_evaluations);
        return a.document;
      } catch (const hhc::Interrupted& e) {
        throw HttpError(422, "too_much_work",
                        "the sweep stopped at its deadline of " + std::to_string(config.job_deadline_s) +
                            " s (--job-deadline-s) after " + std::to_string(e.evaluations) +
                            " model evaluations; sweep fewer points (harmonics x count x phase_count)");
      }
    });
    res.set_header("Location", "/v1/jobs/" + job.id);
    send_json(res, 202, job_doc(job));
  });
  // A simulated campaign is always a job (many campaigns of many model evaluations): validated now, run within
  // the job deadline; a cancel stops it at the next run and the job ends cancelled.
  add("POST", "/v1/campaign-simulations", Access::kWrite, [this, &limits](const auto& req, auto& res, const auto&) {
    const json body = body_of(req);
    const api::Operation& op = api::operation("campaign_simulation");
    op.validate(body, limits);
    const JobRecord job = jobs->submit(op.name, body, job_work(op));
    res.set_header("Location", "/v1/jobs/" + job.id);
    send_json(res, 202, job_doc(job));
  });
}

}  // namespace cyclo::service
