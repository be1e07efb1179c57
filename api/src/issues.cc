#include "cyclo/api/issues.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <numbers>
#include <vector>

namespace cyclo::api {
namespace {

// Core member -> the documents' name for it (one or more members), where they differ.
const std::map<std::string, std::vector<std::string>>& renames() {
  static const std::map<std::string, std::vector<std::string>> table = {
      {"harmonic_count", {"harmonics"}},
      {"vibration_harmonic_count", {"vibration_harmonics"}},
      {"drag_d0", {"drag", "d0"}},
      {"drag_d1", {"drag", "d1"}},
      {"drag_d2", {"drag", "d2"}},
      {"t_f0", {"T_f0"}},
      {"t_p", {"T_p"}},
      {"t_v0", {"T_V0"}},
      {"t_vl", {"T_VL"}},
      // The HHC options (optimisation, controller, campaign simulation): angles in degrees in the documents.
      {"max_amplitude_rad", {"max_amplitude_deg"}},
      {"max_step_rad", {"max_step_deg"}},
      {"max_abs_pitch_rad", {"max_abs_pitch_deg"}},
      {"finite_difference_step_rad", {"finite_difference_step_deg"}},
      {"single_step_perturbation_rad", {"perturbation_deg"}},
      {"perturbation_rad", {"perturbation_deg"}},
      {"perturbation_amplitude_rad", {"start", "perturbation_deg"}},
      {"cam_error_sd_rad", {"cam_error_deg"}},
      {"input_weights", {"input_weight_per_deg2"}},
      {"step_weights", {"step_weight_per_deg2"}},
  };
  return table;
}

}  // namespace

std::string issue_pointer(const rotor::FieldIssue& issue, const std::string& base) {
  std::string p = base;
  // A case's own members: rpm is read from the operating point.
  if (issue.path.size() == 1 && issue.path[0] == "rpm") return pointer_child(pointer_child(p, "operating_point"), "rpm");
  for (const auto& member : issue.path) {
    const auto it = renames().find(member);
    if (it == renames().end()) {
      p = pointer_child(p, member);
    } else {
      for (const auto& m : it->second) p = pointer_child(p, m);
    }
  }
  return p;
}

std::string issue_pointer(const rotor::FieldIssue& issue, const std::string& base, const json& doc) {
  std::string rel = issue_pointer(issue, "");
  const auto slash = rel.rfind('/');
  const std::string last = slash == std::string::npos ? "" : rel.substr(slash + 1);
  if (!last.empty() && std::all_of(last.begin(), last.end(), [](unsigned char c) { return std::isdigit(c); })) {
    // An entry of a list the document gave as one number (one for all): the number is what was given.
    const std::string parent = rel.substr(0, slash);
    try {
      const json::json_pointer jp(parent);
      if (doc.contains(jp) && !doc.at(jp).is_array()) rel = parent;
    } catch (const json::exception&) {
      // A path through something that is not an object: leave the pointer as the core names it.
    }
  }
  return base + rel;
}

namespace {

FieldError error_at(const rotor::FieldIssue& issue, std::string pointer) {
  const char* c = issue.kind == rotor::Violation::kInvalid    ? code::kInvalidValue
                  : issue.kind == rotor::Violation::kConflict ? code::kConflict
                                                               : code::kOutOfRange;
  // The documents take angles in degrees: the core's radians (or weights per rad^2) quoted in their unit.
  constexpr double kDegPerRad = 180.0 / std::numbers::pi;
  std::string got = issue.got;
  if (issue.unit == "rad") got = format_number(issue.value * kDegPerRad);
  else if (issue.unit == "1/rad^2") got = format_number(issue.value / (kDegPerRad * kDegPerRad));
  return FieldError(c, std::move(pointer), issue.expected, got);
}

}  // namespace

FieldError field_error(const rotor::FieldIssue& issue, const std::string& base) {
  return error_at(issue, issue_pointer(issue, base));
}

FieldError field_error(const rotor::FieldIssue& issue, const std::string& base, const json& doc) {
  return error_at(issue, issue_pointer(issue, base, doc));
}

void require_valid(const rotor::Validation& v, const std::string& base) {
  if (v) throw field_error(*v, base);
}

void require_valid(const rotor::Validation& v, const std::string& base, const json& doc) {
  if (v) throw field_error(*v, base, doc);
}

void require_valid(const rotor::Validation& v, const std::string& base, const Renames& renames) {
  if (!v) return;
  const auto it = v->path.empty() ? renames.end() : renames.find(v->path.front());
  if (it == renames.end()) throw field_error(*v, base);
  std::string p = base;
  for (const auto& m : it->second) p = pointer_child(p, m);
  rotor::FieldIssue rest = *v;
  rest.path.erase(rest.path.begin());
  throw error_at(*v, issue_pointer(rest, p));
}

}  // namespace cyclo::api
