// The one mapping from the core's validation issues (cyclo/rotor/validation.h: a path from the validated
// object, what was expected, what was given) to a request error at its JSON pointer. The decoders read types
// and the contract's own limits; what the core checks (positive sizes, the pin behind the pitch axis, the
// parallel-axis theorem, the sampling against the harmonics) they leave to the core and map its issue here.
//
//   decode the rotor at /rig/rotor, then:  require_valid(g.validate(), "/rig/rotor");
#pragma once

#include <map>
#include <string>
#include <vector>

#include "cyclo/api/reader.h"
#include "cyclo/rotor/validation.h"

namespace cyclo::api {

/// The request's pointer for a core path under `base`: member names are the core's except where the documents
/// name them otherwise (harmonic_count -> harmonics, drag_d0 -> drag/d0, dynamic_stall.t_f0 -> dynamic_stall/T_f0,
/// a case's rpm -> operating_point/rpm, the HHC options' angles in degrees: max_amplitude_rad -> max_amplitude_deg,
/// input_weights -> input_weight_per_deg2, a campaign simulation's perturbation_amplitude_rad -> start/perturbation_deg).
std::string issue_pointer(const rotor::FieldIssue& issue, const std::string& base);
/// The same, for options decoded from `doc` (the document at `base`): an issue at an entry of a list that `doc`
/// gave as one number for all (max_amplitude_deg: 0, output_weights: -1) points at that number.
std::string issue_pointer(const rotor::FieldIssue& issue, const std::string& base, const json& doc);

/// The FieldError of an issue (out_of_range, invalid_value or conflicting_fields) at its pointer under `base`.
/// An angle-valued issue (FieldIssue::unit "rad" or "1/rad^2") quotes the given value in the documents' unit
/// (deg, per deg^2).
FieldError field_error(const rotor::FieldIssue& issue, const std::string& base);
FieldError field_error(const rotor::FieldIssue& issue, const std::string& base, const json& doc);

/// Throws field_error(*v, base) when there is an issue.
void require_valid(const rotor::Validation& v, const std::string& base);
/// Throws field_error(*v, base, doc) when there is an issue (`doc`: the document at `base`).
void require_valid(const rotor::Validation& v, const std::string& base, const json& doc);

/// Core member -> the request's members, for options whose document names a member otherwise than the shared
/// table does (a sweep's max_amplitude_rad is amplitudes_deg/max, not max_amplitude_deg).
using Renames = std::map<std::string, std::vector<std::string>>;
/// Throws field_error(*v, base) when there is an issue, its first member renamed by `renames` where listed.
void require_valid(const rotor::Validation& v, const std::string& base, const Renames& renames);

}  // namespace cyclo::api
