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
  add("DELETE", "/v1/jobs/{id}", Access::kWrite, cancel);
  add("POST", "/v1/jobs/{id}/cancel", Access::kWrite, cancel);
}

}  // namespace cyclo::service
