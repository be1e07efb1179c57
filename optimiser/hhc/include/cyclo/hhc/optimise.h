// HHC input optimisation (MODEL.md 8, thesis 8.4.2-8.4.3).
//
// Minimise, over the HHC inputs u (sine and cosine per harmonic, rad),
//
//   J(u) = U^T Wz U + u^T Wu u,      U = z_ref - z(u)
//
// subject to A_n = hypot(theta_ns, theta_nc) <= A_max,n and, optionally,
// thrust >= r_T thrust_bl, power loading >= r_PL PL_bl, max_psi |theta_s(psi)| <= limit.
//
// Methods:
//   kSingleStep  one HHC loop iteration: T = dz/du at u = 0, u = argmin of the linearised J
//                (Moore-Penrose pseudo-inverse by SVD), then the model is re-run at u. It does not
//                enforce the constraints; an amplitude above A_max is scaled back radially, and a
//                re-run that violates a constraint is reported as kInfeasible.
//   kIpopt       interior point (Ipopt), Gauss-Newton Hessian 2 T^T Wz T + 2 Wu for the objective
//                plus the exact Hessian of the amplitude constraints.
//   kNlopt       LN_COBYLA (derivative-free, local), LD_SLSQP / LD_MMA (gradient, local),
//                GN_ISRES (global, stochastic with a fixed seed).
//
//   hhc::OptimisationOptions o;            // single step on n = 3
//   o.method = hhc::Method::kIpopt;
//   hhc::RotorResponse response(model, o.harmonics, {.pitch_extrema = false});
//   hhc::OptimisationSummary s = hhc::optimise(response, o);
//   if (s.usable()) ... s.u, s.optimised.z, s.reduction_j()
//
// Internally the solvers see inputs in degrees and J / J(0), so every problem is of order one.
// Ipopt 3.11 (MUMPS) is not re-entrant: every Ipopt solve in the process holds one mutex.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "cyclo/hhc/response.h"
#include "cyclo/hhc/sensitivity.h"

namespace cyclo::hhc {

enum class Method { kSingleStep, kIpopt, kNlopt };
enum class NloptAlgorithm { kCobyla, kSlsqp, kMma, kIsres };
enum class StartPoint { kZero, kSingleStep };
enum class Gradient { kExact, kFiniteDifference };
/// A closed set of outcomes. kIterationLimit still carries the best point found.
enum class Status { kConverged, kIterationLimit, kInfeasible, kFailed };

const char* to_string(Method m);
const char* to_string(NloptAlgorithm a);
const char* to_string(StartPoint s);
const char* to_string(Gradient g);
const char* to_string(Status s);

struct Constraints {
  std::optional<double> min_thrust_ratio;         ///< thrust >= ratio * baseline thrust
  std::optional<double> min_power_loading_ratio;  ///< T/P >= ratio * baseline T/P
  std::optional<double> max_abs_pitch_rad;        ///< peak and |trough| of theta_s <= this
  bool any() const { return min_thrust_ratio || min_power_loading_ratio || max_abs_pitch_rad; }
};

struct OptimisationOptions {
  Method method = Method::kSingleStep;
  std::vector<int> harmonics = {3};
  /// A_max per harmonic (same order as `harmonics`), or one value for all.
  std::vector<double> max_amplitude_rad = {10.0 * rotor::kRadPerDeg};
  Eigen::VectorXd reference_z;     ///< z_ref; empty = zero
  Eigen::VectorXd output_weights;  ///< diagonal of Wz (>= 0); empty = ones
  Eigen::VectorXd input_weights;   ///< diagonal of Wu (>= 0, per rad^2); one entry = all; empty = zero
  Constraints constraints;
  NloptAlgorithm nlopt_algorithm = NloptAlgorithm::kSlsqp;
  double tolerance = 1e-8;             ///< relative objective tolerance (Ipopt tol; NLopt ftol_rel)
  double constraint_tolerance = 1e-6;  ///< allowed violation, in the normalised constraint units
  int max_iterations = 100;            ///< Ipopt iterations
  int max_evaluations = 2000;          ///< NLopt objective evaluations
  StartPoint start = StartPoint::kZero;
  Gradient gradient = Gradient::kExact;
  /// Gradient::kFiniteDifference: central differences of the converged model with this step. Much
  /// smaller steps drown in the inflow fixed point's tolerance (1e-4) on shallow problems.
  double finite_difference_step_rad = 0.05 * rotor::kRadPerDeg;
  /// Single step: the sensitivity matrix scheme and perturbation.
  Scheme single_step_scheme = Scheme::kExact;
  double single_step_perturbation_rad = 1.0 * rotor::kRadPerDeg;
  /// The sensitivity matrix at u = 0 (per rad) and the response there, already computed with the scheme
  /// and perturbation this run would use (a cache's): the single step (or a single-step start) then uses
  /// them instead of evaluating the baseline and the differences again. Empty: computed.
  std::optional<Eigen::MatrixXd> known_sensitivity;
  std::optional<Evaluation> known_baseline;
  double rank_tolerance = 1e-10;  ///< singular values below this fraction of the largest are dropped
  unsigned seed = 20240601;       ///< GN_ISRES

