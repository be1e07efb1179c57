#include "cyclo/hhc/controller.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "cyclo/hhc/optimise.h"
#include "cyclo/hhc/response.h"
#include "option_issues.h"

namespace cyclo::hhc {
namespace {

// Inputs enter the regressor per degree, so z0 and T entries are of one order and the covariances too.
constexpr double kInputRef = rotor::kRadPerDeg;

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

Eigen::VectorXd expand(const Eigen::VectorXd& v, Eigen::Index size, double fallback) {
  if (v.size() == 0) return Eigen::VectorXd::Constant(size, fallback);
  if (v.size() == 1) return Eigen::VectorXd::Constant(size, v[0]);
  return v;
}

double per_harmonic(const std::vector<double>& v, Eigen::Index h) { return v[v.size() == 1 ? 0 : h]; }

// Scales each harmonic's pair of d (a step or an input) back radially onto `limit`. True when any was.
bool clip_pairs(const std::vector<double>& limit, Eigen::VectorXd* d) {
  bool clipped = false;
  for (Eigen::Index h = 0; 2 * h < d->size(); ++h) {
    const double a = std::hypot((*d)[2 * h], (*d)[2 * h + 1]), lim = per_harmonic(limit, h);
    if (a > lim) {
      d->segment(2 * h, 2) *= lim / a;
      clipped = true;
    }
  }
  return clipped;
}

}  // namespace

const char* to_string(Identification i) {
  switch (i) {
    case Identification::kFixed: return "fixed";
    case Identification::kBatch: return "batch";
    case Identification::kRls: return "rls";
    case Identification::kKalman: return "kalman";
  }
  return "?";
}
const char* to_string(Update u) { return u == Update::kDeterministic ? "deterministic" : "cautious"; }
const char* to_string(RunKind k) {
  switch (k) {
    case RunKind::kBaseline: return "baseline";
    case RunKind::kPerturbation: return "perturbation";
    case RunKind::kControl: return "control";
  }
  return "?";
}
const char* to_string(LoopStatus s) {
  switch (s) {
    case LoopStatus::kRunning: return "running";
    case LoopStatus::kTargetReached: return "target_reached";
    case LoopStatus::kNoProgress: return "no_progress";
    case LoopStatus::kDiverged: return "diverged";
    case LoopStatus::kIterationLimit: return "iteration_limit";
    case LoopStatus::kCancelled: return "cancelled";
    case LoopStatus::kFailed: return "failed";
  }
  return "?";
}
const char* to_string(ProposalStatus s) {
  switch (s) {
    case ProposalStatus::kOk: return "ok";
    case ProposalStatus::kNeedsRuns: return "needs_runs";
    case ProposalStatus::kFailed: return "failed";
  }
  return "?";
}

rotor::Validation ControllerOptions::validate(int outputs) const {
  using namespace detail;
  if (auto v = validate_harmonics(harmonics)) return v;
  const auto nh = harmonics.size();
  const auto k = static_cast<Eigen::Index>(2 * nh);
  const std::string per = std::to_string(nh);
  if (auto v = one_or_per_harmonic("max_amplitude_rad", max_amplitude_rad.size(), nh,
                                   "max_amplitude: give one value, or one per harmonic (" + per + ")"))
    return v;
  if (auto v = positive_angles("max_amplitude_rad", max_amplitude_rad, "a maximum amplitude", "max_amplitude")) return v;
  if (!max_step_rad.empty())
    if (auto v = one_or_per_harmonic("max_step_rad", max_step_rad.size(), nh,
                                     "max_step: give one value, or one per harmonic (" + per + ")"))
      return v;
  if (auto v = positive_angles("max_step_rad", max_step_rad, "a largest step", "max_step")) return v;
  if (auto v = sized(reference_z, "reference_z", outputs, false)) return v;
  if (auto v = sized(output_weights, "output_weights", outputs, false)) return v;
  if (auto v = sized(input_weights, "input_weights", k, true)) return v;
  if (auto v = sized(step_weights, "step_weights", k, true)) return v;
  for (Eigen::Index i = 0; i < reference_z.size(); ++i)
    if (!std::isfinite(reference_z[i]))
      return FieldIssue{{"reference_z", std::to_string(i)}, "a finite number", num(reference_z[i]), "reference_z must be finite"};
  if (auto v = non_negative(output_weights, "output_weights", "a weight")) return v;
  if (auto v = non_negative(input_weights, "input_weights", "a weight", "1/rad^2")) return v;
  if (auto v = non_negative(step_weights, "step_weights", "a weight", "1/rad^2")) return v;
  if (measurement_sd.size() == 0)
    return FieldIssue{{"measurement_sd"}, "a standard deviation > 0 (z units)", "none",
                      "measurement_sd is needed (the standard deviation of a measured z entry)"};
  if (auto v = sized(measurement_sd, "measurement_sd", outputs, true)) return v;
  for (Eigen::Index i = 0; i < measurement_sd.size(); ++i)
    if (!(measurement_sd[i] > 0) || !std::isfinite(measurement_sd[i]))
      return FieldIssue{{"measurement_sd", std::to_string(i)}, "a number > 0 (a standard deviation, z units)",
                        num(measurement_sd[i]), "measurement_sd must be > 0, got " + num(measurement_sd[i])};
  const auto finite_non_negative = [](double x) { return x >= 0 && std::isfinite(x); };
  if (auto v = setting(finite_non_negative(start_matrix_sd_fraction), "start_matrix_sd_fraction",
                       "a number >= 0 (a fraction of the RMS entry)", start_matrix_sd_fraction, ">= 0"))
    return v;
  if (auto v = setting(forgetting_factor > 0 && forgetting_factor <= 1, "forgetting_factor", "a number in (0, 1]",
                       forgetting_factor, "in (0, 1]"))
    return v;
  if (auto v = setting(finite_non_negative(process_sd_matrix_fraction), "process_sd_matrix_fraction",
                       "a number >= 0 (a fraction of the RMS entry)", process_sd_matrix_fraction, ">= 0"))
    return v;
  if (auto v = setting(finite_non_negative(process_sd_z0_fraction), "process_sd_z0_fraction",
                       "a number >= 0 (a fraction of the RMS entry)", process_sd_z0_fraction, ">= 0"))
    return v;
  if (auto v = setting(target_reduction_j > 0 && target_reduction_j < 1, "target_reduction_j", "a number in (0, 1)",
                       target_reduction_j, "in (0, 1)"))
    return v;
  if (auto v = setting(stall_iterations >= 1, "stall_iterations", "an integer >= 1 (control runs)", stall_iterations, ">= 1"))
    return v;
  if (auto v = setting(stall_tolerance >= 0 && stall_tolerance < 1, "stall_tolerance", "a number in [0, 1)",
                       stall_tolerance, "in [0, 1)"))
    return v;
  if (auto v = setting(divergence_factor > 1 && std::isfinite(divergence_factor), "divergence_factor", "a number > 1",
                       divergence_factor, "> 1"))
    return v;
  if (auto v = setting(max_iterations >= 1, "max_iterations", "an integer >= 1 (control runs)", max_iterations, ">= 1"))
    return v;
  if (auto v = setting(rank_tolerance >= 0 && rank_tolerance < 1, "rank_tolerance", "a number in [0, 1)", rank_tolerance,
                       "in [0, 1)"))
    return v;
  if (auto v = setting(identification_rank_tolerance >= 0 && identification_rank_tolerance < 1,
                       "identification_rank_tolerance", "a number in [0, 1)", identification_rank_tolerance, "in [0, 1)"))
    return v;
  return std::nullopt;
}

bool ControllerOptions::IsValid(int outputs, std::string* why) const {
  const rotor::Validation v = validate(outputs);
  if (v && why) *why = v->message;
  return !v;
}

Controller::Controller(ControllerOptions options, const Eigen::VectorXd& baseline_z, const Eigen::MatrixXd& start_matrix,
                       const Eigen::VectorXd& baseline_sd)
    : options_(std::move(options)) {
  m_ = static_cast<int>(baseline_z.size());
  std::string why;
  if (m_ < 1) throw std::invalid_argument("the baseline z is empty");
  if (!options_.IsValid(m_, &why)) throw std::invalid_argument(why);
  p_ = static_cast<int>(2 * options_.harmonics.size());
  if (!baseline_z.allFinite()) throw std::invalid_argument("the baseline z has a value that is not finite");
  if (start_matrix.size() != 0 && (start_matrix.rows() != m_ || start_matrix.cols() != p_))
    throw std::invalid_argument("the start matrix must be " + std::to_string(m_) + " x " + std::to_string(p_) +
                                ", got " + std::to_string(start_matrix.rows()) + " x " +
                                std::to_string(start_matrix.cols()));
  if (start_matrix.size() != 0 && !start_matrix.allFinite())
    throw std::invalid_argument("the start matrix has a value that is not finite");
  wz_ = expand(options_.output_weights, m_, 1.0);
  wu_ = expand(options_.input_weights, p_, 0.0) * (kInputRef * kInputRef);
  wdu_ = expand(options_.step_weights, p_, 0.0) * (kInputRef * kInputRef);
  zref_ = options_.reference_z.size() ? options_.reference_z : Eigen::VectorXd::Zero(m_);

  ControllerRun base{Eigen::VectorXd::Zero(p_), baseline_z, baseline_sd, RunKind::kBaseline};
  const Eigen::VectorXd sd = row_sd(base);  // validates baseline_sd
  runs_.push_back(base);
  const Eigen::VectorXd r0 = baseline_z - zref_;
  j_.push_back(r0.dot(wz_.cwiseProduct(r0)));

  const int d = p_ + 1;
  theta_ = Eigen::MatrixXd::Zero(d, m_);
  p_cov_.assign(m_, Eigen::MatrixXd::Zero(d, d));
  if (start_matrix.size() != 0) {
    start_ = start_matrix * kInputRef;
    const double rms = start_.norm() / std::sqrt(double(m_) * p_);
    const double s = options_.start_matrix_sd_fraction * rms;
    prior_.assign(m_, Eigen::MatrixXd::Identity(p_, p_) * (s * s));
    theta_.row(0) = baseline_z.transpose();
    theta_.bottomRows(p_) = start_.transpose();
    for (int i = 0; i < m_; ++i) {
      p_cov_[i](0, 0) = sd[i] * sd[i];
      p_cov_[i].bottomRightCorner(p_, p_) = prior_[i];
    }
    identified_ = true;
  }
}

Eigen::VectorXd Controller::regressor(const Eigen::VectorXd& u) const {
  Eigen::VectorXd phi(p_ + 1);
  phi[0] = 1.0;
  phi.tail(p_) = u / kInputRef;
  return phi;
}

Eigen::VectorXd Controller::row_sd(const ControllerRun& r) const {
  if (r.z_sd.size() == 0) return expand(options_.measurement_sd, m_, 0.0);
  if (r.z_sd.size() != m_)
    throw std::invalid_argument("a run's z standard deviations need " + std::to_string(m_) + " entries, got " +
                                std::to_string(r.z_sd.size()));
  if (!((r.z_sd.array() > 0).all() && r.z_sd.allFinite()))
    throw std::invalid_argument("a run's z standard deviations must be > 0");
  return r.z_sd;
}

void Controller::add_run(const Eigen::VectorXd& u, const Eigen::VectorXd& z, RunKind kind, const Eigen::VectorXd& z_sd) {
  if (kind == RunKind::kBaseline) throw std::invalid_argument("the baseline is given once, to the constructor");
  if (u.size() != p_)
    throw std::invalid_argument("a run needs " + std::to_string(p_) + " inputs, got " + std::to_string(u.size()));
  if (z.size() != m_)
    throw std::invalid_argument("a run needs " + std::to_string(m_) + " z entries, got " + std::to_string(z.size()));
  if (!u.allFinite() || !z.allFinite()) throw std::invalid_argument("a run has a value that is not finite");
  ControllerRun run{u, z, z_sd, kind};
  row_sd(run);  // validates z_sd before anything changes
  runs_.push_back(run);
  const Eigen::VectorXd r = z - zref_;
  j_.push_back(r.dot(wz_.cwiseProduct(r)));
  if (kind == RunKind::kControl) ++control_runs_;
  switch (options_.identification) {
    case Identification::kFixed:
      if (start_.size() == 0 && kind != RunKind::kControl) refit(false);
      break;
    case Identification::kBatch:
      refit(true);
      break;
    case Identification::kRls:
    case Identification::kKalman:
      if (identified_) recursive_update(runs_.back());
      else refit(true);
      break;
  }
}

void Controller::refit(bool control_too) {
  const int d = p_ + 1;
  std::vector<const ControllerRun*> use;
  for (const auto& r : runs_)
    if (control_too || r.kind != RunKind::kControl) use.push_back(&r);
  const auto n = static_cast<Eigen::Index>(use.size());
  Eigen::MatrixXd phi(n, d), z(n, m_);
  for (Eigen::Index k = 0; k < n; ++k) {
    phi.row(k) = regressor(use[k]->u).transpose();
    z.row(k) = use[k]->z.transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(phi, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& s = svd.singularValues();
  Eigen::Index rank = 0;
  for (Eigen::Index j = 0; j < s.size(); ++j)
    if (s[j] > options_.identification_rank_tolerance * s[0] && s[j] > 0) ++rank;
  const bool prior = start_.size() != 0;
  if (rank < d && !prior) {
    identified_ = false;
    return;
  }
  Eigen::MatrixXd x0 = Eigen::MatrixXd::Zero(d, m_);
  if (prior) x0.bottomRows(p_) = start_.transpose();
  const Eigen::MatrixXd ur = svd.matrixU().leftCols(rank), vr = svd.matrixV().leftCols(rank);
  const Eigen::VectorXd inv = s.head(rank).cwiseInverse();
  // Least-squares correction of minimum norm: directions no run excites keep the start matrix.
  theta_ = x0 + vr * inv.asDiagonal() * ur.transpose() * (z - phi * x0);
  const Eigen::MatrixXd info_inv = vr * inv.cwiseAbs2().asDiagonal() * vr.transpose();
  const Eigen::MatrixXd null = Eigen::MatrixXd::Identity(d, d) - vr * vr.transpose();
  const Eigen::VectorXd sd = expand(options_.measurement_sd, m_, 0.0);
  for (int i = 0; i < m_; ++i) {
    p_cov_[i] = info_inv * (sd[i] * sd[i]);
    if (prior && rank < d) {
      Eigen::MatrixXd pr = Eigen::MatrixXd::Zero(d, d);
      pr.bottomRightCorner(p_, p_) = prior_[i];
      p_cov_[i] += null * pr * null;
    }
  }
  identified_ = true;
}

void Controller::recursive_update(const ControllerRun& run) {
  const int d = p_ + 1;
  if (options_.identification == Identification::kKalman && q_.empty()) {
    // Process noise, fixed once from the matrix the filter starts from and the baseline.
    const double rms_t = theta_.bottomRows(p_).norm() / std::sqrt(double(m_) * p_);
    const double rms_z = runs_.front().z.norm() / std::sqrt(double(m_));
    Eigen::VectorXd q(d);
    q[0] = std::pow(options_.process_sd_z0_fraction * rms_z, 2);
    q.tail(p_).setConstant(std::pow(options_.process_sd_matrix_fraction * rms_t, 2));
    q_.assign(m_, Eigen::MatrixXd(q.asDiagonal()));
  }
  const Eigen::VectorXd phi = regressor(run.u), sd = row_sd(run);
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(d, d);
  for (int i = 0; i < m_; ++i) {
    Eigen::MatrixXd& p = p_cov_[i];
    const double r = sd[i] * sd[i];
    const double e = run.z[i] - phi.dot(theta_.col(i));
    if (options_.identification == Identification::kRls) {
      const double lambda = options_.forgetting_factor;
      const Eigen::VectorXd pphi = p * phi;
      const double s = lambda * r + phi.dot(pphi);
      const Eigen::VectorXd k = pphi / s;
      theta_.col(i) += k * e;
      p = (p - k * pphi.transpose()) / lambda;
    } else {
      const Eigen::MatrixXd mm = p + q_[i];
      const Eigen::VectorXd mphi = mm * phi;
      const double s = phi.dot(mphi) + r;
      const Eigen::VectorXd k = mphi / s;
      theta_.col(i) += k * e;
      const Eigen::MatrixXd a = eye - k * phi.transpose();
      p = a * mm * a.transpose() + r * k * k.transpose();
    }
    p = 0.5 * (p + p.transpose()).eval();
  }
}

void Controller::prediction(const Eigen::VectorXd& v, Eigen::VectorXd* zhat, Eigen::VectorXd* var,
                            std::vector<Eigen::MatrixXd>* quadratic) const {
  const int d = p_ + 1;
  const Eigen::MatrixXd b = theta_.bottomRows(p_).transpose();  // m x p, per u_ref
  const ControllerRun* anchor = nullptr;
  if (options_.identification == Identification::kFixed)
    for (auto it = runs_.rbegin(); it != runs_.rend(); ++it)
      if (it->kind == RunKind::kControl) { anchor = &*it; break; }
  Eigen::VectorXd phi(d);
  phi[0] = 1.0;
  phi.tail(p_) = v;
  quadratic->assign(m_, Eigen::MatrixXd::Zero(d, d));
  if (anchor) {
    const Eigen::VectorXd vk = anchor->u / kInputRef, sd = row_sd(*anchor);
    *zhat = anchor->z + b * (v - vk);
    for (int i = 0; i < m_; ++i) {
      const Eigen::MatrixXd pt = p_cov_[i].bottomRightCorner(p_, p_);
      auto& q = (*quadratic)[i];
      q(0, 0) = sd[i] * sd[i] + vk.dot(pt * vk);
      q.block(0, 1, 1, p_) = -(pt * vk).transpose();
      q.block(1, 0, p_, 1) = -(pt * vk);
      q.bottomRightCorner(p_, p_) = pt;
    }
  } else {
    *zhat = theta_.transpose() * phi;
    for (int i = 0; i < m_; ++i) {
      (*quadratic)[i] = p_cov_[i];
      if (!q_.empty()) (*quadratic)[i] += q_[i];  // the next run follows one random-walk step
    }
  }
  var->resize(m_);
  for (int i = 0; i < m_; ++i) (*var)[i] = std::max(0.0, phi.dot((*quadratic)[i] * phi));
}

ControllerStep Controller::predict(const Eigen::VectorXd& u) const {
  ControllerStep s;
  if (u.size() != p_) throw std::invalid_argument("predict needs " + std::to_string(p_) + " inputs");
  if (!identified_) {
    s.status = ProposalStatus::kNeedsRuns;
    s.message = "the runs do not yet determine the model: a baseline and one independent run per input (" +
                std::to_string(p_) + ") are needed";
    return s;
  }
  Eigen::VectorXd zhat, var;
  std::vector<Eigen::MatrixXd> quad;
  prediction(u / kInputRef, &zhat, &var, &quad);
  s.u = u;
  s.predicted_z = zhat;
  s.predicted_z_sd = var.cwiseSqrt();
  const Eigen::VectorXd r = zhat - zref_;
  s.predicted_j = r.dot(wz_.cwiseProduct(r)) + wz_.dot(var);
  double v2 = 0;
  for (int i = 0; i < m_; ++i) v2 += wz_[i] * wz_[i] * (2 * var[i] * var[i] + 4 * r[i] * r[i] * var[i]);
  s.predicted_j_sd = std::sqrt(v2);
  const bool ok = zhat.allFinite() && std::isfinite(s.predicted_j) && std::isfinite(s.predicted_j_sd);
  s.status = ok ? ProposalStatus::kOk : ProposalStatus::kFailed;
  if (!ok) s.message = "the estimate is not finite";
  return s;
}

ControllerStep Controller::next_input() const {
  if (!identified_) return predict(Eigen::VectorXd::Zero(p_));
  const int d = p_ + 1;
  // u_k: the latest control run's inputs (zero before the first).
  Eigen::VectorXd uk = Eigen::VectorXd::Zero(p_);
  for (auto it = runs_.rbegin(); it != runs_.rend(); ++it)
    if (it->kind == RunKind::kControl) { uk = it->u; break; }
  const Eigen::VectorXd vk = uk / kInputRef;
  // zhat(v) = a + B v, and the variance's quadratic form, from the prediction at v = 0.
  Eigen::VectorXd a, var;
  std::vector<Eigen::MatrixXd> quad;
  prediction(Eigen::VectorXd::Zero(p_), &a, &var, &quad);
  const Eigen::MatrixXd b = theta_.bottomRows(p_).transpose();

  const bool cautious = options_.update == Update::kCautious;
  const bool stepw = (wdu_.array() > 0).any();
  const Eigen::Index rows = m_ + (cautious ? d : 0) + (stepw ? p_ : 0);
  Eigen::MatrixXd t(rows, p_);
  Eigen::VectorXd z0(rows), zr = Eigen::VectorXd::Zero(rows), w(rows);
  t.topRows(m_) = b;
  z0.head(m_) = a;
  zr.head(m_) = zref_;
  w.head(m_) = wz_;
  Eigen::Index at = m_;
  if (cautious) {
    Eigen::MatrixXd sm = Eigen::MatrixXd::Zero(d, d);
    for (int i = 0; i < m_; ++i) sm += wz_[i] * quad[i];
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (sm + sm.transpose()));
    const Eigen::MatrixXd lt =
        (eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal()).transpose();
    t.middleRows(at, d) = lt.rightCols(p_);  // |L^T phi|^2 = phi^T S phi, phi = [1; v]
    z0.segment(at, d) = lt.col(0);
    w.segment(at, d).setOnes();
    at += d;
  }
  if (stepw) {
    t.middleRows(at, p_) = Eigen::MatrixXd::Identity(p_, p_);
    z0.segment(at, p_) = -vk;
    w.segment(at, p_) = wdu_;
  }
  const Eigen::VectorXd v = single_step_inputs(t, z0, zr, w, wu_, options_.rank_tolerance);
  Eigen::VectorXd u = v * kInputRef;
  if (!u.allFinite()) {
    ControllerStep s;
    s.status = ProposalStatus::kFailed;
    s.message = "the proposed inputs are not finite";
    return s;
  }
  bool step_limited = false;
  if (!options_.max_step_rad.empty()) {
    Eigen::VectorXd du = u - uk;
    step_limited = clip_pairs(options_.max_step_rad, &du);
    u = uk + du;
  }
  const bool amp_limited = clip_pairs(options_.max_amplitude_rad, &u);
  ControllerStep s = predict(u);
  s.step_limited = step_limited;
  s.amplitude_limited = amp_limited;
  if (s.usable()) {
    s.message = std::string(to_string(options_.update)) + " update on the " + to_string(options_.identification) +
                " estimate";
    if (step_limited) s.message += "; the step was scaled back to its limit";
    if (amp_limited) s.message += "; the amplitude was scaled back to its limit";
  }
  return s;
}

LoopStatus Controller::status() const {
  if (control_runs_ == 0) return LoopStatus::kRunning;
  const double jb = j_.front();
  std::vector<double> seq = {jb};
  for (std::size_t k = 1; k < runs_.size(); ++k)
    if (runs_[k].kind == RunKind::kControl) seq.push_back(j_[k]);
  const double last = seq.back();
  if (last <= (1.0 - options_.target_reduction_j) * jb) return LoopStatus::kTargetReached;
  if (last > options_.divergence_factor * jb) return LoopStatus::kDiverged;
  const auto n = static_cast<int>(seq.size()) - 1, st = options_.stall_iterations;
  if (n >= st) {
    const double before = *std::min_element(seq.begin(), seq.begin() + (n - st + 1));
    const double recent = *std::min_element(seq.begin() + (n - st + 1), seq.end());
    if (recent > (1.0 - options_.stall_tolerance) * before) return LoopStatus::kNoProgress;
  }
  if (n >= options_.max_iterations) return LoopStatus::kIterationLimit;
  return LoopStatus::kRunning;
}

ControllerEstimate Controller::estimate() const {
  ControllerEstimate e;
  e.identified = identified_;
  if (!identified_) return e;
  e.t = theta_.bottomRows(p_).transpose() / kInputRef;
  e.z0 = theta_.row(0).transpose();
  if (options_.identification == Identification::kFixed)
    for (auto it = runs_.rbegin(); it != runs_.rend(); ++it)
      if (it->kind == RunKind::kControl) { e.z0 = it->z - e.t * it->u; break; }
  e.t_sd.resize(m_, p_);
  e.z0_sd.resize(m_);
  for (int i = 0; i < m_; ++i) {
    const Eigen::VectorXd dg = p_cov_[i].diagonal().cwiseMax(0.0).cwiseSqrt();
    e.z0_sd[i] = dg[0];
    e.t_sd.row(i) = dg.tail(p_).transpose() / kInputRef;
  }
  e.covariance = p_cov_;
  return e;
}

}  // namespace cyclo::hhc
