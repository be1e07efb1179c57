// Closed-loop higher harmonic control: the T-matrix loop with identification (Johnson 1982, NASA TP-1996,
// "Self-tuning regulators for multicyclic control of helicopter vibration"; thesis 8.3-8.4).
//
// Each run applies inputs u (sine and cosine per harmonic, rad, ordered as in response.h) and measures z.
// The controller keeps an estimate of the local linear model and proposes the next input from it.
//
// Parametrisation. The identifying strategies (batch, rls, kalman) use the GLOBAL model
//
//   z = z0 + T u + v,       v ~ N(0, R),  R = diag(sigma_i^2)
//
// and estimate z0 and T together, row by row: x_i = [z0_i; T_i^T] with regressor phi = [1; u / u_ref]
// (u_ref = 1 deg, so every entry of x is in z units and the covariances are of order one). Johnson uses
// both this and the local increment model dz = T du. On a cam rig the operating point is fixed and each run
// is an independent measurement, so the global model uses every measurement once with independent noise;
// the increment model would difference two noisy runs (doubling the noise and correlating successive
// equations, which needs generalised least squares). Where the rotor is not linear, forgetting (rls) or a
// random walk (kalman) lets [z0, T] follow the local tangent, z0 becoming its intercept. The fixed strategy
// keeps T and anchors its prediction on the latest control run, z(u) = z_k + T (u - u_k), which with no
// weights is the classical fixed-gain loop u_{k+1} = u_k - T^+ z_k (before the first control run it uses
// the baseline, or the perturbation fit's z0).
//
// Identification:
//   fixed   T = the start matrix (the controller model's), or T fitted by least squares to the baseline and
//           perturbation runs; it never changes afterwards.
//   batch   least squares over every run so far (the campaign identification of cyclo/rig/identification.h,
//           which it equals on a baseline and one run per input), with z0 fitted as well; directions no run
//           has excited keep the start matrix (the least-squares correction of minimum norm).
//   rls     recursive least squares with forgetting factor lambda in (0, 1]: per row
//             K = P phi / (lambda sigma_i^2 + phi^T P phi),  x += K (z_i - phi^T x),  P = (P - K phi^T P) / lambda
//           (P is the covariance of x_i; lambda = 1 is the Kalman filter with Q = 0).
//   kalman  x_i is the state of a random walk x_{k+1} = x_k + w, w ~ N(0, Q_i), measured through phi:
//             M = P + Q,  K = M phi / (phi^T M phi + sigma_i^2),  x += K (z_i - phi^T x),
//             P = (I - K phi^T) M (I - K phi^T)^T + K sigma_i^2 K^T   (Joseph form).
//   Start: with a start matrix, x = [z_baseline; T_start] with P = diag(sigma_i^2, s^2 I), s the stated
//   uncertainty of the start matrix's entries (the exact posterior of a flat prior on z0 after the baseline,
//   since phi = [1; 0] there). Without one, the recursive strategies start from the least-squares fit of the
//   runs once they determine x (baseline plus one independent run per input), with covariance
//   sigma_i^2 (Phi^T Phi)^-1.
//   Forgetting (lambda < 1, or Q > 0) discounts old runs. Once the closed loop's steps die away the recent runs
//   no longer determine T, so on a plant that does not drift the loop can stop a little short of the optimum;
//   lambda = 1 and Q = 0 keep every run, and cannot follow a plant that drifts.
//   The Kalman filter's time update of the perturbation phase is neglected (it starts after the fit).
//
// Update (the next input). With zhat(u) the prediction and Var z_i(u) = phi^T M_i phi its variance,
//
//   deterministic  u = argmin  sum_i w_i (zhat_i(u) - zref_i)^2 + u^T Wu u + (u - u_k)^T Wdu (u - u_k)
//   cautious       the same plus sum_i w_i Var z_i(u): the expected J when T is uncertain. It adds
//                  the input weighting S_uu = sum_i w_i M_i[u, u] (and a linear term), so the step shrinks
//                  where T is poorly known (Johnson 1982, the cautious controller).
//
// Both are solved by hhc::single_step_inputs on stacked rows (the variance as |L^T phi|^2, S = L L^T).
// Then the step u - u_k is scaled back radially per harmonic to max_step_rad, and each harmonic's amplitude to
// max_amplitude_rad. The prediction at the returned u gives the expected J = sum w_i (r_i^2 + var_i) and its
// standard deviation sqrt(sum w_i^2 (2 var_i^2 + 4 r_i^2 var_i)) (z Gaussian), r = zhat - zref.
//
// Stopping rule (status()), on the measured J = (z - zref)^T Wz (z - zref) of control runs:
//   target_reached  the latest J <= (1 - target_reduction_j) J_baseline
//   diverged        the latest J > divergence_factor J_baseline
//   no_progress     the least J has not fallen by stall_tolerance (relative) in stall_iterations runs
//   iteration_limit max_iterations control runs
//
//   hhc::ControllerOptions o;                       // rls, deterministic, n = 3
//   o.measurement_sd = Eigen::VectorXd::Constant(1, 7e-4);
//   hhc::Controller c(o, z_baseline, t_model);      // or an empty matrix: perturbation runs first
//   while (c.status() == hhc::LoopStatus::kRunning) {
//     hhc::ControllerStep s = c.next_input();       // s.u, s.predicted_j +- s.predicted_j_sd
//     if (!s.usable()) break;
//     c.add_run(s.u, measure(s.u), hhc::RunKind::kControl);
//   }
//
// Never throws for estimator trouble (a step that cannot be proposed is a ProposalStatus); throws
// std::invalid_argument for invalid options or malformed runs (wrong size, not finite), changing nothing.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cyclo/rotor/rotor.h"

