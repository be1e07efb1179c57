#include "cyclo/hhc/response.h"

#include <Eigen/LU>
#include <cmath>
#include <set>
#include <stdexcept>

#include "cyclo/rotor/kinematics.h"

namespace cyclo::hhc {

rotor::Validation validate_harmonics(const std::vector<int>& harmonics) {
  using rotor::FieldIssue;
  if (harmonics.empty())
    return FieldIssue{{"harmonics"}, "at least one harmonic", "none", "at least one harmonic is needed"};
  std::set<int> seen;
  for (std::size_t i = 0; i < harmonics.size(); ++i) {
    const int n = harmonics[i];
    const std::string got = std::to_string(n);
    if (n < 1) return FieldIssue{{"harmonics", std::to_string(i)}, "an integer >= 1 (a harmonic)", got, "harmonics must be >= 1"};
    if (!seen.insert(n).second)
      return FieldIssue{{"harmonics", std::to_string(i)}, "each harmonic at most once", got + " (repeated)",
                        "harmonic " + got + " is listed twice", rotor::Violation::kInvalid};
  }
  return std::nullopt;
}

bool valid_harmonics(const std::vector<int>& harmonics, std::string* why) {
  const rotor::Validation v = validate_harmonics(harmonics);
  if (v && why) *why = v->message;
  return !v;
}
namespace {

// Outputs carried through the derivative pass besides z: mean F_x, mean F_y, mean Q_z.
constexpr int kMeanOutputs = 3;

}  // namespace

Interrupted::Interrupted(Reason r, long n)
    : std::runtime_error(r == Reason::kDeadline      ? "the deadline passed after " + std::to_string(n) + " model evaluations"
                         : r == Reason::kEvaluations ? "the budget of " + std::to_string(n) + " model evaluations is spent"
                                                     : "cancelled after " + std::to_string(n) + " model evaluations"),
      reason(r),
      evaluations(n) {}

void Budget::check() const {
  if (cancelled && cancelled()) throw Interrupted(Interrupted::Reason::kCancelled, used_.load());
  if (deadline && std::chrono::steady_clock::now() >= *deadline) throw Interrupted(Interrupted::Reason::kDeadline, used_.load());
}

void Budget::charge() const {
  check();
  const long n = used_.fetch_add(1) + 1;
  if (max_evaluations > 0 && n > max_evaluations) throw Interrupted(Interrupted::Reason::kEvaluations, max_evaluations);
}

std::vector<std::string> input_labels(const std::vector<int>& harmonics) {
  std::vector<std::string> out;
  for (int n : harmonics) {
    out.push_back(std::to_string(n) + "s");
    out.push_back(std::to_string(n) + "c");
  }
  return out;
}

RotorResponse::RotorResponse(const rotor::RotorModel& model, std::vector<int> harmonics, Options options)
    : model_(model), harmonics_(std::move(harmonics)), options_(options) {
  std::set<int> seen;
  for (int n : harmonics_) {
    if (n < 1) throw std::invalid_argument("HHC harmonics must be >= 1, got " + std::to_string(n));
    if (!seen.insert(n).second) throw std::invalid_argument("HHC harmonic " + std::to_string(n) + " given twice");
  }
  output_count_ = static_cast<int>(model_.vibration_labels().size());
  if (!options_.warm_start) return;  // the baseline inflow serves only as the warm starts' start
  if (options_.budget) options_.budget->charge();
  const auto& c = model_.performance_case();
  const auto kin = model_.kinematics<double>(c.harmonics);
  baseline_inflow_ = model_.solve_inflow(kin, nullptr);
  revolutions_ += baseline_inflow_.iterations;
  ++solves_;
}

std::vector<rotor::HarmonicInput> RotorResponse::inputs(const Eigen::VectorXd& u) const {
  std::vector<rotor::HarmonicInput> h;
  for (std::size_t k = 0; k < harmonics_.size(); ++k) h.push_back({harmonics_[k], u[2 * k], u[2 * k + 1]});
  return h;
}

std::vector<rotor::HarmonicInput> RotorResponse::schedule(const Eigen::VectorXd& u) const {
  std::vector<rotor::HarmonicInput> h = model_.performance_case().harmonics;
  for (const auto& x : inputs(u)) h.push_back(x);
  return h;
}

Counters RotorResponse::counters() const { return {solves_.load(), passes_.load(), revolutions_.load()}; }

template <int N>
void RotorResponse::derivative_pass(const Eigen::VectorXd& u, const std::vector<double>& x, int first, int count,
                                    Eigen::MatrixXd* g_d, Eigen::MatrixXd* f_d) const {
  using J = rotor::Jet<N>;
  const auto& c = model_.performance_case();
  const int m = static_cast<int>(x.size());
  auto seed = [&](J* v, int direction) {
    if (direction >= first && direction < first + count) v->d[direction - first] = 1.0;
  };
  std::vector<rotor::HarmonicInputT<J>> h;
  for (const auto& b : c.harmonics) h.push_back({b.harmonic, J(b.sine_rad), J(b.cosine_rad)});
  for (std::size_t k = 0; k < harmonics_.size(); ++k) {
    J s(u[2 * k]), co(u[2 * k + 1]);
    seed(&s, m + static_cast<int>(2 * k));
    seed(&co, m + static_cast<int>(2 * k) + 1);
    h.push_back({harmonics_[k], s, co});
  }
  std::vector<J> xs(m);
  for (int i = 0; i < m; ++i) {
    xs[i] = J(x[i]);
    seed(&xs[i], i);
  }
  const rotor::InflowModel<J>& inflow = model_.inflow_model<J>();
  rotor::AirField<J> air;
  inflow.air_velocity(xs, model_.layout(), &air);
  const auto kin = model_.kinematics<J>(h);
  const rotor::RotorLoads<J> loads = model_.loads<J>(kin, air);
  revolutions_ += 1;
  std::vector<J> g(m);
  inflow.update(xs, model_.layout(), loads, g);
  for (int r = 0; r < m; ++r)
    for (int q = 0; q < count; ++q) (*g_d)(r, first + q) = g[r].d[q];
  const std::vector<J> z = model_.vibration_vector<J>(loads);
  const rotor::HubRevolution<J>& hub = loads.aerodynamic();
  std::vector<const J*> f;
  for (const auto& zi : z) f.push_back(&zi);
  f.push_back(&hub.mean_fx), f.push_back(&hub.mean_fy), f.push_back(&hub.mean_qz);
  for (std::size_t r = 0; r < f.size(); ++r)
    for (int q = 0; q < count; ++q) (*f_d)(r, first + q) = f[r]->d[q];
}

bool RotorResponse::exact_derivatives(std::string* why) const {
  if (model_.supports_exact_derivatives()) return true;
  try {
    model_.require_exact_derivatives();
  } catch (const rotor::UnsupportedScalarError& e) {
    if (why) *why = e.what();
  }
  return false;
}

Evaluation RotorResponse::Evaluate(const Eigen::VectorXd& u, Jacobian* jac) const {
  if (u.size() != input_count()) throw std::invalid_argument("RotorResponse: wrong input size");
  if (jac) model_.require_exact_derivatives();  // rotor::UnsupportedScalarError for a double-only model, before any work
  if (options_.budget) options_.budget->charge();
  const auto& c = model_.performance_case();
  const std::vector<rotor::HarmonicInput> sched = schedule(u);
  const auto kin = model_.kinematics<double>(sched);
  const rotor::InflowSolution sol = model_.solve(kin, options_.warm_start ? &baseline_inflow_ : nullptr);
  const rotor::InflowState& st = sol.state;
  const rotor::HubRevolution<double>& hub = sol.loads.aerodynamic();
  ++solves_;
  revolutions_ += st.iterations;

  Evaluation e;
  const std::vector<double> z = model_.vibration_vector<double>(sol.loads);
  e.z = Eigen::Map<const Eigen::VectorXd>(z.data(), static_cast<Eigen::Index>(z.size()));
  const double omega = c.omega_rad_s();
  e.thrust_n = std::hypot(hub.mean_fx, hub.mean_fy);
  e.power_w = -omega * hub.mean_qz + model_.end_plate_power_w();
  e.power_loading_n_per_w = e.power_w > 0 ? e.thrust_n / e.power_w : 0.0;
  e.converged = st.converged;
  rotor::Extremum peak, trough;
  if (options_.pitch_extrema) {
    const rotor::PitchSchedule ps(rotor::EccentricLinkage(c.rotor), c.eccentricity_m, c.eccentric_rotation_rad,
                                  sched);
    peak = ps.peak(), trough = ps.trough();
    e.peak_pitch_rad = peak.value_rad, e.trough_pitch_rad = trough.value_rad;
  }
  if (!jac) return e;

  // Forward-mode passes over the directions [x (m), u (k)] in chunks (each pass one revolution).
  const int m = static_cast<int>(st.state.size()), k = input_count();
  const int nf = output_count_ + kMeanOutputs, d = m + k;
  Eigen::MatrixXd g_d(m, d), f_d(nf, d);
  for (int first = 0; first < d;) {
    const int count = std::min(d - first, 34);
    if (count <= 4) derivative_pass<4>(u, st.state, first, count, &g_d, &f_d);
    else if (count <= 8) derivative_pass<8>(u, st.state, first, count, &g_d, &f_d);
    else if (count <= 16) derivative_pass<16>(u, st.state, first, count, &g_d, &f_d);
    else derivative_pass<34>(u, st.state, first, count, &g_d, &f_d);
    first += count;
  }
  ++passes_;
  // Implicit function theorem on x = g(x, u).
  const Eigen::MatrixXd g_x = g_d.leftCols(m), g_u = g_d.rightCols(k);
  const Eigen::MatrixXd f_x = f_d.leftCols(m), f_u = f_d.rightCols(k);
  // (An inflow model without unknowns, m = 0, has no coupling: df = f_u.)
  const Eigen::MatrixXd df =
      m == 0 ? f_u : Eigen::MatrixXd(f_u + f_x * (Eigen::MatrixXd::Identity(m, m) - g_x).partialPivLu().solve(g_u));
  const int nz = output_count_;
  jac->z = df.topRows(nz);
  const Eigen::RowVectorXd dfx = df.row(nz), dfy = df.row(nz + 1), dqz = df.row(nz + 2);
  jac->thrust_n = e.thrust_n > 0 ? Eigen::RowVectorXd((hub.mean_fx * dfx + hub.mean_fy * dfy) / e.thrust_n)
                                 : Eigen::RowVectorXd::Zero(k);
  jac->power_w = -omega * dqz;
  jac->power_loading_n_per_w =
      e.power_w > 0 ? Eigen::RowVectorXd((jac->thrust_n * e.power_w - e.thrust_n * jac->power_w) /
                                         (e.power_w * e.power_w))
                    : Eigen::RowVectorXd::Zero(k);
  // Envelope theorem: d(max_psi theta)/du = d theta/du at the extremum's azimuth.
  jac->peak_pitch_rad = Eigen::RowVectorXd::Zero(k);
  jac->trough_pitch_rad = Eigen::RowVectorXd::Zero(k);
  if (options_.pitch_extrema) {
    for (std::size_t h = 0; h < harmonics_.size(); ++h) {
      const double n = harmonics_[h];
      jac->peak_pitch_rad[2 * h] = std::sin(n * peak.psi_rad);
      jac->peak_pitch_rad[2 * h + 1] = std::cos(n * peak.psi_rad);
      jac->trough_pitch_rad[2 * h] = std::sin(n * trough.psi_rad);
      jac->trough_pitch_rad[2 * h + 1] = std::cos(n * trough.psi_rad);
    }
  }
  return e;
}

LinearResponse::LinearResponse(std::vector<int> harmonics, Eigen::VectorXd z0, Eigen::MatrixXd t)
    : harmonics_(std::move(harmonics)), z0_(std::move(z0)), t_(std::move(t)) {
  if (t_.rows() != z0_.size() || t_.cols() != 2 * static_cast<Eigen::Index>(harmonics_.size()))
    throw std::invalid_argument("LinearResponse: T must be size(z0) x 2 * harmonics");
  const auto k = t_.cols();
  dthrust = dpower = dpeak = dtrough = Eigen::RowVectorXd::Zero(k);
}

std::vector<std::string> LinearResponse::output_labels() const {
  std::vector<std::string> l;
  for (Eigen::Index i = 0; i < z0_.size(); ++i) {
    std::string name = "z";
    name += std::to_string(i);
    l.push_back(std::move(name));
  }
  return l;
}

Counters LinearResponse::counters() const { return {solves_.load(), passes_.load(), solves_.load()}; }

Evaluation LinearResponse::Evaluate(const Eigen::VectorXd& u, Jacobian* jac) const {
  ++solves_;
  Evaluation e;
  e.z = z0_ + t_ * u;
  e.thrust_n = thrust0_n + dthrust.dot(u);
  e.power_w = power0_w + dpower.dot(u);
  e.power_loading_n_per_w = e.thrust_n / e.power_w;
  e.peak_pitch_rad = peak0_rad + dpeak.dot(u);
  e.trough_pitch_rad = trough0_rad + dtrough.dot(u);
  if (jac) {
    ++passes_;
    jac->z = t_;
    jac->thrust_n = dthrust;
    jac->power_w = dpower;
    jac->power_loading_n_per_w = (dthrust * e.power_w - e.thrust_n * dpower) / (e.power_w * e.power_w);
    jac->peak_pitch_rad = dpeak;
    jac->trough_pitch_rad = dtrough;
  }
  return e;
}

}  // namespace cyclo::hhc
