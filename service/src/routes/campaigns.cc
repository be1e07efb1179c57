// Stored campaigns (the experimental loop, thesis 8.4.4): campaigns, their runs, identification and the
// campaign's cam sets. The workflow is api/campaign.h's; these routes read and write the store. One handler
// per route (CampaignRoutes below); add_campaign_routes only lists them.
#include "cyclo/api/cam.h"
#include "cyclo/api/campaign.h"
#include "cyclo/api/campaign_controller.h"
#include "../service_impl.h"

#include <cmath>
#include <cstdio>

namespace cyclo::service {

namespace {

using api::FieldError;
namespace code = api::code;
using Request = httplib::Request;
using Response = httplib::Response;

// The label of a campaign cam ordered without one: what the cam is, e.g. "perturbation 3/Rev sine 2 deg",
// "confirmation 3/Rev 2.2 deg at 9.12 deg" or "single step 3/Rev 2.15 deg at 9.1 deg, 4/Rev ...", then
// "(campaign ID)". ASCII, well under the 120-character limit of a label (at most 8 harmonics of the case).
std::string default_campaign_cam_label(const std::string& kind, const json& detail, const std::string& campaign_id) {
  const auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", std::abs(v) < 5e-4 ? 0.0 : v);
    return std::string(buf);
  };
  std::string out = kind == "single_step" ? "single step" : kind;
  if (detail.contains("component") && !detail.at("component").get<std::string>().empty()) {
    const json& h = detail.at("hhc").at(0);
    out += " " + std::to_string(h.at("harmonic").get<int>()) + "/Rev " + detail.at("component").get<std::string>() + " " +
           num(detail.at("amplitude_deg").get<double>()) + " deg";
  } else {
    const json& hhc = detail.at("hhc");
    std::size_t shown = 0;
    for (const auto& h : hhc) {
      if (shown == 3) { out += ", ..."; break; }
      out += std::string(shown ? ", " : " ") + std::to_string(h.at("harmonic").get<int>()) + "/Rev " +
             num(h.at("amplitude_deg").get<double>()) + " deg at " + num(h.at("phase_deg").get<double>()) + " deg";
      ++shown;
    }
    if (hhc.empty()) out += " without HHC inputs";
  }
  return out + " (campaign " + campaign_id + ")";
}

// `Server` is Service::Impl (a template parameter: the type is private to Service).
template <class Server>
class CampaignRoutes {
 public:
  explicit CampaignRoutes(Server& s) : s_(s), limits_(s.config.limits) {}

  // POST /v1/campaigns
  void create(const Request& req, Response& res) {
    const api::CampaignRequest c = api::decode_campaign_request(
        body_of(req), limits_, [this](const std::string& name) { return s_.store.calibration(name).has_value(); });
    CampaignRecord rec{new_ulid(), now_rfc3339(), c.name, c.case_request, c.harmonics, 0, c.calibration};
    s_.store.put_campaign(rec);
    res.set_header("Location", "/v1/campaigns/" + rec.id);
    send_json(res, 201, campaign_doc(rec));
  }

  // GET /v1/campaigns
  void list(const Request& req, Response& res) {
    send_page(req, res, "/v1/campaigns", "campaign", [this](int n, const auto& c) { return s_.store.list_campaigns(n, c); },
              campaign_doc);
  }

  // GET /v1/campaigns/{id}
  void show(Response& res, const std::smatch& m) {
    const CampaignRecord c = find_campaign(m);
    json out = campaign_doc(c);
    json runs = json::array();
    std::vector<std::string> run_ids;
    for (const auto& r : s_.store.runs(c.id)) {
      runs.push_back(run_doc(r, model_at(c, r)));
      run_ids.push_back(r.id);
    }
    out["runs"] = runs;
    // The mass moment its last identification fitted, as stored (no model run here), or stale when the runs
    // changed since.
    out["mass_moment"] = api::mass_moment_now(c.mass_moment, run_ids);
    // The cams ordered from the campaign, in order, with what each was for.
    json cams = json::array();
    for (const auto& k : s_.store.campaign_cams(c.id)) {
      json e = {{"position", k.position}, {"kind", k.kind}, {"cam_id", k.cam_id}, {"created_at", k.created_at},
                {"stored", k.stored}};
      for (const char* f : {"component", "amplitude_deg", "phase_deg", "hhc"})
        if (k.detail.contains(f)) e[f] = k.detail[f];
      if (k.stored) e["links"] = Server::cam_doc({k.cam_id, k.created_at, json::object(), k.has_threemf}).at("links");
      cams.push_back(e);
    }
    out["cams"] = cams;
    send_json(res, 200, out);
  }