namespace cyclo::hhc {

enum class Identification { kFixed, kBatch, kRls, kKalman };
enum class Update { kDeterministic, kCautious };
enum class RunKind { kBaseline, kPerturbation, kControl };
/// A closed set of loop outcomes; kRunning only while the loop goes on.
enum class LoopStatus { kRunning, kTargetReached, kNoProgress, kDiverged, kIterationLimit, kCancelled, kFailed };
enum class ProposalStatus { kOk, kNeedsRuns, kFailed };

const char* to_string(Identification i);
const char* to_string(Update u);
const char* to_string(RunKind k);
const char* to_string(LoopStatus s);
const char* to_string(ProposalStatus s);

struct ControllerOptions {
  Identification identification = Identification::kRls;
  Update update = Update::kDeterministic;
  std::vector<int> harmonics = {3};
  /// A_max per harmonic (same order as `harmonics`), or one value for all.
  std::vector<double> max_amplitude_rad = {10.0 * rotor::kRadPerDeg};
  /// Largest change |u_{k+1} - u_k| per harmonic, or one value for all; empty = no limit.
  std::vector<double> max_step_rad;
  Eigen::VectorXd reference_z;     ///< z_ref; empty = zero
  Eigen::VectorXd output_weights;  ///< diagonal of Wz (>= 0); empty = ones
  Eigen::VectorXd input_weights;   ///< diagonal of Wu (>= 0, per rad^2); one entry = all; empty = zero
  Eigen::VectorXd step_weights;    ///< diagonal of Wdu (>= 0, per rad^2); one entry = all; empty = zero

  /// sigma_i: standard deviation of a measured z entry (z units), one for all or one per entry; > 0.
  /// It scales every covariance (and is R of the Kalman filter); a run may bring its own.
  Eigen::VectorXd measurement_sd = Eigen::VectorXd::Constant(1, 1e-4);
  /// Standard deviation of each start-matrix entry, as a fraction of the start matrix's RMS entry (>= 0).
  double start_matrix_sd_fraction = 0.5;
  double forgetting_factor = 1.0;    ///< rls: lambda in (0, 1]
  /// kalman: random-walk standard deviation per run of each T entry, as a fraction of the RMS entry of the
  /// matrix the filter starts from, and of each z0 entry, as a fraction of the baseline's RMS z entry (>= 0).
  double process_sd_matrix_fraction = 0.02;
  double process_sd_z0_fraction = 0.02;

  double target_reduction_j = 0.99;  ///< in (0, 1); 0.99 of J is 0.9 of V
  int stall_iterations = 3;          ///< >= 1
  double stall_tolerance = 0.05;     ///< relative fall of the least J that counts as progress, in [0, 1)
  double divergence_factor = 4.0;    ///< > 1
  int max_iterations = 20;           ///< control runs, >= 1
  double rank_tolerance = 1e-10;     ///< of the single step (optimise.h)
  double identification_rank_tolerance = 1e-8;  ///< singular values of the regressor matrix, relative

