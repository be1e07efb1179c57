// The checks the HHC options share (ControllerOptions, OptimisationOptions, CampaignSimulationOptions): each
// names the member by its path (cyclo/rotor/validation.h); angles are checked in radians and carry their unit.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "cyclo/rotor/validation.h"

namespace cyclo::hhc::detail {

using rotor::FieldIssue;
using rotor::Validation;

/// A list given as one value for all or one per harmonic: its size.
inline Validation one_or_per_harmonic(const char* member, std::size_t size, std::size_t harmonics, std::string message) {
  if (size == 1 || size == harmonics) return std::nullopt;
  return FieldIssue{{member}, "one value, or one per harmonic (" + std::to_string(harmonics) + ")",
                    std::to_string(size) + " values", std::move(message)};
}

/// Every entry a finite angle > 0 (rad). `what` names it in `expected` ("a maximum amplitude").
inline Validation positive_angles(const char* member, const std::vector<double>& v, const std::string& what,
                                  const std::string& message_name) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!(v[i] > 0) || !std::isfinite(v[i]))
      return rotor::angle_issue({member, std::to_string(i)}, "a number > 0 (" + what + ")", v[i], "rad",
                                message_name + " must be > 0, got " + rotor::quote(v[i]) + " rad");
  return std::nullopt;
}

/// A vector of `n` entries (n < 0: any), or empty, or (one_ok) one entry for all.
inline Validation sized(const Eigen::VectorXd& v, const char* member, Eigen::Index n, bool one_ok) {
  if (v.size() == 0 || (one_ok && v.size() == 1) || n < 0 || v.size() == n) return std::nullopt;
  const std::string want = (one_ok ? "one entry or " : "") + std::to_string(n);
  return FieldIssue{{member}, want + " entries", std::to_string(v.size()) + " entries",
                    std::string(member) + " needs " + want + ", got " + std::to_string(v.size())};
}

/// Every entry finite and >= 0; `unit` "1/rad^2" for a weight on squared inputs (see FieldIssue::unit).
inline Validation non_negative(const Eigen::VectorXd& v, const char* member, const std::string& what,
                               const std::string& unit = "") {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (v[i] >= 0 && std::isfinite(v[i])) continue;
    const std::string message = std::string(member) + " must be >= 0, got " + rotor::quote(v[i]);
    std::vector<std::string> path = {member, std::to_string(i)};
    if (!unit.empty()) return rotor::angle_issue(std::move(path), "a number >= 0 (" + what + ")", v[i], unit, message);
    return FieldIssue{std::move(path), "a number >= 0 (" + what + ")", rotor::quote(v[i]), message};
  }
  return std::nullopt;
}

/// A scalar setting: `ok`, else the issue at `member` with `expected`, the value and the usual sentence.
inline Validation setting(bool ok, const char* member, const std::string& expected, double value,
                          const std::string& rule) {
  if (ok) return std::nullopt;
  return FieldIssue{{member}, expected, rotor::quote(value), std::string(member) + " must be " + rule + ", got " + rotor::quote(value)};
}

}  // namespace cyclo::hhc::detail
