#include "cyclo/hhc/optimise.h"

#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "option_issues.h"
#include "problem.h"
#include "solvers.h"

namespace cyclo::hhc {
namespace {

using rotor::kDegPerRad;
using rotor::kRadPerDeg;

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

Counters operator-(const Counters& a, const Counters& b) {
  return {a.solves - b.solves, a.derivative_passes - b.derivative_passes, a.revolutions - b.revolutions};
}

Eigen::VectorXd expand(const Eigen::VectorXd& v, int size, double fallback) {
  if (v.size() == 0) return Eigen::VectorXd::Constant(size, fallback);
  if (v.size() == 1) return Eigen::VectorXd::Constant(size, v[0]);
  return v;
}

// Scales any harmonic whose amplitude exceeds its limit back onto the limit circle.
// Returns true when something was scaled.
bool clip_amplitudes(const std::vector<double>& amax_rad, double shrink, Eigen::VectorXd* u) {
  bool clipped = false;
  for (Eigen::Index h = 0; 2 * h < u->size(); ++h) {
    const double a = std::hypot((*u)[2 * h], (*u)[2 * h + 1]);
    const double lim = amax_rad[amax_rad.size() == 1 ? 0 : h] * shrink;
    if (a > lim) {
      (*u)[2 * h] *= lim / a, (*u)[2 * h + 1] *= lim / a;
      clipped = true;
    }
  }
  return clipped;
}

}  // namespace

const char* to_string(Method m) {
  switch (m) {
    case Method::kSingleStep: return "single_step";
    case Method::kIpopt: return "ipopt";
    case Method::kNlopt: return "nlopt";
  }
  return "?";
}
const char* to_string(NloptAlgorithm a) {
  switch (a) {
    case NloptAlgorithm::kCobyla: return "LN_COBYLA";
    case NloptAlgorithm::kSlsqp: return "LD_SLSQP";
    case NloptAlgorithm::kMma: return "LD_MMA";
    case NloptAlgorithm::kIsres: return "GN_ISRES";
  }
  return "?";
}
const char* to_string(StartPoint s) { return s == StartPoint::kZero ? "zero" : "single_step"; }
const char* to_string(Gradient g) { return g == Gradient::kExact ? "exact" : "finite_difference"; }
const char* to_string(Status s) {
  switch (s) {
    case Status::kConverged: return "converged";
    case Status::kIterationLimit: return "iteration_limit";
    case Status::kInfeasible: return "infeasible";
    case Status::kFailed: return "failed";
  }
  return "?";
}

rotor::Validation OptimisationOptions::validate(int outputs) const {
  using namespace detail;
  using rotor::angle_issue;
  using rotor::quote;
  if (auto v = validate_harmonics(harmonics)) return v;
  const auto nh = harmonics.size();
  if (auto v = one_or_per_harmonic("max_amplitude_rad", max_amplitude_rad.size(), nh,
                                   "give one maximum amplitude, or one per harmonic"))
    return v;
  if (auto v = positive_angles("max_amplitude_rad", max_amplitude_rad, "a maximum amplitude", "the maximum amplitude"))
    return v;
  if (auto v = sized(reference_z, "reference_z", outputs, false)) return v;
  if (auto v = sized(output_weights, "output_weights", outputs, false)) return v;
  if (auto v = non_negative(output_weights, "output_weights", "a weight")) return v;
  const auto k = static_cast<Eigen::Index>(2 * nh);
  if (auto v = sized(input_weights, "input_weights", k, true)) return v;
  if (auto v = non_negative(input_weights, "input_weights", "a weight", "1/rad^2")) return v;
  const auto ratio = [](const char* member, const std::optional<double>& r, const std::string& m) -> rotor::Validation {
    if (!r || *r >= 0) return std::nullopt;
    return FieldIssue{{"constraints", member}, "a number >= 0 (a ratio to the baseline)", quote(*r), m + " must be >= 0"};
  };
  if (auto v = ratio("min_thrust_ratio", constraints.min_thrust_ratio, "the minimum thrust ratio")) return v;
  if (auto v = ratio("min_power_loading_ratio", constraints.min_power_loading_ratio, "the minimum power-loading ratio"))
    return v;
  if (constraints.max_abs_pitch_rad && !(*constraints.max_abs_pitch_rad > 0))
    return angle_issue({"constraints", "max_abs_pitch_rad"}, "a number > 0 (a pitch angle)", *constraints.max_abs_pitch_rad,
                       "rad", "the maximum |pitch| must be > 0");
  if (!(tolerance > 0 && tolerance < 1))
    return FieldIssue{{"tolerance"}, "a number in (0, 1) (a relative tolerance)", quote(tolerance), "the tolerance must be in (0, 1)"};
  if (!(constraint_tolerance > 0 && constraint_tolerance < 1))
    return FieldIssue{{"constraint_tolerance"}, "a number in (0, 1) (a tolerance)", quote(constraint_tolerance),
                      "the constraint tolerance must be in (0, 1)"};
  if (max_iterations < 1)
    return FieldIssue{{"max_iterations"}, "an integer >= 1 (iterations)", std::to_string(max_iterations),
                      "the iteration limit must be >= 1"};
  if (max_evaluations < 1)
    return FieldIssue{{"max_evaluations"}, "an integer >= 1 (evaluations)", std::to_string(max_evaluations),
                      "the evaluation limit must be >= 1"};
  if (!(finite_difference_step_rad > 0) || !std::isfinite(finite_difference_step_rad))
    return angle_issue({"finite_difference_step_rad"}, "a number > 0 (a step)", finite_difference_step_rad, "rad",
                       "the finite-difference step must be > 0");
  if (!(single_step_perturbation_rad > 0) || !std::isfinite(single_step_perturbation_rad))
    return angle_issue({"single_step_perturbation_rad"}, "a number > 0 (a perturbation)", single_step_perturbation_rad,
                       "rad", "the single-step perturbation must be > 0");
  if (!(rank_tolerance >= 0 && rank_tolerance < 1))
    return FieldIssue{{"rank_tolerance"}, "a number in [0, 1) (a fraction of the largest singular value)",
                      quote(rank_tolerance), "the rank tolerance must be in [0, 1)"};
  return std::nullopt;
}

bool OptimisationOptions::IsValid(int outputs, std::string* why) const {
  const rotor::Validation v = validate(outputs);
  if (v && why) *why = v->message;
  return !v;
}

Eigen::VectorXd single_step_inputs(const Eigen::MatrixXd& t, const Eigen::VectorXd& z0, const Eigen::VectorXd& z_ref,
                                   const Eigen::VectorXd& wz, const Eigen::VectorXd& wu, double rank_tolerance,
                                   int* rank) {
  // Stack [Wz^1/2 T; Wu^1/2] u = [Wz^1/2 (z_ref - z0); 0]; the least-squares minimum-norm solution is
  // the Moore-Penrose answer u = T^+ z_e when Wz = I and Wu = 0.
  const auto m = t.rows(), k = t.cols();
  Eigen::MatrixXd a(m + k, k);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m + k);
  const Eigen::VectorXd sz = wz.cwiseSqrt();
  a.topRows(m) = sz.asDiagonal() * t;
  a.bottomRows(k) = Eigen::MatrixXd(wu.cwiseSqrt().asDiagonal());
  b.head(m) = sz.cwiseProduct(z_ref - z0);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& s = svd.singularValues();
  const double cut = s.size() ? s[0] * rank_tolerance : 0.0;
  Eigen::VectorXd ub = svd.matrixU().transpose() * b;
  int kept = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    const bool keep = s[i] > cut && s[i] > 0;
    ub[i] = keep ? ub[i] / s[i] : 0.0;
    kept += keep;
  }
  if (rank) *rank = kept;
  return svd.matrixV() * ub;
}

