// Cams: ordered (generated, checked, stored in one transaction), previewed, listed, downloaded, deleted.
#include "cyclo/api/cam.h"
#include "../service_impl.h"

namespace cyclo::service {

json Service::Impl::cam_doc(const CamSummary& c) {
  const std::string base = "/v1/cams/" + c.id;
  json links = {{"self", base}, {"stl", base + "/cam.stl"}, {"dxf", base + "/cam.dxf"}, {"preview", base + "/preview.svg"},
                {"departure", base + "/departure.svg"}};
  if (c.has_threemf) links["3mf"] = base + "/cam.3mf";  // none for a draft without a mesh, or a cam from before 3MF
  if (c.manifest.is_object() && c.manifest.contains("loads")) links["loads"] = base + "/loads.svg";
  const auto text_or_null = [](const std::string& t) { return t.empty() ? json(nullptr) : json(t); };
  return {{"id", c.id},       {"created_at", c.created_at},         {"label", text_or_null(c.label)},
          {"notes", text_or_null(c.notes)}, {"links", links}, {"manifest", c.manifest}};
}

void Service::Impl::send_file(const std::smatch& m, httplib::Response& res, CamFile which, const char* type, const char* name,
               bool attachment) {
  const std::string id = id_param(m, "cam");
  auto bytes = store.cam_file(id, which);
  if (!bytes) throw HttpError(404, "not_found", "no cam " + id);
  res.status = 200;
  res.set_header("Content-Disposition",
                 std::string(attachment ? "attachment" : "inline") + "; filename=\"cam-" + id + "-" + name + "\"");
  res.set_content(std::move(*bytes), type);
}

void Service::Impl::add_cam_routes() {
  // Order a cam: generated, checked, stored in one transaction, then acknowledged.
  add("POST", "/v1/cams", Access::kWrite, [this](const auto& req, auto& res, const auto&) {
    json body = body_of(req);
    // The label and notes are the stored cam's metadata, not its request: taken out before the cut, so the
    // stored request, its hash (in the 3MF) and the files are those of the same request without them.
    const api::CamLabel label = api::take_cam_label(body);
    // The id and time are the stored cam's, and are written into its 3MF.
    const api::CamStamp stamp{new_ulid(), now_rfc3339()};
    api::CamArtifacts art = [&] {
      auto ticket = compute_slot();
      return budgeted(cam_advice(), [&](const api::Limits& limits) { return api::run_cam(body, limits, stamp); });
    }();
    metrics.count_evaluations("cam");
    CamRecord rec{stamp.request_id, stamp.created_at, body, std::move(art.manifest), std::move(art.stl), std::move(art.dxf),
                  std::move(art.svg), std::move(art.departure_svg), std::move(art.threemf),
                  label.label.value_or(""), label.notes.value_or("")};
    store.put_cam(rec);
    res.set_header("Location", "/v1/cams/" + rec.id);
    send_json(res, 201, cam_doc({rec.id, rec.created_at, rec.manifest, !rec.threemf.empty(), rec.label, rec.notes}));
  });
  // Preview before ordering: the same document, generated as a draft (checks reported, not enforced),
  // nothing stored. The web form shows its groove preview and check list.
  add("POST", "/v1/cam-previews", Access::kWrite, [this](const auto& req, auto& res, const auto&) {
    json body = body_of(req);
    api::take_cam_label(body);  // checked as for an order, then not part of the draft
    api::CamArtifacts art = [&] {
      auto ticket = compute_slot();
      return budgeted(cam_advice(), [&](const api::Limits& limits) { return api::run_cam_preview(body, limits); });
    }();
    metrics.count_evaluations("cam");
    send_json(res, 200, {{"manifest", art.manifest}, {"preview_svg", art.svg}, {"departure_svg", art.departure_svg}});
  });

  // -- stored cams (reads) --
  add("GET", "/v1/cams", Access::kRead, [this](const auto& req, auto& res, const auto&) {
    send_page(req, res, "/v1/cams", "cam", [this](int n, const auto& c) { return store.list_cams(n, c); },
              [this](const auto& c) { return cam_doc(c); });
  });
  add("GET", "/v1/cams/{id}", Access::kRead, [this](const auto&, auto& res, const auto& m) {
    const std::string id = id_param(m, "cam");
    auto cam = store.cam(id);
    if (!cam) throw HttpError(404, "not_found", "no cam " + id);
    send_json(res, 200, cam_doc(*cam));
  });
  // Edits a stored cam's label and notes (access as for DELETE); its request, files and manifest never change.
  add("PATCH", "/v1/cams/{id}", Access::kWrite, [this](const auto& req, auto& res, const auto& m) {
    const std::string id = id_param(m, "cam");
    const api::CamLabel edit = api::decode_cam_label_edit(body_of(req));
    if (!store.set_cam_label(id, edit.label, edit.notes)) throw HttpError(404, "not_found", "no cam " + id);
    auto cam = store.cam(id);
    if (!cam) throw HttpError(404, "not_found", "no cam " + id);
    send_json(res, 200, cam_doc(*cam));
  });
  // Frees the cam's room in the store (its quota); a cam a campaign run names stays (409 cam_in_use).
  add("DELETE", "/v1/cams/{id}", Access::kWrite, [this](const auto&, auto& res, const auto& m) {
    const std::string id = id_param(m, "cam");
    std::string user;
    switch (store.delete_cam(id, &user)) {
      case CamDeletion::kNotFound:
        throw HttpError(404, "not_found", "no cam " + id);
      case CamDeletion::kInUse: {
        const auto slash = user.find('/');
        throw HttpError(409, "cam_in_use",
                        "cam " + id + " is the cam of run " + user.substr(slash + 1) + " of campaign " +
                            user.substr(0, slash) + ", which keeps it; delete that run first (DELETE /v1/campaigns/" +
                            user.substr(0, slash) + "/runs/" + user.substr(slash + 1) + ")");
      }
      case CamDeletion::kDeleted:
        break;
    }
    log_line({{"time", now_rfc3339()}, {"level", "info"}, {"message", "cam deleted"}, {"cam", id}});
    res.status = 204;
  });
  add("GET", "/v1/cams/{id}/cam.stl", Access::kRead, [this](const auto&, auto& res, const auto& m) {
    send_file(m, res, CamFile::kStl, "model/stl", "cam.stl", true);
  });
  // The 3MF package of the same mesh (stamped with the cam's id and time); a draft without a mesh has none, nor
  // has a cam stored before the service kept 3MF files (404 saying which).
  add("GET", "/v1/cams/{id}/cam.3mf", Access::kRead, [this](const auto&, auto& res, const auto& m) {
    const std::string id = id_param(m, "cam");
    auto bytes = store.cam_file(id, CamFile::kThreeMf);
    if (!bytes) {
      if (!store.cam(id)) throw HttpError(404, "not_found", "no cam " + id);
      throw HttpError(404, "not_found",
                      "cam " + id + " has no 3MF: it is a draft whose outlines cross (no mesh), or it was stored before "
                      "the service kept 3MF files; order it again for one");
    }
    res.status = 200;
    res.set_header("Content-Disposition", "attachment; filename=\"cam-" + id + "-cam.3mf\"");
    res.set_content(std::move(*bytes), "model/3mf");
  });
  add("GET", "/v1/cams/{id}/cam.dxf", Access::kRead, [this](const auto&, auto& res, const auto& m) {
    send_file(m, res, CamFile::kDxf, "image/vnd.dxf", "cam.dxf", true);
  });
  add("GET", "/v1/cams/{id}/preview.svg", Access::kRead, [this](const auto&, auto& res, const auto& m) {
    send_file(m, res, CamFile::kSvg, "image/svg+xml", "preview.svg", false);
  });
  add("GET", "/v1/cams/{id}/departure.svg", Access::kRead, [this](const auto&, auto& res, const auto& m) {
    send_file(m, res, CamFile::kDepartureSvg, "image/svg+xml", "departure.svg", false);
  });
  // The pitch-pin and groove loads plot, drawn from the stored manifest's loads (the plot itself is not stored:
  // the same SVG as `cyclo cam` writes); a cam stored before manifests carried the loads has none.
  add("GET", "/v1/cams/{id}/loads.svg", Access::kRead, [this](const auto&, auto& res, const auto& m) {
    const std::string id = id_param(m, "cam");
    const std::optional<CamSummary> cam = store.cam(id);
    if (!cam) throw HttpError(404, "not_found", "no cam " + id);
    std::optional<std::string> svg = api::loads_svg_from_manifest(cam->manifest);
    if (!svg)
      throw HttpError(404, "not_found",
                      "cam " + id + " has no pin and groove loads in its manifest: it was stored before cams carried them; "
                      "order it again for the loads and their plot");
    res.status = 200;
    res.set_header("Content-Disposition", "inline; filename=\"cam-" + id + "-loads.svg\"");
    res.set_content(std::move(*svg), "image/svg+xml");
  });
}

}  // namespace cyclo::service