  // POST /v1/campaigns/{id}/runs
  void post_run(const Request& req, Response& res, const std::smatch& m) {
    const CampaignRecord c = find_campaign(m);
    const json body = body_of(req);
    api::CampaignRun run = [&] {
      auto ticket = s_.compute_slot();
      return s_.budgeted(s_.smaller_advice(), [&](const api::Limits& limits) {
        return api::read_campaign_run(c.request, body, limits, s_.calibration_lookup(),
                                      c.calibration ? json(*c.calibration) : json(nullptr));
      });
    }();
    s_.metrics.count_evaluations("performance");
    if (run.cam_id && (!is_ulid(*run.cam_id) || !s_.store.cam(*run.cam_id)))
      throw FieldError(code::kInvalidValue, "/cam_id", "the id of a stored cam", api::brief(json(*run.cam_id)));
    RunRecord rec{new_ulid(), c.id, now_rfc3339(), api::to_string(run.kind), run.hhc, run.cam_id, run.vibration, run.reduction,
                  !run.reduction.is_null(), run.model};
    s_.store.put_run(rec);
    res.set_header("Location", "/v1/campaigns/" + c.id + "/runs/" + rec.id);
    json out = run_doc(rec, run.model);
    out["warnings"] = run.warnings;
    send_json(res, 201, out);
  }

  // DELETE /v1/campaigns/{id}/runs/{run_id}: a run posted by mistake (the wrong kind, a second baseline) is
  // removed; identification then uses the rest.
  void delete_run(Response& res, const std::smatch& m) {
    const CampaignRecord c = find_campaign(m);
    const std::string run_id = run_id_param(m);
    if (!s_.store.delete_run(c.id, run_id)) throw HttpError(404, "not_found", "no run " + run_id + " in campaign " + c.id);
    s_.log_line({{"time", now_rfc3339()}, {"level", "info"}, {"message", "run deleted"}, {"campaign", c.id}, {"run", run_id}});
    res.status = 204;
  }

  // GET /v1/campaigns/{id}/runs/{run_id}
  void show_run(Response& res, const std::smatch& m) {
    const CampaignRecord c = find_campaign(m);
    const std::string run_id = run_id_param(m);
    for (const auto& r : s_.store.runs(c.id, true)) {
      if (r.id != run_id) continue;
      json out = run_doc(r, model_at(c, r));
      out["reduction"] = r.reduction;
      send_json(res, 200, out);
      return;
    }
    throw HttpError(404, "not_found", "no run " + run_id + " in campaign " + c.id);
  }

  // PUT /v1/campaigns/{id}/controller: the closed-loop identification its identification step runs
  // (api/campaign_controller.h), checked against the campaign's case and harmonics.
  void put_controller(const Request& req, Response& res, const std::smatch& m) {
    CampaignRecord c = find_campaign(m);
    const json body = body_of(req);
    (void)api::decode_campaign_controller(body, c.request, c.harmonics, limits_);
    if (!s_.store.set_campaign_controller(c.id, body)) throw HttpError(404, "not_found", "no campaign " + c.id);
    c.controller = body;
    send_json(res, 200, campaign_doc(c));
  }

  // DELETE /v1/campaigns/{id}/controller: back to the batch default.
  void delete_controller(Response& res, const std::smatch& m) {
    const CampaignRecord c = find_campaign(m);
    if (!s_.store.set_campaign_controller(c.id, nullptr)) throw HttpError(404, "not_found", "no campaign " + c.id);
    res.status = 204;
  }

  // POST /v1/campaigns/{id}/identification
  void identify(const Request& req, Response& res, const std::smatch& m) {
    const CampaignRecord c = find_campaign(m);
    json body = req.body.empty() ? json::object() : body_of(req);
    // The single-step cam's label and notes, as for a cam set (only with "order_cam": true).
    const api::CamLabel label = api::take_cam_label(body);
    const api::IdentificationParams params = api::decode_identification_params(body);
    if ((label.label || label.notes) && !params.order_cam)
      throw FieldError(code::kConflict, label.label ? "/label" : "/notes", "a label and notes only with \"order_cam\": true",
                       "order_cam false");
    std::vector<api::CampaignRunRef> runs;
    for (const auto& r : s_.store.runs(c.id)) runs.push_back({r.id, *api::run_kind(r.kind), r.hhc, r.vibration.at("z")});
    // The workflow is the api's (the CLI's campaign runs the same); cams are ordered into the store.
    // The identification holds a compute slot; the cam, ordered after it, takes its own.
    std::optional<Admission::Ticket> ticket;
    ticket.emplace(s_.compute_slot());
    const auto cut = [&](const json& cam_request) {
      ticket.reset();
      const json detail = {{"hhc", api::decode_case_hhc(cam_request, s_.config.limits)}};
      return Server::cam_doc(order_cams(c.id, {cam_request}, "single_step", {detail}, label).front());
    };
    json out = {{"campaign_id", c.id}};
    out.update(s_.budgeted(s_.smaller_advice(), [&](const api::Limits& limits) {
      if (!c.controller.is_null())
        return api::run_campaign_controller(c.request, c.harmonics, c.controller, runs, params, limits, cut);
      return api::run_campaign_identification(c.request, c.harmonics, runs, params, limits, cut);
    }));
    ticket.reset();
    s_.metrics.count_evaluations("identification");
    // The mass moment is part of the campaign's state from now on: kept with the runs it used (GET shows it
    // without running the model, and marks it stale once the runs change).
    if (out.contains("mass_moment") && out.at("mass_moment").is_object())
      s_.store.set_campaign_mass_moment(c.id, api::mass_moment_record(out.at("mass_moment"), runs, now_rfc3339()));
    send_json(res, 200, out);
  }