namespace internal {

Problem::Problem(const ResponseModel& model, const OptimisationOptions& o, const Evaluation& baseline)
    : model_(model), options_(o), baseline_(baseline), n_(model.input_count()) {
  const int nz = model.output_count();
  zref_ = o.reference_z.size() ? o.reference_z : Eigen::VectorXd::Zero(nz);
  wz_ = expand(o.output_weights, nz, 1.0);
  wu_ = expand(o.input_weights, n_, 0.0);
  lower_.resize(n_), upper_.resize(n_);
  for (int h = 0; h < n_ / 2; ++h) {
    const double a = o.max_amplitude_rad[o.max_amplitude_rad.size() == 1 ? 0 : h] * kDegPerRad;
    amax_deg_.push_back(a);
    lower_.segment(2 * h, 2).setConstant(-a);
    upper_.segment(2 * h, 2).setConstant(a);
    names_.push_back("amplitude_" + std::to_string(model.harmonics()[h]));
  }
  const auto& c = o.constraints;
  if ((thrust_ = c.min_thrust_ratio.has_value())) names_.push_back("min_thrust_ratio");
  if ((loading_ = c.min_power_loading_ratio.has_value())) names_.push_back("min_power_loading_ratio");
  if ((pitch_ = c.max_abs_pitch_rad.has_value())) names_.push_back("max_peak_pitch"), names_.push_back("max_trough_pitch");
  const double j0 = objective(baseline, Eigen::VectorXd::Zero(n_));
  scale_ = j0 > 0 ? j0 : 1.0;
}

double Problem::residual(const Eigen::VectorXd& z) const {
  const Eigen::VectorXd r = zref_ - z;
  return r.dot(wz_.cwiseProduct(r));
}

double Problem::objective(const Evaluation& e, const Eigen::VectorXd& u) const {
  return residual(e.z) + u.dot(wu_.cwiseProduct(u));
}

void Problem::constraints(const Evaluation& e, const Eigen::VectorXd& x, Eigen::VectorXd* c) const {
  c->resize(m());
  int i = 0;
  for (int h = 0; h < n_ / 2; ++h, ++i) {
    (*c)[i] = (x[2 * h] * x[2 * h] + x[2 * h + 1] * x[2 * h + 1]) / (amax_deg_[h] * amax_deg_[h]) - 1.0;
  }
  const auto& k = options_.constraints;
  if (thrust_) (*c)[i++] = *k.min_thrust_ratio - e.thrust_n / baseline_.thrust_n;
  if (loading_) (*c)[i++] = *k.min_power_loading_ratio - e.power_loading_n_per_w / baseline_.power_loading_n_per_w;
  if (pitch_) {
    (*c)[i++] = e.peak_pitch_rad / *k.max_abs_pitch_rad - 1.0;
    (*c)[i++] = -e.trough_pitch_rad / *k.max_abs_pitch_rad - 1.0;
  }
}

const Problem::Point& Problem::at(const double* xp, bool derivatives) {
  const Eigen::Map<const Eigen::VectorXd> x(xp, n_);
  if (has_last_ && last_.x == x && (last_.has_derivatives || !derivatives)) return last_;
  if (interrupted_) std::rethrow_exception(interrupted_);  // a solver calling on after a stop
  Point p;
  p.x = x;
  const Eigen::VectorXd u = x * kRadPerDeg;
  try {
    if (!derivatives) {
      p.e = model_.Evaluate(u, nullptr);
    } else if (options_.gradient == Gradient::kExact) {
      p.e = model_.Evaluate(u, &p.jac);
    } else {
      p.e = model_.Evaluate(u, nullptr);
      sensitivity_at(model_, u, p.e, Scheme::kCentral, options_.finite_difference_step_rad, &p.jac);
    }
  } catch (const Interrupted&) {
    interrupted_ = std::current_exception();
    throw;
  }
  p.has_derivatives = derivatives;
  p.f = objective(p.e, u) / scale_;
  constraints(p.e, x, &p.c);
  p.violation = p.c.size() ? std::max(0.0, p.c.maxCoeff()) : 0.0;
  if (derivatives) {
    const double d = kRadPerDeg;
    const Eigen::VectorXd r = p.e.z - zref_;
    p.grad_f = (2.0 * p.jac.z.transpose() * wz_.cwiseProduct(r) + 2.0 * wu_.cwiseProduct(u)) * (d / scale_);
    p.jac_c = Eigen::MatrixXd::Zero(m(), n_);
    int i = 0;
    for (int h = 0; h < n_ / 2; ++h, ++i) {
      p.jac_c(i, 2 * h) = 2.0 * x[2 * h] / (amax_deg_[h] * amax_deg_[h]);
      p.jac_c(i, 2 * h + 1) = 2.0 * x[2 * h + 1] / (amax_deg_[h] * amax_deg_[h]);
    }
    const auto& k = options_.constraints;
    if (thrust_) p.jac_c.row(i++) = -p.jac.thrust_n * (d / baseline_.thrust_n);
    if (loading_) p.jac_c.row(i++) = -p.jac.power_loading_n_per_w * (d / baseline_.power_loading_n_per_w);
    if (pitch_) {
      p.jac_c.row(i++) = p.jac.peak_pitch_rad * (d / *k.max_abs_pitch_rad);
      p.jac_c.row(i++) = -p.jac.trough_pitch_rad * (d / *k.max_abs_pitch_rad);
    }
  }
  if (p.violation <= tolerance() && std::isfinite(p.f) && (!has_best_ || p.f < best_.f)) {
    best_ = p;
    has_best_ = true;
  }
  last_ = std::move(p);
  has_last_ = true;
  return last_;
}

Eigen::MatrixXd Problem::objective_hessian() const {
  const double d = kRadPerDeg;
  const Eigen::MatrixXd& t = last_.jac.z;
  Eigen::MatrixXd h = 2.0 * t.transpose() * wz_.asDiagonal() * t;
  h.diagonal() += 2.0 * wu_;
  return h * (d * d / scale_);
}

std::vector<ConstraintReport> Problem::report(const Evaluation& e, const Eigen::VectorXd& u) const {
  std::vector<ConstraintReport> out;
  const double tol = tolerance();
  for (int h = 0; h < n_ / 2; ++h) {
    const double a = std::hypot(u[2 * h], u[2 * h + 1]) * kDegPerRad;
    out.push_back({names_[h], a, amax_deg_[h], false, a <= amax_deg_[h] * (1.0 + tol)});
  }
  const auto& k = options_.constraints;
  if (thrust_) {
    const double r = e.thrust_n / baseline_.thrust_n;
    out.push_back({"min_thrust_ratio", r, *k.min_thrust_ratio, true, r >= *k.min_thrust_ratio - tol});
  }
  if (loading_) {
    const double r = e.power_loading_n_per_w / baseline_.power_loading_n_per_w;
    out.push_back({"min_power_loading_ratio", r, *k.min_power_loading_ratio, true, r >= *k.min_power_loading_ratio - tol});
  }
  if (pitch_) {
    const double p = std::max(std::abs(e.peak_pitch_rad), std::abs(e.trough_pitch_rad)) * kDegPerRad;
    const double lim = *k.max_abs_pitch_rad * kDegPerRad;
    out.push_back({"max_abs_pitch", p, lim, false, p <= lim * (1.0 + tol)});
  }
  return out;
}

}  // namespace internal

