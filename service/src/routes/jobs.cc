// Jobs: a job's state, progress and result; cancellation.
#include "../service_impl.h"

namespace cyclo::service {

json Service::Impl::job_doc(const JobRecord& j) const {
  json d = {{"id", j.id},
            {"kind", j.kind},
            {"state", j.state},
            {"progress", j.progress},
            {"created_at", j.created_at},
            {"updated_at", j.updated_at},
            {"links", {{"self", "/v1/jobs/" + j.id}, {"cancel", "/v1/jobs/" + j.id + "/cancel"}}}};
  if (!j.result.is_null()) d["result"] = j.result;
  // A vortex-model performance job's flow pictures: links to each frame (GET .../flow/{k}.svg) in place of the
  // SVG text the result holds.
  if (json* flow = d.contains("result") && d["result"].is_object() && d["result"].contains("flow") ? &d["result"]["flow"] : nullptr;
      flow && flow->is_object() && flow->contains("svg")) {
    json links = json::array();
    for (std::size_t k = 0; k < (*flow)["svg"].size(); ++k)
      links.push_back("/v1/jobs/" + j.id + "/flow/" + std::to_string(k) + ".svg");
    flow->erase("svg");
    (*flow)["links"] = links;
  }
  if (!j.error.is_null()) d["error"] = j.error;
  if (!j.replicas.is_null()) d["replicas"] = j.replicas;
  return d;
}

void Service::Impl::add_job_routes() {
  // -- jobs --
  add("GET", "/v1/jobs/{id}", Access::kRead, [this](const auto&, auto& res, const auto& m) {
    const std::string id = id_param(m, "job");
    auto job = jobs->get(id);
    if (!job) throw HttpError(404, "not_found", "no job " + id);
    send_json(res, 200, job_doc(*job));
  });
  const auto cancel = [this](const httplib::Request&, httplib::Response& res, const std::smatch& m) {
    const std::string id = id_param(m, "job");
    send_json(res, 202, job_doc(jobs->cancel(id)));
  };
  // One flow picture of a finished vortex-model performance job (model.vortex.flow_frames), as SVG.
  add("GET", "/v1/jobs/{id}/flow/{frame}", Access::kRead, [this](const auto&, auto& res, const auto& m) {
    const std::string id = id_param(m, "job");
    const std::string frame = m[2].str();
    auto job = jobs->get(id);
    if (!job) throw HttpError(404, "not_found", "no job " + id);
    const json* svg = job->result.is_object() && job->result.contains("flow") && job->result["flow"].contains("svg")
                          ? &job->result["flow"]["svg"] : nullptr;
    std::size_t k = 0, used = 0;
    const bool number = frame.size() > 4 && frame.size() <= 8 && frame.ends_with(".svg") &&
                        frame.find_first_not_of("0123456789") == frame.size() - 4;
    if (number) k = std::stoul(frame.substr(0, frame.size() - 4), &used);
    if (!svg || !number || k >= svg->size())
      throw HttpError(404, "not_found",
                      "no flow picture " + api::message_text(frame, 32) + " of job " + id +
                          (svg ? " (frames 0.svg to " + std::to_string(svg->size() - 1) + ".svg)"
                               : " (a finished performance job with model.vortex.flow_frames has them)"));
    res.status = 200;
    res.set_content((*svg)[k].get<std::string>(), "image/svg+xml");
  });
  add("DELETE", "/v1/jobs/{id}", Access::kWrite, cancel);
  add("POST", "/v1/jobs/{id}/cancel", Access::kWrite, cancel);
}

}  // namespace cyclo::service
