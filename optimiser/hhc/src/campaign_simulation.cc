#include "cyclo/hhc/campaign_simulation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <mutex>
#include <numbers>
#include <random>
#include <stdexcept>
#include <thread>

namespace cyclo::hhc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// SplitMix64: decorrelated engine seeds from one campaign seed and a stream number.
std::uint64_t split_mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Standard normal variates by Box-Muller on std::mt19937_64 (whose output the standard fixes), so the draws
// do not depend on the library's std::normal_distribution.
class Normal {
 public:
  Normal(unsigned long long seed, std::uint64_t stream) : engine_(split_mix(split_mix(seed) ^ stream)) {}
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1p-53;  // (0, 1]
    const double u2 = static_cast<double>(engine_() >> 11) * 0x1p-53;          // [0, 1)
    const double r = std::sqrt(-2.0 * std::log(u1)), a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0;
  bool has_spare_ = false;
};

Eigen::VectorXd expand(const Eigen::VectorXd& v, Eigen::Index size, double fallback) {
  if (v.size() == 0) return Eigen::VectorXd::Constant(size, fallback);
  if (v.size() == 1) return Eigen::VectorXd::Constant(size, v[0]);
  return v;
}

// The block-diagonal real form of the pair gains: [s'; c'] = [[gr, -gi], [gi, gr]] [s; c], which is
// (c' - i s') = g (c - i s).
Eigen::MatrixXd gain_matrix(const Eigen::VectorXcd& g, Eigen::Index m) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Identity(m, m);
  for (Eigen::Index j = 0; j < g.size(); ++j) {
    const double gr = g[j].real(), gi = g[j].imag();
    out(2 * j, 2 * j) = gr, out(2 * j, 2 * j + 1) = -gi;
    out(2 * j + 1, 2 * j) = gi, out(2 * j + 1, 2 * j + 1) = gr;
  }
  return out;
}

