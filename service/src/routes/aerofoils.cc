// Stored aerofoils (issue 14 item 4): section tables stored once under a name, never changed, named as
// rotor.aerofoil in every operation (resolved through Limits::aerofoils), and plotted as SVG.
#include "cyclo/api/aerofoil.h"
#include "named.h"

namespace cyclo::service {

void Service::Impl::add_aerofoil_routes() {
  NamedResource<AerofoilRecord> aerofoils;
  aerofoils.collection = "/v1/aerofoils";
  aerofoils.noun = "aerofoil";
  aerofoils.valid_name = &api::valid_aerofoil_name;
  aerofoils.new_name_hint = "give the new one its own name";
  aerofoils.doc = [](const AerofoilRecord& a) {
    const std::string base = "/v1/aerofoils/" + a.name;
    return json{{"id", a.id},
                {"name", a.name},
                {"created_at", a.created_at},
                {"description", a.description},
                {"summary", a.summary},
                {"links", {{"self", base}, {"polar", base + "/polar.svg"}}}};
  };
  aerofoils.decode = [](const json& body) {
    const api::AerofoilDefinition d = api::decode_aerofoil_definition(body);
    return AerofoilRecord{new_ulid(), d.name, now_rfc3339(), d.description, body, d.aerodyn, d.summary};
  };
  aerofoils.put = [this](const AerofoilRecord& a) { store.put_aerofoil(a); };
  aerofoils.get = [this](const std::string& name, bool with_request) { return store.aerofoil(name, with_request); };
  aerofoils.list = [this](int n, const std::optional<std::string>& c) { return store.list_aerofoils(n, c); };
  // The tables as stored: an AeroDyn file that can be given inline elsewhere.
  aerofoils.add_routes(*this, [](const AerofoilRecord& a, json& doc) { doc["aerodyn"] = a.aerodyn; });
  add("GET", "/v1/aerofoils/{name}/polar.svg", Access::kRead, [aerofoils](const auto&, auto& res, const auto& m) {
    const AerofoilRecord a = aerofoils.find(m);
    res.status = 200;
    res.set_header("Content-Disposition", "inline; filename=\"aerofoil-" + a.name + "-polar.svg\"");
    res.set_content(api::polar_svg(api::stored_aerofoil(a.aerodyn, a.name)), "image/svg+xml");
  });
}

}  // namespace cyclo::service