  /// Checks the options against a model with `outputs` z entries (-1: size-independent checks only). The
  /// issue's path is the member's ({"constraints", "max_abs_pitch_rad"}; angles in rad with their unit,
  /// cyclo/rotor/validation.h).
  rotor::Validation validate(int outputs = -1) const;
  /// False with validate()'s message.
  bool IsValid(int outputs, std::string* why) const;
  /// Checks everything that does not depend on the model's size.
  bool IsValid(std::string* why) const { return IsValid(-1, why); }
};

struct ConstraintReport {
  std::string name;   ///< amplitude_3, min_thrust_ratio, min_power_loading_ratio, max_abs_pitch
  double value = 0;   ///< the constrained quantity (ratio, or deg for amplitude and pitch)
  double limit = 0;
  bool lower = true;  ///< value >= limit (else value <= limit)
  bool satisfied = true;
};

struct OptimisationSummary {
  Status status = Status::kFailed;
  std::string message;
  bool usable() const { return status == Status::kConverged || status == Status::kIterationLimit; }

  Eigen::VectorXd u;        ///< the returned inputs (rad)
  Evaluation baseline;      ///< response at u = 0
  Evaluation optimised;     ///< response at u (the actual re-run)
  double objective_baseline = 0, objective_optimised = 0;  ///< J with the input penalty
  double residual_baseline = 0, residual_optimised = 0;    ///< U^T Wz U (no input penalty)
  std::vector<ConstraintReport> constraints;

  /// Single step: the sensitivity matrix and the linear prediction z_bl + T u.
  Eigen::MatrixXd sensitivity;
  std::optional<Eigen::VectorXd> predicted_z;
  double predicted_residual = 0;

  int iterations = 0;       ///< Ipopt iterations; NLopt objective evaluations; 1 for a single step
  Counters work;            ///< model work in all
  double wall_time_s = 0;
  std::string gradient;     ///< "exact", "finite_difference" or "none"
  /// Set when exact derivatives were asked for but the model has none (a double-only model): the
  /// reason, and what was used instead (also appended to `message`).
  std::string derivatives_note;
};

/// Runs the chosen method on `model` (its inputs must be options.harmonics, in order).
/// Never throws for solver trouble: that is a Status. Throws std::invalid_argument for invalid options.
/// With a model without exact derivatives (ResponseModel::exact_derivatives), an exact gradient becomes
/// Gradient::kFiniteDifference (central, finite_difference_step_rad) and an exact single-step matrix
/// Scheme::kForward (single_step_perturbation_rad); derivatives_note says so.
OptimisationSummary optimise(const ResponseModel& model, const OptimisationOptions& options);

/// u = argmin (z0 + T u - z_ref)^T Wz (..) + u^T Wu u by SVD of [Wz^1/2 T; Wu^1/2]; singular values at or
/// below rank_tolerance x the largest are dropped (minimum-norm answer), and *rank (when given) counts the rest.
Eigen::VectorXd single_step_inputs(const Eigen::MatrixXd& t, const Eigen::VectorXd& z0, const Eigen::VectorXd& z_ref,
                                   const Eigen::VectorXd& wz, const Eigen::VectorXd& wu, double rank_tolerance,
                                   int* rank = nullptr);

}  // namespace cyclo::hhc
