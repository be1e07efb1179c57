#include "cyclo/hhc/sensitivity.h"

#include <chrono>
#include <cstdio>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

namespace cyclo::hhc {
namespace {

Counters operator-(const Counters& a, const Counters& b) {
  return {a.solves - b.solves, a.derivative_passes - b.derivative_passes, a.revolutions - b.revolutions};
}

// Differences of every response quantity between two evaluations, divided by `step`.
void difference_column(const Evaluation& plus, const Evaluation& minus, double step, int col, Jacobian* j) {
  j->z.col(col) = (plus.z - minus.z) / step;
  j->thrust_n[col] = (plus.thrust_n - minus.thrust_n) / step;
  j->power_w[col] = (plus.power_w - minus.power_w) / step;
  j->power_loading_n_per_w[col] = (plus.power_loading_n_per_w - minus.power_loading_n_per_w) / step;
  j->peak_pitch_rad[col] = (plus.peak_pitch_rad - minus.peak_pitch_rad) / step;
  j->trough_pitch_rad[col] = (plus.trough_pitch_rad - minus.trough_pitch_rad) / step;
}

// Column i of the Jacobian at u0 by forward or central differences.
void column_at(const ResponseModel& model, const Eigen::VectorXd& u0, const Evaluation& at_u0, Scheme scheme,
               double h, int i, Jacobian* j) {
  Eigen::VectorXd up = u0;
  up[i] += h;
  const Evaluation plus = model.Evaluate(up, nullptr);
  if (scheme == Scheme::kForward) {
    difference_column(plus, at_u0, h, i, j);
  } else {
    Eigen::VectorXd um = u0;
    um[i] -= h;
    difference_column(plus, model.Evaluate(um, nullptr), 2.0 * h, i, j);
  }
}

}  // namespace

const char* to_string(Scheme s) {
  switch (s) {
    case Scheme::kForward: return "forward";
    case Scheme::kCentral: return "central";
    case Scheme::kExact: return "exact";
  }
  return "?";
}

rotor::Validation SensitivityOptions::validate() const {
  if (auto v = validate_harmonics(harmonics)) return v;
  // Whatever the scheme: exact asked of a model without derivatives falls back to differences with this step.
  if (!(perturbation_rad > 0.0) || !std::isfinite(perturbation_rad))
    return rotor::angle_issue({"perturbation_rad"}, "a number > 0 (a difference step)", perturbation_rad, "rad",
                              "the perturbation must be > 0");
  return std::nullopt;
}

bool SensitivityOptions::IsValid(std::string* why) const {
  const rotor::Validation v = validate();
  if (v && why) *why = v->message;
  return !v;
}

Eigen::MatrixXd sensitivity_at(const ResponseModel& model, const Eigen::VectorXd& u0, const Evaluation& at_u0,
                               Scheme scheme, double h, Jacobian* full) {
  const int k = model.input_count(), m = model.output_count();
  Jacobian j;
  if (scheme == Scheme::kExact) {
    model.Evaluate(u0, &j);
  } else {
    j.z.resize(m, k);
    j.thrust_n = j.power_w = j.power_loading_n_per_w = j.peak_pitch_rad = j.trough_pitch_rad =
        Eigen::RowVectorXd::Zero(k);
    for (int i = 0; i < k; ++i) column_at(model, u0, at_u0, scheme, h, i, &j);
  }
  Eigen::MatrixXd t = j.z;
  if (full) *full = std::move(j);
  return t;
}

SensitivitySummary compute_sensitivity(const ResponseModel& model, const SensitivityOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const Counters c0 = model.counters();
  SensitivitySummary s;
  s.scheme = o.scheme;
  std::string why;
  if (o.scheme == Scheme::kExact && !model.exact_derivatives(&why)) {
    s.scheme = Scheme::kForward;
    char step[32];
    std::snprintf(step, sizeof step, "%.6g", o.perturbation_rad * rotor::kDegPerRad);
    s.note = why + "; forward differences with a " + step + " deg perturbation instead";
  }
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(model.input_count());
  s.baseline = model.Evaluate(u0, nullptr);
  s.matrix = sensitivity_at(model, u0, s.baseline, s.scheme, o.perturbation_rad);
  s.rows = model.output_labels();
  s.columns = input_labels(model.harmonics());
  s.work = model.counters() - c0;
  s.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

Eigen::MatrixXd sensitivity_columns(const ResponseModel& model, const Evaluation& at_u0, Scheme scheme, double h,
                                    int first, int count) {
  const int k = model.input_count(), m = model.output_count();
  if (scheme == Scheme::kExact) throw std::invalid_argument("sensitivity columns are by differences, not exact");
  if (first < 0 || count < 0 || first + count > k)
    throw std::invalid_argument("sensitivity columns [" + std::to_string(first) + ", " + std::to_string(first + count) +
                                ") outside the " + std::to_string(k) + " inputs");
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(k);
  Jacobian j;
  j.z = Eigen::MatrixXd::Zero(m, k);
  j.thrust_n = j.power_w = j.power_loading_n_per_w = j.peak_pitch_rad = j.trough_pitch_rad = Eigen::RowVectorXd::Zero(k);
  for (int i = first; i < first + count; ++i) column_at(model, u0, at_u0, scheme, h, i, &j);
  return j.z.middleCols(first, count);
}

}  // namespace cyclo::hhc
