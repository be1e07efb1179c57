// Stored aerofoils (issue 14 item 4): section tables stored once under a name, never changed, named as
// rotor.aerofoil in every operation (resolved through Limits::aerofoils), and plotted as SVG.
#include "cyclo/api/aerofoil.h"
#include "../service_impl.h"

namespace cyclo::service {

void Service::Impl::add_aerofoil_routes() {
  const auto aerofoil_doc = [](const AerofoilRecord& a) {
    const std::string base = "/v1/aerofoils/" + a.name;
    return json{{"id", a.id},
                {"name", a.name},
                {"created_at", a.created_at},
                {"description", a.description},
                {"summary", a.summary},
                {"links", {{"self", base}, {"polar", base + "/polar.svg"}}}};
  };
  const auto find = [this](const std::smatch& m, bool with_text) {
    const std::string name = m[1].str();
    if (!api::valid_aerofoil_name(name))
      throw HttpError(400, "invalid_id", "'" + api::message_text(name, 64) + "' is not an aerofoil name (1-64 of A-Z a-z 0-9 . _ -)");
    auto a = store.aerofoil(name, with_text);
    if (!a) throw HttpError(404, "not_found", "no aerofoil " + name);
    return *a;
  };
  add("POST", "/v1/aerofoils", Access::kWrite, [this, aerofoil_doc](const auto& req, auto& res, const auto&) {
    const json body = body_of(req);
    const api::AerofoilDefinition d = [&] {
      auto ticket = compute_slot();
      return api::decode_aerofoil_definition(body);
    }();
    AerofoilRecord rec{new_ulid(), d.name, now_rfc3339(), d.description, body, d.aerodyn, d.summary};
    try {
      store.put_aerofoil(rec);
    } catch (const StoreConflict&) {
      throw HttpError(409, "name_taken",
                      "an aerofoil named '" + rec.name + "' is stored already; stored aerofoils never change, so give "
                      "the new one its own name", "/name");
    }
    res.set_header("Location", "/v1/aerofoils/" + rec.name);
    send_json(res, 201, aerofoil_doc(rec));
  });
  add("GET", "/v1/aerofoils", Access::kRead, [this, aerofoil_doc](const auto& req, auto& res, const auto&) {
    send_page(req, res, "/v1/aerofoils", "aerofoil", [this](int n, const auto& c) { return store.list_aerofoils(n, c); },
              aerofoil_doc);
  });
  add("GET", "/v1/aerofoils/{name}", Access::kRead, [aerofoil_doc, find](const auto&, auto& res, const auto& m) {
    const AerofoilRecord a = find(m, false);
    json doc = aerofoil_doc(a);
    doc["aerodyn"] = a.aerodyn;  // the tables as stored: an AeroDyn file that can be given inline elsewhere
    send_json(res, 200, doc);
  });
  add("GET", "/v1/aerofoils/{name}/polar.svg", Access::kRead, [find](const auto&, auto& res, const auto& m) {
    const AerofoilRecord a = find(m, false);
    res.status = 200;
    res.set_header("Content-Disposition", "inline; filename=\"aerofoil-" + a.name + "-polar.svg\"");
    res.set_content(api::polar_svg(api::stored_aerofoil(a.aerodyn, a.name)), "image/svg+xml");
  });
}

}  // namespace cyclo::service
