// Sensitivity matrix T = dz/du of the vibration vector to the HHC inputs (MODEL.md 8, thesis 8.4.1).
//
// One row per z entry (ctx_s_4, ctx_c_4, ...), one column per input (3s, 3c, ...), per radian.
// By forward differences (one model run per column plus the baseline), central differences (two
// per column) or exactly (derivatives carried through the model, see response.h). Exact asked of a
// model without exact derivatives (a double-only model such as "vortex") falls back to forward
// differences with the options' perturbation (MODEL 8's default scheme); the summary says so.
//
//   hhc::SensitivityOptions o;                  // harmonics 1..16, 1 deg, forward
//   hhc::RotorResponse response(model, o.harmonics);
//   hhc::SensitivitySummary s = hhc::compute_sensitivity(response, o);
//   s.matrix(0, 4);                             // d ctx_s_4 / d theta_3s, per rad
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cyclo/hhc/response.h"

namespace cyclo::hhc {

enum class Scheme { kForward, kCentral, kExact };
const char* to_string(Scheme s);

struct SensitivityOptions {
  std::vector<int> harmonics = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  double perturbation_rad = 1.0 * rotor::kRadPerDeg;  ///< difference step (MODEL 8 default 1 deg)
  Scheme scheme = Scheme::kForward;
  /// The issue names the member (cyclo/rotor/validation.h): {"harmonics", "0"}, {"perturbation_rad"} (unit
  /// "rad"). The perturbation is checked whatever the scheme: exact falls back to differences with it.
  rotor::Validation validate() const;
  /// False with validate()'s message.
  bool IsValid(std::string* why) const;
};

struct SensitivitySummary {
  Eigen::MatrixXd matrix;             ///< dz/du per radian (rows: outputs, columns: inputs)
  std::vector<std::string> rows, columns;
  Evaluation baseline;                ///< response at u = 0
  Counters work;                      ///< model work this computation did
  double wall_time_s = 0.0;
  Scheme scheme = Scheme::kForward;   ///< the scheme used (differs from the options' after a fallback)
  std::string note;                   ///< why the scheme differs from the one asked for; empty otherwise
};

/// T at u = 0 of `model` (whose inputs are options.harmonics, in order).
SensitivitySummary compute_sensitivity(const ResponseModel& model, const SensitivityOptions& options);

/// Columns [first, first + count) of T at u = 0 by differences (forward or central), computed as
/// compute_sensitivity computes them (a matrix split by columns over processes; `at_u0` the response at u = 0).
Eigen::MatrixXd sensitivity_columns(const ResponseModel& model, const Evaluation& at_u0, Scheme scheme,
                                    double perturbation_rad, int first, int count);

/// T at an arbitrary point u0 by the given scheme (used by the optimiser's finite-difference gradient).
Eigen::MatrixXd sensitivity_at(const ResponseModel& model, const Eigen::VectorXd& u0, const Evaluation& at_u0,
                               Scheme scheme, double perturbation_rad, Jacobian* full = nullptr);

}  // namespace cyclo::hhc