  /// Checks the options against a model with `outputs` z entries (-1: size-independent checks only). The
  /// issue's path is the member's ({"max_amplitude_rad", "1"}; angles in rad with their unit, validation.h);
  /// its message names the setting, e.g. "forgetting_factor must be in (0, 1], got 1.5".
  rotor::Validation validate(int outputs = -1) const;
  /// False with validate()'s message.
  bool IsValid(int outputs, std::string* why) const;
  bool IsValid(std::string* why) const { return IsValid(-1, why); }
};

struct ControllerRun {
  Eigen::VectorXd u;     ///< commanded inputs (rad)
  Eigen::VectorXd z;     ///< measured vibration vector
  Eigen::VectorXd z_sd;  ///< its standard deviations, or empty (the options' measurement_sd)
  RunKind kind = RunKind::kControl;
};

/// The controller's estimate of the model (per rad, as the sensitivity matrix).
struct ControllerEstimate {
  bool identified = false;
  Eigen::VectorXd z0;          ///< intercept (fixed: the anchor's z - T u)
  Eigen::MatrixXd t;           ///< dz/du, rows like z, columns like u (per rad)
  Eigen::MatrixXd t_sd;        ///< standard deviation of each entry of t
  Eigen::VectorXd z0_sd;
  /// Per z entry: covariance of [z0_i; T_i^T u_ref] (u_ref = 1 deg), (inputs + 1) square.
  std::vector<Eigen::MatrixXd> covariance;
};

struct ControllerStep {
  ProposalStatus status = ProposalStatus::kFailed;
  std::string message;
  bool usable() const { return status == ProposalStatus::kOk; }

  Eigen::VectorXd u;                 ///< proposed inputs (rad)
  Eigen::VectorXd predicted_z, predicted_z_sd;
  double predicted_j = 0;            ///< expected (z - zref)^T Wz (z - zref) at u, no measurement noise
  double predicted_j_sd = 0;
  bool amplitude_limited = false, step_limited = false;
};

class Controller {
 public:
  /// `baseline_z` is the measurement at u = 0 (its own standard deviations in `baseline_sd`, or empty).
  /// `start_matrix` (per rad, outputs x inputs) or an empty matrix to identify from perturbation runs.
  /// Throws std::invalid_argument for invalid options or sizes.
  Controller(ControllerOptions options, const Eigen::VectorXd& baseline_z, const Eigen::MatrixXd& start_matrix,
             const Eigen::VectorXd& baseline_sd = {});

  /// Adds a run: its commanded inputs, measured z and kind. Throws std::invalid_argument (and changes
  /// nothing) for a wrong size, a non-finite value or a second baseline.
  void add_run(const Eigen::VectorXd& u, const Eigen::VectorXd& z, RunKind kind, const Eigen::VectorXd& z_sd = {});

  ControllerStep next_input() const;
  /// The prediction at any u (rad) from the current estimate (fixed: anchored as next_input would).
  ControllerStep predict(const Eigen::VectorXd& u) const;
  LoopStatus status() const;
  ControllerEstimate estimate() const;

  const ControllerOptions& options() const { return options_; }
  const std::vector<ControllerRun>& runs() const { return runs_; }
  int control_runs() const { return control_runs_; }
  /// Measured J of the baseline and of each run (same order as runs()).
  double baseline_j() const { return j_.front(); }
  const std::vector<double>& measured_j() const { return j_; }

 private:
  Eigen::VectorXd regressor(const Eigen::VectorXd& u) const;
  Eigen::VectorXd row_sd(const ControllerRun& r) const;
  void refit(bool control_too);
  void recursive_update(const ControllerRun& r);
  void prediction(const Eigen::VectorXd& v, Eigen::VectorXd* zhat, Eigen::VectorXd* var,
                  std::vector<Eigen::MatrixXd>* quadratic) const;

  ControllerOptions options_;
  int m_ = 0, p_ = 0;
  Eigen::VectorXd wz_, wu_, wdu_, zref_;
  Eigen::MatrixXd start_;              // scaled (per u_ref), empty when none
  std::vector<Eigen::MatrixXd> prior_; // covariance of each row's T part (p x p), scaled
  std::vector<ControllerRun> runs_;
  std::vector<double> j_;
  int control_runs_ = 0;
  bool identified_ = false;
  Eigen::MatrixXd theta_;              // (p + 1) x m: column i = [z0_i; T_i^T u_ref]
  std::vector<Eigen::MatrixXd> p_cov_; // per row, (p + 1) square
  std::vector<Eigen::MatrixXd> q_;     // kalman process noise per row
};

}  // namespace cyclo::hhc