  // POST /v1/campaigns/{id}/perturbation-cams and /confirmation-cams: a set of cams (perturbations, or
  // confirmations around the optimum), all generated and checked, then stored in one transaction; items in
  // the set's order.
  using SetReader = std::vector<api::CamSetItem> (*)(const json&, const json&, const json&, const api::Limits&);
  void post_cam_set(const Request& req, Response& res, const std::smatch& m, SetReader read, bool components) {
    const CampaignRecord c = find_campaign(m);
    json body = body_of(req);
    const api::CamLabel label = api::take_cam_label(body);  // every cam of the set gets it (else its own default)
    const auto set = read(c.request, c.harmonics, body, limits_);
    std::vector<json> requests, details;
    for (const auto& p : set) {
      requests.push_back(p.cam_request);
      json d = {{"hhc", p.hhc}, {"amplitude_deg", p.amplitude_deg}};
      if (components) d["component"] = p.component;
      else d["phase_deg"] = body.at("phase_deg");
      details.push_back(d);
    }
    const auto ordered = order_cams(c.id, requests, components ? "perturbation" : "confirmation", details, label);
    json items = json::array();
    for (std::size_t i = 0; i < ordered.size(); ++i) {
      json item = json::object();
      if (components) item["component"] = set[i].component;
      item["amplitude_deg"] = set[i].amplitude_deg;
      item["hhc"] = set[i].hhc;
      item["cam"] = Server::cam_doc(ordered[i]);
      items.push_back(item);
    }
    json out = {{"campaign_id", c.id}, {"harmonic", body.at("harmonic")}};
    if (!components) out["phase_deg"] = body.at("phase_deg");
    out["items"] = items;
    send_json(res, 201, out);
  }

 private:
  static json campaign_doc(const CampaignRecord& c) {
    const std::string base = "/v1/campaigns/" + c.id;
    return json{{"id", c.id},
                {"created_at", c.created_at},
                {"name", c.name},
                {"case", c.request},
                {"harmonics", c.harmonics},
                {"calibration", c.calibration ? json(*c.calibration) : json(nullptr)},
                {"controller", c.controller},
                {"run_count", c.run_count},
                {"links",
                 {{"self", base},
                  {"runs", base + "/runs"},
                  {"identification", base + "/identification"},
                  {"controller", base + "/controller"},
                  {"perturbation_cams", base + "/perturbation-cams"},
                  {"confirmation_cams", base + "/confirmation-cams"}}}};
  }

  static json run_doc(const RunRecord& r, const json& model) {
    return json{{"id", r.id},
                {"created_at", r.created_at},
                {"kind", r.kind},
                {"hhc", r.hhc},
                {"cam_id", r.cam_id ? json(*r.cam_id) : json(nullptr)},
                {"reduced", r.reduced},
                {"measured", r.vibration},
                {"model", model}};
  }

  // The model's vibration at a run's inputs (the campaign's case plus the run's hhc), as stored with the
  // run when it was posted. Reads never run the model: a run stored before schema 4 has its prediction
  // computed at start (backfill_run_models); should that have failed, it is computed here once and stored.
  json model_at(const CampaignRecord& c, const RunRecord& r) {
    if (!r.model.is_null()) return r.model;
    auto ticket = s_.compute_slot();
    json out = s_.budgeted(s_.smaller_advice(),
                           [&](const api::Limits& limits) { return api::campaign_model(c.request, r.hhc, limits); });
    s_.metrics.count_evaluations("performance");
    s_.store.set_run_model(r.id, out);
    return out;
  }

  CampaignRecord find_campaign(const std::smatch& m) {
    const std::string id = id_param(m, "campaign");
    auto c = s_.store.campaign(id);
    if (!c) throw HttpError(404, "not_found", "no campaign " + id);
    return *c;
  }