OptimisationSummary optimise(const ResponseModel& model, const OptimisationOptions& o) {
  std::string why;
  if (!o.IsValid(model.output_count(), &why)) throw std::invalid_argument(why);
  const bool step_exact = (o.method == Method::kSingleStep && o.single_step_scheme == Scheme::kExact);
  const bool uses_gradient = o.method == Method::kIpopt ||
                             (o.method == Method::kNlopt && (o.nlopt_algorithm == NloptAlgorithm::kSlsqp ||
                                                             o.nlopt_algorithm == NloptAlgorithm::kMma));
  const bool gradient_exact = o.method != Method::kSingleStep && o.gradient == Gradient::kExact &&
                              (uses_gradient || o.start == StartPoint::kSingleStep);
  std::string no_exact;
  if ((step_exact || gradient_exact) && !model.exact_derivatives(&no_exact)) {
    OptimisationOptions f = o;
    std::string instead;
    if (step_exact) {
      f.single_step_scheme = Scheme::kForward;
      instead = "a forward-difference sensitivity matrix";
    }
    if (gradient_exact) {
      f.gradient = Gradient::kFiniteDifference;
      instead = "central-difference gradients";
    }
    OptimisationSummary s = optimise(model, f);
    s.derivatives_note = no_exact + "; " + instead + " instead";
    s.message += " (" + s.derivatives_note + ")";
    return s;
  }
  if (model.harmonics() != o.harmonics) throw std::invalid_argument("the model's inputs are not the options' harmonics");
  const auto t0 = std::chrono::steady_clock::now();
  const Counters c0 = model.counters();
  const int k = model.input_count();
  OptimisationSummary s;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(k);

  // Baseline, and the single-step answer (also the optional start point of the nonlinear methods).
  const bool need_step = o.method == Method::kSingleStep || o.start == StartPoint::kSingleStep;
  const Scheme step_scheme = o.method == Method::kSingleStep ? o.single_step_scheme
                             : o.gradient == Gradient::kExact ? Scheme::kExact
                                                              : Scheme::kForward;
  Jacobian jac0;
  if (o.known_sensitivity &&
      (o.known_sensitivity->rows() != model.output_count() || o.known_sensitivity->cols() != k))
    throw std::invalid_argument("the known sensitivity matrix is not outputs x inputs of this model");
  s.baseline = o.known_baseline ? *o.known_baseline : model.Evaluate(zero, nullptr);
  if (o.constraints.min_thrust_ratio && !(s.baseline.thrust_n > 0))
    throw std::invalid_argument("a minimum thrust ratio needs a baseline with thrust (this one has none)");
  if (o.constraints.min_power_loading_ratio && !(s.baseline.power_loading_n_per_w > 0))
    throw std::invalid_argument("a minimum power-loading ratio needs a baseline with positive power loading");
  internal::Problem problem(model, o, s.baseline);
  const Eigen::VectorXd wz = expand(o.output_weights, model.output_count(), 1.0);
  const Eigen::VectorXd wu = expand(o.input_weights, k, 0.0);
  const Eigen::VectorXd zref = o.reference_z.size() ? o.reference_z : Eigen::VectorXd::Zero(model.output_count());
  Eigen::VectorXd u_step;
  if (need_step) {
    const double h = o.method == Method::kSingleStep ? o.single_step_perturbation_rad : o.finite_difference_step_rad;
    s.sensitivity = o.known_sensitivity ? *o.known_sensitivity : sensitivity_at(model, zero, s.baseline, step_scheme, h);
    u_step = single_step_inputs(s.sensitivity, s.baseline.z, zref, wz, wu, o.rank_tolerance);
  }

  if (o.method == Method::kSingleStep) {
    s.u = u_step;
    const bool clipped = clip_amplitudes(o.max_amplitude_rad, 1.0, &s.u);
    s.optimised = model.Evaluate(s.u, nullptr);
    s.predicted_z = s.baseline.z + s.sensitivity * s.u;
    s.predicted_residual = problem.residual(*s.predicted_z);
    s.iterations = 1;
    s.gradient = step_scheme == Scheme::kExact ? "exact" : "finite_difference";
    s.status = Status::kConverged;
    s.message = std::string("single step with the ") + to_string(step_scheme) + " sensitivity matrix";
    if (clipped) s.message += "; the amplitude was scaled back to its limit";
  } else {
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(k);
    if (o.start == StartPoint::kSingleStep) {
      Eigen::VectorXd u = u_step;
      clip_amplitudes(o.max_amplitude_rad, 0.999, &u);  // strictly inside for the interior point
      x0 = u * rotor::kDegPerRad;
    }
    internal::SolverResult r;
    try {
      r = o.method == Method::kIpopt ? internal::run_ipopt(problem, x0) : internal::run_nlopt(problem, x0);
    } catch (const Interrupted&) {
      throw;
    } catch (const std::exception& e) {
      r.status = Status::kFailed;
      r.message = std::string("solver error: ") + e.what();
      r.x = x0;
    }
    if (problem.interrupted()) std::rethrow_exception(problem.interrupted());
    s.iterations = r.iterations;
    s.gradient = o.method == Method::kNlopt && (o.nlopt_algorithm == NloptAlgorithm::kCobyla ||
                                                o.nlopt_algorithm == NloptAlgorithm::kIsres)
                     ? "none"
                     : to_string(o.gradient);
    s.status = r.status;
    s.message = r.message;
    // The returned point: the solver's own when feasible, else the best feasible point seen.
    const auto& fin = problem.at(r.x, false);
    internal::Problem::Point chosen = fin;
    if (fin.violation > problem.tolerance() && problem.has_best()) {
      chosen = problem.best();
    } else if (problem.has_best() && problem.best().f < fin.f && r.status != Status::kConverged) {
      chosen = problem.best();
    }
    s.u = chosen.x * rotor::kRadPerDeg;
    s.optimised = chosen.e;
    const bool feasible = chosen.violation <= problem.tolerance();
    if (!feasible && s.status != Status::kFailed) {
      s.status = Status::kInfeasible;
      s.message += (s.message.empty() ? "" : "; ") + std::string("no point satisfies every constraint");
    }
  }
  s.objective_baseline = problem.objective(s.baseline, zero);
  s.objective_optimised = problem.objective(s.optimised, s.u);
  s.residual_baseline = problem.residual(s.baseline.z);
  s.residual_optimised = problem.residual(s.optimised.z);
  s.constraints = problem.report(s.optimised, s.u);
  if (o.method == Method::kSingleStep) {
    for (const auto& c : s.constraints) {
      if (!c.satisfied && c.name.rfind("amplitude_", 0) != 0) {
        s.status = Status::kInfeasible;
        s.message += "; the re-run violates " + c.name + " (a single step does not enforce constraints: use ipopt or nlopt)";
      }
    }
  }
  if (!s.optimised.converged) s.message += "; warning: the inflow fixed point did not converge at the returned point";
  s.work = model.counters() - c0;
  s.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace cyclo::hhc
