// Validation that names the field: which member of the validated object (a path from it, "rotor.blade_mass_kg"
// from a PerformanceCase, "blade_mass_kg" from a RotorGeometry), what was expected and what was given. No JSON
// and no request addressing here: a front end maps the path to its own (api/ to the request's JSON pointer).
//
//   if (auto issue = geometry.validate()) throw InvalidField(*issue);   // what RotorModel does
//   issue->dotted()    // "pitch_pin_chord_fraction"
//   issue->expected    // "a pin position behind the pitch axis (> 0.25)"
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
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

  /// "rotor.blade_mass_kg".
  std::string dotted() const;
  /// The same issue seen from the object that holds this one as `member`.
  FieldIssue within(const std::string& member) &&;
};

/// An issue, or none.
using Validation = std::optional<FieldIssue>;

/// An invalid description, as the model's constructors throw it: what() is the issue's message.
class InvalidField : public std::invalid_argument {
 public:
  explicit InvalidField(FieldIssue issue);
  const FieldIssue& issue() const { return issue_; }

 private:
  FieldIssue issue_;
};

/// `v` as the issues quote it (6 significant digits).
std::string quote(double v);

}  // namespace cyclo::rotor
