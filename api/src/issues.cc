#include "cyclo/api/issues.h"

#include <map>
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

FieldError field_error(const rotor::FieldIssue& issue, const std::string& base) {
  const char* c = issue.kind == rotor::Violation::kInvalid    ? code::kInvalidValue
                  : issue.kind == rotor::Violation::kConflict ? code::kConflict
                                                               : code::kOutOfRange;
  return FieldError(c, issue_pointer(issue, base), issue.expected, issue.got);
}

void require_valid(const rotor::Validation& v, const std::string& base) {
  if (v) throw field_error(*v, base);
}

}  // namespace cyclo::api
