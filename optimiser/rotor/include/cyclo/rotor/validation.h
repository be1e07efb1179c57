// Validation that names the field: which member of the validated object (a path from it, "rotor.blade_mass_kg"
// from a PerformanceCase, "blade_mass_kg" from a RotorGeometry), what was expected and what was given. No JSON
// and no request addressing here: a front end maps the path to its own (api/ to the request's JSON pointer).
//
//   if (auto issue = geometry.validate()) throw InvalidField(*issue);   // what RotorModel does
//   issue->dotted()    // "pitch_pin_chord_fraction"
//   issue->expected    // "a pin position behind the pitch axis (> 0.25)"
//
// Angles are radians in the core and degrees in the documents: an issue with an angle (or a weight per square
// radian) names its unit and carries the given number, so that a front end quotes it in its own unit.
// Header-only, so that libraries without a rotor model (rig/) validate with it too.
#pragma once

#include <cstddef>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cyclo::rotor {

/// What kind of fault a field has.
enum class Violation {
  kOutOfRange,  ///< a number outside what the model can take (or not finite)
  kInvalid,     ///< a value with no meaning there (an empty model name, an entry listed twice)
  kConflict,    ///< a value that contradicts another field (a bore wider than the plate)
};

struct FieldIssue {
  std::vector<std::string> path;  ///< member names from the validated object down ({"rotor", "blade_mass_kg"})
  std::string expected;           ///< "a number in [0, 1]"
  std::string got;                ///< "1.2"
  std::string message;            ///< the sentence IsValid's `why` gives
  Violation kind = Violation::kOutOfRange;
  /// The unit of an angle-valued field as the core holds it ("rad", or "1/rad^2" for a weight on squared
  /// inputs), empty for any other field. Then `value` is the given number in that unit, `got` quotes it with
  /// the unit, and `expected` names no number in it (its bounds are 0), so that a front end taking the field in
  /// degrees re-quotes only `value` (api/issues.h: max_amplitude_rad is the request's max_amplitude_deg).
  std::string unit;
  double value = 0;

  /// "rotor.blade_mass_kg".
  std::string dotted() const {
    std::string out;
    for (const auto& p : path) out += (out.empty() ? "" : ".") + p;
    return out;
  }
  /// The same issue seen from the object that holds this one as `member`.
  FieldIssue within(const std::string& member) && {
    path.insert(path.begin(), member);
    return std::move(*this);
  }
  /// The same issue for the entry `index` of the list member it names (path {"harmonics"} -> {"harmonics", "2"}).
  FieldIssue at(std::size_t index) && {
    path.push_back(std::to_string(index));
    return std::move(*this);
  }
};

/// An issue, or none.
using Validation = std::optional<FieldIssue>;

/// An invalid description, as the model's constructors throw it: what() is the issue's message.
class InvalidField : public std::invalid_argument {
 public:
  explicit InvalidField(FieldIssue issue) : std::invalid_argument(issue.message), issue_(std::move(issue)) {}
  const FieldIssue& issue() const { return issue_; }

 private:
  FieldIssue issue_;
};

/// `v` as the issues quote it (6 significant digits).
inline std::string quote(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

/// An issue with an angle-valued field (unit "rad" or "1/rad^2", see FieldIssue::unit): `got` is `value` with
/// its unit, `expected` names no number in that unit.
inline FieldIssue angle_issue(std::vector<std::string> path, std::string expected, double value, std::string unit,
                              std::string message, Violation kind = Violation::kOutOfRange) {
  FieldIssue i{std::move(path), std::move(expected), quote(value) + " " + unit, std::move(message), kind};
  i.unit = std::move(unit);
  i.value = value;
  return i;
}

}  // namespace cyclo::rotor