int nearest_rank(std::vector<int> v, double q) {
  // -1 (never reached) sorts last.
  std::sort(v.begin(), v.end(), [](int a, int b) {
    if (a < 0) return false;
    if (b < 0) return true;
    return a < b;
  });
  if (v.empty()) return -1;
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

double nearest_rank(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

}  // namespace

const char* to_string(Start s) { return s == Start::kModelMatrix ? "model_matrix" : "perturbations"; }

rotor::Validation CampaignSimulationOptions::validate(int outputs) const {
  using rotor::angle_issue;
  using rotor::FieldIssue;
  if (auto v = controller.validate(outputs)) return std::move(*v).within("controller");
  if (!(perturbation_amplitude_rad > 0) || !std::isfinite(perturbation_amplitude_rad))
    return angle_issue({"perturbation_amplitude_rad"}, "a number > 0 (a perturbation amplitude)", perturbation_amplitude_rad,
                       "rad", "perturbation_amplitude must be > 0, got " + num(perturbation_amplitude_rad) + " rad");
  const auto& sd = rig.measurement_sd;
  if (sd.size() > 1 && outputs >= 0 && sd.size() != outputs)
    return FieldIssue{{"rig", "measurement_sd"}, "one entry or " + std::to_string(outputs) + " entries",
                      std::to_string(sd.size()) + " entries",
                      "rig.measurement_sd needs one entry or " + std::to_string(outputs) + ", got " + std::to_string(sd.size())};
  for (Eigen::Index i = 0; i < sd.size(); ++i)
    if (!(sd[i] >= 0) || !std::isfinite(sd[i]))
      return FieldIssue{{"rig", "measurement_sd", std::to_string(i)}, "a number >= 0 (a standard deviation, z units)",
                        num(sd[i]), "rig.measurement_sd must be >= 0, got " + num(sd[i])};
  if (!(rig.cam_error_sd_rad >= 0) || !std::isfinite(rig.cam_error_sd_rad))
    return angle_issue({"rig", "cam_error_sd_rad"}, "a number >= 0 (a standard deviation)", rig.cam_error_sd_rad, "rad",
                       "rig.cam_error_sd must be >= 0, got " + num(rig.cam_error_sd_rad) + " rad");
  if (rig.gains.size() != 0) {
    if (outputs >= 0 && (outputs % 2 != 0 || rig.gains.size() != outputs / 2))
      return FieldIssue{{"rig", "gains"}, std::to_string(outputs / 2) + " gains (one per sine-cosine pair of z)",
                        std::to_string(rig.gains.size()) + " gains",
                        "rig.gains needs one complex gain per (sine, cosine) pair of z (" + std::to_string(outputs / 2) +
                            "), got " + std::to_string(rig.gains.size())};
    for (Eigen::Index i = 0; i < rig.gains.size(); ++i)
      if (!std::isfinite(rig.gains[i].real()) || !std::isfinite(rig.gains[i].imag()))
        return FieldIssue{{"rig", "gains", std::to_string(i)}, "a finite complex gain", "not finite", "rig.gains must be finite"};
  }
  if (rig.matrix_scheme == Scheme::kForward)
    return FieldIssue{{"rig", "matrix_scheme"}, "exact or central", "forward", "rig.matrix_scheme must be exact or central",
                      rotor::Violation::kInvalid};
  if (!(rig.matrix_step_rad > 0) || !std::isfinite(rig.matrix_step_rad))
    return angle_issue({"rig", "matrix_step_rad"}, "a number > 0 (a step)", rig.matrix_step_rad, "rad",
                       "rig.matrix_step must be > 0, got " + num(rig.matrix_step_rad) + " rad");
  return std::nullopt;
}

bool CampaignSimulationOptions::IsValid(int outputs, std::string* why) const {
  const rotor::Validation v = validate(outputs);
  if (v && why) *why = v->message;
  return !v;
}

rotor::Validation MonteCarloOptions::validate() const {
  using rotor::FieldIssue;
  if (seeds < 1)
    return FieldIssue{{"seeds"}, "an integer >= 1 (campaigns)", std::to_string(seeds),
                      "seeds must be >= 1, got " + std::to_string(seeds)};
  if (threads < 1)
    return FieldIssue{{"threads"}, "an integer >= 1 (threads)", std::to_string(threads),
                      "threads must be >= 1, got " + std::to_string(threads)};
  return std::nullopt;
}

bool MonteCarloOptions::IsValid(std::string* why) const {
  const rotor::Validation v = validate();
  if (v && why) *why = v->message;
  return !v;
}

CampaignSimulation simulate_campaign(const ResponseModel& plant, const ResponseModel& controller_model,
                                     const CampaignSimulationOptions& o,
                                     const std::function<void(double fraction)>& progress,
                                     const std::atomic<bool>* cancel) {
  const int m = plant.output_count(), p = plant.input_count();
  std::string why;
  if (!o.IsValid(m, &why)) throw std::invalid_argument(why);
  if (plant.harmonics() != o.controller.harmonics)
    throw std::invalid_argument("the plant's inputs are not the controller's harmonics");
  if (controller_model.harmonics() != o.controller.harmonics)
    throw std::invalid_argument("the controller model's inputs are not the controller's harmonics");
  if (controller_model.output_count() != m)
    throw std::invalid_argument("the plant has " + std::to_string(m) + " z entries, the controller model " +
                                std::to_string(controller_model.output_count()));
  const Counters plant0 = plant.counters(), ctrl0 = controller_model.counters();

  const Eigen::MatrixXd g = gain_matrix(o.rig.gains, m);
  const Eigen::VectorXd sd = expand(o.rig.measurement_sd, m, 0.0);
  const Eigen::VectorXd wz = o.controller.output_weights.size() ? o.controller.output_weights
                                                                : Eigen::VectorXd::Ones(m);
  const Eigen::VectorXd zref = o.controller.reference_z.size() ? o.controller.reference_z : Eigen::VectorXd::Zero(m);
  auto index = [&](const Eigen::VectorXd& z) { const Eigen::VectorXd r = z - zref; return r.dot(wz.cwiseProduct(r)); };
  Normal noise(o.seed, 1), cam(o.seed, 2);

  auto measure = [&](const Eigen::VectorXd& u, RunKind kind) {
    SimulatedRun r;
    r.kind = kind;
    r.u_commanded = u;
    r.u_applied = u;
    if (o.rig.cam_error_sd_rad > 0)
      for (int k = 0; k < p; ++k) r.u_applied[k] += o.rig.cam_error_sd_rad * cam();
    const Evaluation e = plant.Evaluate(r.u_applied, nullptr);
    r.z_true = e.z;
    r.z_measured = g * e.z;
    for (int i = 0; i < m; ++i)
      if (sd[i] > 0) r.z_measured[i] += sd[i] * noise();
    r.j_true = index(r.z_true), r.v_true = std::sqrt(r.j_true);
    r.j_measured = index(r.z_measured), r.v_measured = std::sqrt(r.j_measured);
    r.thrust_n = e.thrust_n, r.power_w = e.power_w, r.power_loading_n_per_w = e.power_loading_n_per_w;
    r.converged = e.converged;
    r.matrix_error = kNaN;
    return r;
  };
  auto plant_matrix = [&](const Eigen::VectorXd& u) -> Eigen::MatrixXd {
    Jacobian jac;
    if (o.rig.matrix_scheme == Scheme::kExact) {
      plant.Evaluate(u, &jac);
      return g * jac.z;
    }
    const Evaluation e = plant.Evaluate(u, nullptr);
    return g * sensitivity_at(plant, u, e, Scheme::kCentral, o.rig.matrix_step_rad);
  };
  auto matrix_error = [&](const Controller& c, const Eigen::VectorXd& u, const Eigen::MatrixXd* known) {
    if (!o.rig.matrix_error) return kNaN;
    const ControllerEstimate est = c.estimate();
    if (!est.identified) return kNaN;
    const Eigen::MatrixXd t = known ? *known : plant_matrix(u);
    return (est.t - t).norm() / t.norm();
  };

  CampaignSimulation s;
  const int perturbations = o.start == Start::kPerturbations ? p * (o.perturbation_both_signs ? 2 : 1) : 0;
  const double total = 1.0 + perturbations + o.controller.max_iterations;
  int done = 0;
  auto report = [&] {
    ++done;
    if (progress) progress(std::min(1.0, done / total));
  };
  auto cancelled = [&] { return cancel && cancel->load(); };
  auto finish = [&](LoopStatus st, std::string msg) {
    s.status = st;
    s.message = std::move(msg);
    const SimulatedRun& b = s.runs.front();
    for (std::size_t k = 1; k < s.runs.size(); ++k) {
      const double red = b.v_true > 0 ? 1.0 - s.runs[k].v_true / b.v_true : 0.0;
      for (std::size_t l = 0; l < CampaignSimulation::kLevels.size(); ++l)
        if (s.cams_to_v_reduction[l] < 0 && red >= CampaignSimulation::kLevels[l])
          s.cams_to_v_reduction[l] = static_cast<int>(k);
    }
    const SimulatedRun& last = s.runs.back();
    s.reduction_v_final = b.v_true > 0 ? 1.0 - last.v_true / b.v_true : 0.0;
    s.reduction_j_final = b.j_true > 0 ? 1.0 - last.j_true / b.j_true : 0.0;
    s.power_loading_change =
        b.power_loading_n_per_w > 0 ? last.power_loading_n_per_w / b.power_loading_n_per_w - 1.0 : 0.0;
    s.cams = static_cast<int>(s.runs.size()) - 1;
    s.plant_work = plant.counters();
    s.plant_work.solves -= plant0.solves, s.plant_work.derivative_passes -= plant0.derivative_passes;
    s.plant_work.revolutions -= plant0.revolutions;
    s.controller_work = controller_model.counters();
    s.controller_work.solves -= ctrl0.solves, s.controller_work.derivative_passes -= ctrl0.derivative_passes;
    s.controller_work.revolutions -= ctrl0.revolutions;
    return s;
  };

  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(p);
  Eigen::MatrixXd start;
  if (o.start == Start::kModelMatrix) {
    Jacobian jac;
    controller_model.Evaluate(zero, &jac);
    start = jac.z;
  }
  s.runs.push_back(measure(zero, RunKind::kBaseline));
  const Eigen::MatrixXd t0 = o.rig.matrix_error || start.size() ? plant_matrix(zero) : Eigen::MatrixXd();
  s.start_matrix_error = start.size() ? (start - t0).norm() / t0.norm() : kNaN;
  Controller c(o.controller, s.runs.front().z_measured, start);
  s.runs.front().matrix_error = matrix_error(c, zero, &t0);
  report();

  for (int k = 0; k < p; ++k) {
    for (int sign : {1, -1}) {
      if (o.start != Start::kPerturbations || (sign < 0 && !o.perturbation_both_signs)) continue;
      if (cancelled()) return finish(LoopStatus::kCancelled, "cancelled during the perturbation runs");
      Eigen::VectorXd u = zero;
      u[k] = sign * o.perturbation_amplitude_rad;
      SimulatedRun r = measure(u, RunKind::kPerturbation);
      c.add_run(r.u_commanded, r.z_measured, RunKind::kPerturbation);
      r.matrix_error = matrix_error(c, u, nullptr);
      s.runs.push_back(std::move(r));
      ++s.perturbation_cams;
      report();
    }
  }
  while (c.status() == LoopStatus::kRunning) {
    if (cancelled()) return finish(LoopStatus::kCancelled, "cancelled after " + std::to_string(s.control_iterations) +
                                                              " control iterations");
    const ControllerStep step = c.next_input();
    if (!step.usable()) return finish(LoopStatus::kFailed, "the controller proposed no input: " + step.message);
    SimulatedRun r = measure(step.u, RunKind::kControl);
    r.predicted_j = step.predicted_j, r.predicted_j_sd = step.predicted_j_sd;
    c.add_run(r.u_commanded, r.z_measured, RunKind::kControl);
    r.matrix_error = matrix_error(c, step.u, nullptr);
    s.runs.push_back(std::move(r));
    ++s.control_iterations;
    report();
  }
  s.estimate = c.estimate();
  const LoopStatus st = c.status();
  if (progress) progress(1.0);
  return finish(st, std::string(to_string(st)) + " after " + std::to_string(s.control_iterations) +
                        " control iterations (" + to_string(o.controller.identification) + ", " +
                        to_string(o.controller.update) + ", start " + to_string(o.start) + ")");
}

std::vector<MonteCarloSeed> monte_carlo_seeds(const ResponseModel& plant, const ResponseModel& controller_model,
                                             const CampaignSimulationOptions& options, const MonteCarloOptions& mc,
                                             const std::function<void(double fraction)>& progress,
                                             const std::atomic<bool>* cancel) {
  std::string why;
  if (!mc.IsValid(&why)) throw std::invalid_argument(why);
  if (!options.IsValid(plant.output_count(), &why)) throw std::invalid_argument(why);
  std::vector<MonteCarloSeed> results(mc.seeds);
  std::atomic<int> next{0};
  std::mutex mutex;
  int finished = 0;
  std::exception_ptr error;
  auto work = [&] {
    for (;;) {
      const int i = next++;
      if (i >= mc.seeds || (cancel && cancel->load())) return;
      CampaignSimulationOptions o = options;
      o.seed = mc.first_seed + static_cast<unsigned long long>(i);
      o.rig.matrix_error = false;  // not summarised: spare the plant Jacobians
      try {
        const CampaignSimulation s = simulate_campaign(plant, controller_model, o, {}, cancel);
        if (s.status == LoopStatus::kCancelled) return;
        MonteCarloSeed& r = results[i];
        r = {true, s.status, s.cams_to_v_reduction, s.cams, s.reduction_v_final, s.power_loading_change};
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        return;
      }
      std::lock_guard<std::mutex> lock(mutex);
      ++finished;
      if (progress) progress(static_cast<double>(finished) / mc.seeds);
    }
  };
  const int nt = std::min(mc.threads, mc.seeds);
  if (nt <= 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < nt; ++t) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
  return results;
}

MonteCarloSummary summarise_monte_carlo(const std::vector<MonteCarloSeed>& results, bool cancelled) {
  MonteCarloSummary out;
  out.seeds = static_cast<int>(results.size());
  std::array<std::vector<int>, 3> cams;
  std::vector<double> printed, red, pl;
  for (const MonteCarloSeed& r : results) {
    if (!r.done) continue;
    ++out.finished;
    ++out.outcomes[static_cast<int>(r.status)];
    out.cams_per_seed.push_back(r.cams);
    for (int l = 0; l < 3; ++l) {
      cams[l].push_back(r.cams[l]);
      if (r.cams[l] >= 0) ++out.reached[l];
    }
    printed.push_back(r.printed), red.push_back(r.reduction_v), pl.push_back(r.pl_change);
  }
  out.cancelled = cancelled && out.finished < out.seeds;
  for (int l = 0; l < 3; ++l) {
    out.median_cams[l] = nearest_rank(cams[l], 0.5);
    out.p90_cams[l] = nearest_rank(cams[l], 0.9);
  }
  out.median_cams_printed = nearest_rank(printed, 0.5);
  out.median_reduction_v_final = nearest_rank(red, 0.5);
  out.median_power_loading_change = nearest_rank(pl, 0.5);
  return out;
}

MonteCarloSummary monte_carlo_campaigns(const ResponseModel& plant, const ResponseModel& controller_model,
                                        const CampaignSimulationOptions& options, const MonteCarloOptions& mc,
                                        const std::function<void(double fraction)>& progress,
                                        const std::atomic<bool>* cancel) {
  const std::vector<MonteCarloSeed> results = monte_carlo_seeds(plant, controller_model, options, mc, progress, cancel);
  return summarise_monte_carlo(results, cancel && cancel->load());
}

Eigen::VectorXcd rig_gains(const std::vector<std::string>& labels, double revolution_hz,
                           const std::function<std::complex<double>(double hz)>& fx,
                           const std::function<std::complex<double>(double hz)>& fy) {
  if (!(revolution_hz > 0) || !std::isfinite(revolution_hz))
    throw std::invalid_argument("the revolution frequency must be > 0, got " + num(revolution_hz) + " Hz");
  if (labels.size() % 2 != 0) throw std::invalid_argument("z has an odd number of entries: no (sine, cosine) pairs");
  auto parse = [](const std::string& l, char* axis, char* part, int* n) {
    // ctx_s_4
    if (l.size() < 7 || l.compare(0, 2, "ct") != 0 || (l[2] != 'x' && l[2] != 'y') || l[3] != '_' ||
        (l[4] != 's' && l[4] != 'c') || l[5] != '_')
      return false;
    *axis = l[2], *part = l[4];
    try {
      std::size_t used = 0;
      *n = std::stoi(l.substr(6), &used);
      return used == l.size() - 6 && *n >= 1;
    } catch (...) {
      return false;
    }
  };
  Eigen::VectorXcd g(static_cast<Eigen::Index>(labels.size() / 2));
  for (std::size_t j = 0; j < labels.size() / 2; ++j) {
    char a1, p1, a2, p2;
    int n1, n2;
    const auto& l1 = labels[2 * j];
    const auto& l2 = labels[2 * j + 1];
    if (!parse(l1, &a1, &p1, &n1) || !parse(l2, &a2, &p2, &n2) || a1 != a2 || n1 != n2 || p1 != 's' || p2 != 'c')
      throw std::invalid_argument("z labels " + l1 + ", " + l2 + " are not a (sine, cosine) pair of one axis");
    const double f = n1 * revolution_hz;
    const auto& h = a1 == 'x' ? fx : fy;
    if (!h) {
      g[j] = 1.0;
      continue;
    }
    try {
      g[j] = h(f);
    } catch (const std::exception& e) {
      throw std::invalid_argument(std::string("the transfer function of axis ") + a1 + " at " + num(f) +
                                  " Hz: " + e.what());
    }
  }
  return g;
}

std::vector<ModelPairing> model_pairings(const rotor::PerformanceCase& base) {
  std::vector<ModelPairing> out;
  auto add = [&](std::string name, std::string description, auto change_plant, auto change_controller) {
    ModelPairing p{std::move(name), std::move(description), base, base};
    change_plant(p.plant);
    change_controller(p.controller);
    out.push_back(std::move(p));
  };
  auto none = [](rotor::PerformanceCase&) {};
  add("model", "plant = controller: the model itself", none, none);
  add("quasi_steady_model", "controller with quasi-steady aerodynamics, plant with indicial (Wagner) aerodynamics",
      [](rotor::PerformanceCase& c) { c.model.aero = rotor::AeroModel::kIndicial; },
      [](rotor::PerformanceCase& c) { c.model.aero = rotor::AeroModel::kQuasiSteady; });
  add("no_apparent_mass_model", "controller without the apparent-mass lift, plant with it",
      [](rotor::PerformanceCase& c) { c.model.apparent_mass = true; },
      [](rotor::PerformanceCase& c) { c.model.apparent_mass = false; });
  add("inflow_factor_1.15", "plant with induced-power factor kappa = 1.15, controller with the base case's",
      [](rotor::PerformanceCase& c) { c.model.inflow_factor = 1.15; }, none);
  add("thin_aerofoil_lift_slope", "controller with the thin-aerofoil lift slope 2 pi, plant with the base case's",
      none, [](rotor::PerformanceCase& c) { c.rotor.lift_slope_2d_per_rad = 2.0 * rotor::kPi; });
  return out;
}

}  // namespace cyclo::hhc
