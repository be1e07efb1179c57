// Stored calibrations (the rig's transfer functions, thesis 4.5): stored once under a name, never changed.
#include "cyclo/api/rig.h"
#include "../service_impl.h"

namespace cyclo::service {

void Service::Impl::add_calibration_routes() {
  const auto calibration_doc = [](const CalibrationRecord& c) {
    return json{{"id", c.id},
                {"name", c.name},
                {"created_at", c.created_at},
                {"description", c.description},
                {"axes", c.axes},
                {"links", {{"self", "/v1/calibrations/" + c.name}}}};
  };
  add("POST", "/v1/calibrations", Access::kWrite, [this, calibration_doc](const auto& req, auto& res, const auto&) {
    const json body = body_of(req);
    const json resolved = [&] {
      auto ticket = compute_slot();
      return api::run_calibration(body, config.limits, true);
    }();
    CalibrationRecord rec{new_ulid(), resolved.at("name").get<std::string>(), now_rfc3339(),
                          resolved.at("description").get<std::string>(), body, resolved.at("axes")};
    try {
      store.put_calibration(rec);
    } catch (const StoreConflict&) {
      throw HttpError(409, "name_taken",
                      "a calibration named '" + rec.name + "' is stored already; stored calibrations never change, so "
                      "give the new one its own name (a date, say)", "/name");
    }
    res.set_header("Location", "/v1/calibrations/" + rec.name);
    send_json(res, 201, calibration_doc(rec));
  });
  add("GET", "/v1/calibrations", Access::kRead, [this, calibration_doc](const auto& req, auto& res, const auto&) {
    send_page(req, res, "/v1/calibrations", "calibration",
              [this](int n, const auto& c) { return store.list_calibrations(n, c); }, calibration_doc);
  });
  add("GET", "/v1/calibrations/{name}", Access::kRead, [this, calibration_doc](const auto&, auto& res, const auto& m) {
    const std::string name = m[1].str();
    if (!api::valid_calibration_name(name))
      throw HttpError(400, "invalid_id", "'" + api::message_text(name, 64) + "' is not a calibration name (1-64 of A-Z a-z 0-9 . _ -)");
    auto c = store.calibration(name);
    if (!c) throw HttpError(404, "not_found", "no calibration " + name);
    send_json(res, 200, calibration_doc(*c));
  });
}

}  // namespace cyclo::service