  static std::string run_id_param(const std::smatch& m) {
    const std::string run_id = m[2].str();
    if (!is_ulid(run_id))
      throw HttpError(400, "invalid_id",
                      "'" + api::message_text(run_id, 64) + "' is not a run id (26 characters of Crockford base32, a ULID)");
    return run_id;
  }

  // Orders (generates, checks) every cam of `requests`, then stores them all in one transaction; the set
  // shares one budget (the request's deadline). Each cam is listed with the campaign (kind and detail per
  // cam, store.campaign_cams) in the same transaction. `given` is the order's label and notes
  // (api::take_cam_label: checked as POST /v1/cams checks them), the same for every cam of the order; a cam
  // ordered without a label gets default_campaign_cam_label's.
  std::vector<CamSummary> order_cams(const std::string& campaign_id, const std::vector<json>& requests,
                                     const std::string& kind, const std::vector<json>& details,
                                     const api::CamLabel& given) {
    std::vector<CamRecord> recs;
    hhc::Budget budget;
    budget.deadline = Clock::now() + std::chrono::seconds(s_.config.request_deadline_s);
    budget.max_evaluations = s_.config.request_max_evaluations;
    budget.cancelled = Server::client_gone();
    api::Limits cam_limits = s_.config.limits;
    cam_limits.budget = &budget;
    for (const auto& body : requests) {
      const api::CamStamp stamp{new_ulid(), now_rfc3339()};  // the stored cam's id and time, written into its 3MF
      api::CamArtifacts art = [&] {
        auto ticket = s_.compute_slot();
        try {
          return api::run_cam(body, cam_limits, stamp);
        } catch (const hhc::Interrupted& e) {
          s_.budget_stopped(e, "order fewer cams at once");
        }
      }();
      s_.metrics.count_evaluations("cam");
      const std::size_t i = recs.size();
      std::string label = given.label.value_or("");
      if (label.empty()) label = default_campaign_cam_label(kind, details[i], campaign_id);
      recs.push_back({stamp.request_id, stamp.created_at, body, std::move(art.manifest), std::move(art.stl),
                      std::move(art.dxf), std::move(art.svg), std::move(art.departure_svg), std::move(art.threemf),
                      std::move(label), given.notes.value_or("")});
    }
    std::vector<CampaignCamRecord> links;
    for (std::size_t i = 0; i < recs.size(); ++i) links.push_back({0, recs[i].id, kind, details[i], recs[i].created_at, true});
    s_.store.put_campaign_cams(campaign_id, recs, links);
    std::vector<CamSummary> out;
    for (const auto& r : recs) out.push_back({r.id, r.created_at, r.manifest, !r.threemf.empty(), r.label, r.notes});
    return out;
  }

  Server& s_;
  const api::Limits& limits_;
};

}  // namespace

void Service::Impl::add_campaign_routes() {
  const auto r = std::make_shared<CampaignRoutes<Impl>>(*this);
  add("POST", "/v1/campaigns", Access::kWrite, [r](const auto& req, auto& res, const auto&) { r->create(req, res); });
  add("GET", "/v1/campaigns", Access::kRead, [r](const auto& req, auto& res, const auto&) { r->list(req, res); });
  add("GET", "/v1/campaigns/{id}", Access::kRead, [r](const auto&, auto& res, const auto& m) { r->show(res, m); });
  add("POST", "/v1/campaigns/{id}/runs", Access::kWrite,
      [r](const auto& req, auto& res, const auto& m) { r->post_run(req, res, m); });
  add("DELETE", "/v1/campaigns/{id}/runs/{run_id}", Access::kWrite,
      [r](const auto&, auto& res, const auto& m) { r->delete_run(res, m); });
  add("GET", "/v1/campaigns/{id}/runs/{run_id}", Access::kRead,
      [r](const auto&, auto& res, const auto& m) { r->show_run(res, m); });
  add("PUT", "/v1/campaigns/{id}/controller", Access::kWrite,
      [r](const auto& req, auto& res, const auto& m) { r->put_controller(req, res, m); });
  add("DELETE", "/v1/campaigns/{id}/controller", Access::kWrite,
      [r](const auto&, auto& res, const auto& m) { r->delete_controller(res, m); });
  add("POST", "/v1/campaigns/{id}/identification", Access::kWrite,
      [r](const auto& req, auto& res, const auto& m) { r->identify(req, res, m); });
  add("POST", "/v1/campaigns/{id}/perturbation-cams", Access::kWrite, [r](const auto& req, auto& res, const auto& m) {
    r->post_cam_set(req, res, m, &api::perturbation_cam_requests, true);
  });
  add("POST", "/v1/campaigns/{id}/confirmation-cams", Access::kWrite, [r](const auto& req, auto& res, const auto& m) {
    r->post_cam_set(req, res, m, &api::confirmation_cam_requests, false);
  });
}

}  // namespace cyclo::service
