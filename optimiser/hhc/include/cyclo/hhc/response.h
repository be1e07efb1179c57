// The response of a rotor to higher harmonic pitch inputs, as the HHC optimiser sees it (MODEL.md 8).
//
// The optimiser works on an abstract ResponseModel: inputs u -> vibration vector z plus the mean
// performance the constraints need, with optional exact derivatives. RotorResponse is the real rotor
// (blade-element model, uniform inflow); LinearResponse is an exactly linear stand-in z = z0 + T u
// used to check that the single step lands on the optimum and that the nonlinear solvers agree.
//
// Inputs are ordered per harmonic, sine then cosine, in radians:
//
//   u = [theta_{n1,s}, theta_{n1,c}, theta_{n2,s}, theta_{n2,c}, ...]
//
//   rotor::RotorModel model(c);
//   hhc::RotorResponse response(model, {3, 5});        // four inputs
//   hhc::Jacobian jac;
//   hhc::Evaluation e = response.Evaluate(Eigen::VectorXd::Zero(4), &jac);   // jac.z = dz/du
//
// Exact derivatives (RotorResponse): the inflow model's state x (m unknowns; uniform inflow: m = 2,
// (V_i, direction)) is a fixed point x = g(x, u). The fixed point is solved in double; then forward-mode
// passes (rotor::Jet) seeded on x and u give g_x (m x m), g_u (m x k), z_x, z_u, and by the implicit
// function theorem
//
//   dx/du = (I - g_x)^-1 g_u,     dz/du = z_u + z_x dx/du
//
// (likewise thrust, power and power loading). This is exact up to the fixed-point tolerance. The m + k
// directions [x_1..x_m, u_1..u_k] are carried in chunks of the Jet sizes 4, 8, 16 and 34: one pass for
// up to 34 directions (uniform inflow and 16 harmonics: 2 + 32), several for more (a 72-unknown inflow
// with 2 inputs: 34 + 34 + 6). Every pass is one revolution. With a double-only model (ScalarSupport::
// kDoubleOnly) exact derivatives are unavailable: Evaluate with a Jacobian throws
// rotor::UnsupportedScalarError before it evaluates anything; exact_derivatives() says so beforehand,
// and compute_sensitivity() and optimise() then use finite differences and state why in their result.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cyclo/rotor/model.h"
#include "cyclo/rotor/validation.h"

namespace cyclo::hhc {

/// A list of input harmonics: non-empty, each >= 1, none twice. The path is {"harmonics"} or
/// {"harmonics", "<index>"} (cyclo/rotor/validation.h).
rotor::Validation validate_harmonics(const std::vector<int>& harmonics);
/// False with validate_harmonics' message.
bool valid_harmonics(const std::vector<int>& harmonics, std::string* why);

/// Thrown before a model evaluation a Budget does not allow. optimise(), compute_sensitivity() and
/// run_sweep() let it through unchanged (a solver never turns it into a Status): the caller decides what the
/// stopped work means (an error for a request, a failed or cancelled job).
class Interrupted : public std::runtime_error {
 public:
  enum class Reason { kDeadline, kEvaluations, kCancelled };
  Interrupted(Reason reason, long evaluations);
  const Reason reason;
  const long evaluations;  ///< model evaluations charged when it stopped
};

/// Bounds on the model work behind one answer: a deadline, a number of model evaluations, a cancellation
/// test (for instance: the client has gone away). Shared by every thread doing that work; RotorResponse
/// charges it before each evaluation (Options::budget), run_sweep through its responses.
///
///   hhc::Budget b;
///   b.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
///   b.max_evaluations = 5000;
///   hhc::RotorResponse response(model, {3}, {.budget = &b});   // Evaluate throws Interrupted past either
class Budget {
 public:
  std::optional<std::chrono::steady_clock::time_point> deadline;
  long max_evaluations = 0;            ///< 0: no limit
  std::function<bool()> cancelled;     ///< may be empty; called from any thread doing the work

  /// Counts one evaluation; throws Interrupted when it is not allowed.
  void charge() const;
  /// Throws Interrupted when the deadline has passed or cancelled() says so (counts nothing).
  void check() const;
  long used() const { return used_.load(); }

