// Stored calibrations (the rig's transfer functions, thesis 4.5): stored once under a name, never changed.
#include "cyclo/api/rig.h"
#include "named.h"

namespace cyclo::service {

void Service::Impl::add_calibration_routes() {
  NamedResource<CalibrationRecord> calibrations;
  calibrations.collection = "/v1/calibrations";
  calibrations.noun = "calibration";
  calibrations.valid_name = &api::valid_calibration_name;
  calibrations.new_name_hint = "give the new one its own name (a date, say)";
  calibrations.doc = [](const CalibrationRecord& c) {
    return json{{"id", c.id},
                {"name", c.name},
                {"created_at", c.created_at},
                {"description", c.description},
                {"axes", c.axes},
                {"links", {{"self", "/v1/calibrations/" + c.name}}}};
  };
  calibrations.decode = [this](const json& body) {
    const json resolved = api::run_calibration(body, config.limits, true);
    return CalibrationRecord{new_ulid(), resolved.at("name").get<std::string>(), now_rfc3339(),
                             resolved.at("description").get<std::string>(), body, resolved.at("axes")};
  };
  calibrations.put = [this](const CalibrationRecord& c) { store.put_calibration(c); };
  calibrations.get = [this](const std::string& name, bool with_request) { return store.calibration(name, with_request); };
  calibrations.list = [this](int n, const std::optional<std::string>& c) { return store.list_calibrations(n, c); };
  calibrations.add_routes(*this);
}

}  // namespace cyclo::service