 private:
  mutable std::atomic<long> used_{0};
};

/// Value of the response at one input vector.
struct Evaluation {
  Eigen::VectorXd z;                  ///< vibration vector (MODEL 7), C_T units
  double thrust_n = 0.0;              ///< |mean hub force|
  double power_w = 0.0;               ///< shaft power, end plates included when the model has them
  double power_loading_n_per_w = 0.0; ///< thrust / power
  double peak_pitch_rad = 0.0;        ///< max over psi of theta_s (when the model computes extrema)
  double trough_pitch_rad = 0.0;      ///< min over psi of theta_s
  bool converged = true;              ///< the inflow fixed point met its tolerance
};

/// Derivatives with respect to u (per radian of input).
struct Jacobian {
  Eigen::MatrixXd z;  ///< dz/du: one row per z entry, one column per input
  Eigen::RowVectorXd thrust_n, power_w, power_loading_n_per_w, peak_pitch_rad, trough_pitch_rad;
};

/// Work counters (monotone; thread-safe).
struct Counters {
  long solves = 0;             ///< converged model evaluations (inflow fixed point solved)
  long derivative_passes = 0;  ///< forward-mode passes giving exact derivatives
  long revolutions = 0;        ///< blade-element revolutions computed in all, both kinds
};

class ResponseModel {
 public:
  virtual ~ResponseModel() = default;
  virtual int input_count() const = 0;
  virtual int output_count() const = 0;
  /// The harmonic of each input pair (input_count() / 2 entries).
  virtual std::vector<int> harmonics() const = 0;
  virtual std::vector<std::string> output_labels() const = 0;
  /// Response at u. When `jacobian` is non-null it receives exact derivatives at u.
  /// Must be safe to call concurrently from several threads.
  virtual Evaluation Evaluate(const Eigen::VectorXd& u, Jacobian* jacobian) const = 0;
  virtual Counters counters() const = 0;
  /// True when Evaluate can give exact derivatives; otherwise false with the reason in `why` (the
  /// sensitivity and the optimisers then fall back to finite differences and say so).
  virtual bool exact_derivatives(std::string* why) const {
    (void)why;
    return true;
  }
};

/// The rotor blade-element model seen through its harmonic inputs, added on top of the case's own
/// schedule (the case's `harmonics` stay part of the baseline).
class RotorResponse final : public ResponseModel {
 public:
  struct Options {
    /// Start each inflow fixed point from the baseline's converged inflow (same convergence test). The
    /// constructor solves that baseline (one evaluation) only when this is set.
    bool warm_start = true;
    /// Locate the pitch peak and trough at every evaluation (needed only for a pitch constraint).
    bool pitch_extrema = true;
    /// Charged before every evaluation (the baseline solve included); null: unbounded. Must outlive this.
    const Budget* budget = nullptr;
  };

  /// `model` must outlive this object. Harmonics must be >= 1 and distinct.
  RotorResponse(const rotor::RotorModel& model, std::vector<int> harmonics, Options options);
  RotorResponse(const rotor::RotorModel& model, std::vector<int> harmonics)
      : RotorResponse(model, std::move(harmonics), Options{}) {}

  int input_count() const override { return 2 * static_cast<int>(harmonics_.size()); }
  int output_count() const override { return output_count_; }
  std::vector<int> harmonics() const override { return harmonics_; }
  std::vector<std::string> output_labels() const override { return model_.vibration_labels(); }
  Evaluation Evaluate(const Eigen::VectorXd& u, Jacobian* jacobian) const override;
  Counters counters() const override;
  /// False for a double-only model (rotor::RotorModel::supports_exact_derivatives), with the
  /// UnsupportedScalarError's message as the reason.
  bool exact_derivatives(std::string* why) const override;

  const rotor::RotorModel& model() const { return model_; }
  /// The full schedule's harmonic inputs for u: the case's own, then u's (same harmonic may repeat;
  /// the kinematics add them).
  std::vector<rotor::HarmonicInput> schedule(const Eigen::VectorXd& u) const;
  /// u's harmonic inputs alone.
  std::vector<rotor::HarmonicInput> inputs(const Eigen::VectorXd& u) const;
  /// The converged baseline inflow (u = 0), used for warm starts (default-constructed without them).
  const rotor::InflowState& baseline_inflow() const { return baseline_inflow_; }

 private:
  /// Derivatives of g (rows of g_d) and of [z, mean F_x, mean F_y, mean Q_z] (rows of f_d) along the
  /// directions first..first+count-1 of [x, u] (columns of the same index).
  template <int N>
  void derivative_pass(const Eigen::VectorXd& u, const std::vector<double>& x, int first, int count,
                       Eigen::MatrixXd* g_d, Eigen::MatrixXd* f_d) const;
  const rotor::RotorModel& model_;
  std::vector<int> harmonics_;
  Options options_;
  int output_count_ = 0;
  rotor::InflowState baseline_inflow_;
  mutable std::atomic<long> solves_{0}, passes_{0}, revolutions_{0};
};

/// An exactly linear stand-in: z = z0 + T u; thrust, power linear in u too (power loading is their
/// ratio); pitch extrema peak0 + p u, trough0 + q u.
class LinearResponse final : public ResponseModel {
 public:
  LinearResponse(std::vector<int> harmonics, Eigen::VectorXd z0, Eigen::MatrixXd t);

  double thrust0_n = 1.0, power0_w = 1.0, peak0_rad = 0.7, trough0_rad = -0.8;
  Eigen::RowVectorXd dthrust, dpower, dpeak, dtrough;  ///< zero unless set (sized input_count())

  int input_count() const override { return static_cast<int>(t_.cols()); }
  int output_count() const override { return static_cast<int>(t_.rows()); }
  std::vector<int> harmonics() const override { return harmonics_; }
  std::vector<std::string> output_labels() const override;
  Evaluation Evaluate(const Eigen::VectorXd& u, Jacobian* jacobian) const override;
  Counters counters() const override;

 private:
  std::vector<int> harmonics_;
  Eigen::VectorXd z0_;
  Eigen::MatrixXd t_;
  mutable std::atomic<long> solves_{0}, passes_{0};
};

/// Column labels for inputs: "3s", "3c", "5s", ...
std::vector<std::string> input_labels(const std::vector<int>& harmonics);

}  // namespace cyclo::hhc
