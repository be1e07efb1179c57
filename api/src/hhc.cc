#include "cyclo/api/hhc.h"

#include "cyclo/api/harmonics.h"
#include "cyclo/api/issues.h"

#include <chrono>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

namespace cyclo::api {
namespace {

using rotor::kDegPerRad;
using rotor::kRadPerDeg;


// The operations' harmonic lists (api/harmonics.h): absent gives the options' default.
std::vector<int> decode_harmonics(Reader& r, const char* member, const std::vector<int>& fallback, int max_items,
                                  int top) {
  return decode_harmonic_list(
      r, member, {.fallback = fallback, .max_items = static_cast<std::size_t>(max_items), .top = top, .core_checks = true});
}

// A number or an array of `size` numbers, each in `range` (absent: empty vector).
std::vector<double> decode_number_or_array(Reader& r, const char* member, std::size_t size, Range range,
                                           const std::string& what) {
  if (!r.has(member)) return {};
  const json* v = r.raw(member);
  const std::string ptr = r.pointer_of(member);
  if (v->is_number()) return {Reader::check_number(*v, ptr, range)};
  if (!v->is_array())
    throw FieldError(code::kWrongType, ptr, "a number or an array of " + std::to_string(size) + " numbers (" + what + ")",
                     v->type_name());
  if (v->size() != size)
    throw FieldError(code::kOutOfRange, ptr, "an array of " + std::to_string(size) + " numbers (" + what + ")",
                     std::to_string(v->size()) + " items");
  std::vector<double> out;
  for (std::size_t i = 0; i < v->size(); ++i) out.push_back(Reader::check_number((*v)[i], pointer_index(ptr, i), range));
  return out;
}

Eigen::VectorXd to_vector(const std::vector<double>& v, double scale = 1.0) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) out[static_cast<Eigen::Index>(i)] = v[i] * scale;
  return out;
}

int top_harmonic(const rotor::PerformanceCase& c, const Limits& limits) {
  // A harmonic at or above half the azimuth steps would alias on the time grid.
  return std::min(limits.max_harmonic, (c.model.steps_per_revolution - 1) / 2);
}

hhc::Scheme decode_scheme(Reader& r, const char* member, const std::string& fallback) {
  const std::string s = r.string(member, fallback, {"forward", "central", "exact"});
  return s == "forward" ? hhc::Scheme::kForward : s == "central" ? hhc::Scheme::kCentral : hhc::Scheme::kExact;
}

// The performance-response parts for one evaluation (MODEL 8: every result reports these).
json encode_state(const rotor::PerformanceResult& r, const PerformanceRequest& req,
                  const std::vector<rotor::HarmonicInput>& schedule) {
  return {{"pitch", encode_pitch(r, req.rotor_case, req.nominal_amplitude_deg, schedule)},
          {"mean", encode_mean(r)},
          {"vibration", encode_vibration(r.vibration)}};
}

// The full schedule for reporting: the case's own inputs plus u's, merged per harmonic.
std::vector<rotor::HarmonicInput> merged_schedule(const rotor::PerformanceCase& c,
                                                  const std::vector<rotor::HarmonicInput>& extra) {
  std::map<int, rotor::HarmonicInput> m;
  for (const auto* list : {&c.harmonics, &extra}) {
    for (const auto& h : *list) {
      auto& e = m[h.harmonic];
      e.harmonic = h.harmonic;
      e.sine_rad += h.sine_rad, e.cosine_rad += h.cosine_rad;
    }
  }
  std::vector<rotor::HarmonicInput> out;
  for (const auto& [n, h] : m) out.push_back(h);
  return out;
}

json encode_reduction(double baseline, double optimised) {
  const double rj = baseline > 0 ? 1.0 - optimised / baseline : 0.0;
  const double rv = baseline > 0 ? 1.0 - std::sqrt(optimised) / std::sqrt(baseline) : 0.0;
  return {{"j", {{"value", rj}, {"percent", 100.0 * rj}, {"definition", "1 - J_optimised / J_baseline"}}},
          {"v", {{"value", rv}, {"percent", 100.0 * rv}, {"definition", "1 - V_optimised / V_baseline, V = sqrt(J)"}}}};
}

json statistics(const hhc::Counters& w, double wall_time_s) {
  return {{"model_evaluations", w.solves},
          {"derivative_evaluations", w.derivative_passes},
          {"revolutions", w.revolutions},
          {"wall_time_s", wall_time_s}};
}

}  // namespace

SensitivityRequest decode_sensitivity_request(const json& body, const Limits& limits) {
  Reader root(body);
  SensitivityRequest req;
  req.performance = decode_case(root, limits);
  Reader o = root.object("sensitivity");
  auto& s = req.options;
  s.harmonics = decode_harmonics(o, "harmonics", s.harmonics, limits.max_sensitivity_harmonics,
                                 top_harmonic(req.performance.rotor_case, limits));
  s.perturbation_rad = o.number("perturbation_deg", 1.0, {.max = 10}) * kRadPerDeg;
  s.scheme = decode_scheme(o, "scheme", "forward");
  o.finish();
  root.finish();
  // The contract's own limits above (up to 10 deg); harmonics >= 1 and once each, a positive perturbation are
  // SensitivityOptions::validate's, at their pointers and in degrees.
  require_valid(s.validate(), "/sensitivity");
  return req;
}

OptimisationRequest decode_optimisation_request(const json& body, const Limits& limits) {
  Reader root(body);
  OptimisationRequest req;
  req.performance = decode_case(root, limits);
  const auto& c = req.performance.rotor_case;
  const std::size_t nz = 4 * static_cast<std::size_t>(c.model.vibration_harmonic_count);
  Reader o = root.object("optimisation");
  auto& op = req.options;
  const std::string method = o.string("method", "single_step", {"single_step", "ipopt", "nlopt"});
  op.method = method == "single_step" ? hhc::Method::kSingleStep
              : method == "ipopt"     ? hhc::Method::kIpopt
                                      : hhc::Method::kNlopt;
  op.harmonics = decode_harmonics(o, "harmonics", op.harmonics, limits.max_optimisation_harmonics,
                                  top_harmonic(c, limits));
  const std::size_t nh = op.harmonics.size();
  const std::vector<double> amax = decode_number_or_array(
      o, "max_amplitude_deg", nh, {.max = limits.max_hhc_amplitude_deg},
      "one per harmonic");
  if (!amax.empty()) {
    op.max_amplitude_rad.clear();
    for (double a : amax) op.max_amplitude_rad.push_back(a * kRadPerDeg);
  }
  if (o.has("reference_z")) {
    const std::string ptr = o.pointer_of("reference_z");
    const json& a = o.array("reference_z", nz);
    if (a.size() != nz)
      throw FieldError(code::kOutOfRange, ptr, "an array of " + std::to_string(nz) + " numbers (one per z entry)",
                       std::to_string(a.size()) + " items");
    op.reference_z.resize(static_cast<Eigen::Index>(nz));
    for (std::size_t i = 0; i < nz; ++i)
      op.reference_z[static_cast<Eigen::Index>(i)] = Reader::check_number(a[i], pointer_index(ptr, i), {});
  }
  const std::vector<double> wz = decode_number_or_array(o, "output_weights", nz, {.max = 1e12},
                                                        "one per z entry");
  if (!wz.empty()) op.output_weights = wz.size() == 1 ? Eigen::VectorXd::Constant(nz, wz[0]) : to_vector(wz);
  // Input weights per deg^2 in the document: u^T Wu u with u in degrees.
  const std::vector<double> wu = decode_number_or_array(o, "input_weight_per_deg2", 2 * nh, {.max = 1e6},
                                                        "one per input, sine then cosine per harmonic");
  if (!wu.empty()) op.input_weights = to_vector(wu, kDegPerRad * kDegPerRad);
  if (auto k = o.optional_object("constraints")) {
    if (auto v = k->optional_number("min_thrust_ratio", {.max = 10})) op.constraints.min_thrust_ratio = *v;
    if (auto v = k->optional_number("min_power_loading_ratio", {.max = 10}))
      op.constraints.min_power_loading_ratio = *v;
    if (auto v = k->optional_number("max_abs_pitch_deg", {.max = 90}))
      op.constraints.max_abs_pitch_rad = *v * kRadPerDeg;
    k->finish();
  }
  const std::string alg = o.string("nlopt_algorithm", "LD_SLSQP", {"LN_COBYLA", "LD_SLSQP", "LD_MMA", "GN_ISRES"});
  op.nlopt_algorithm = alg == "LN_COBYLA" ? hhc::NloptAlgorithm::kCobyla
                       : alg == "LD_SLSQP" ? hhc::NloptAlgorithm::kSlsqp
                       : alg == "LD_MMA"   ? hhc::NloptAlgorithm::kMma
                                           : hhc::NloptAlgorithm::kIsres;
  if (o.has("nlopt_algorithm") && op.method != hhc::Method::kNlopt) {
    throw FieldError(code::kConflict, o.pointer_of("nlopt_algorithm"), "nlopt_algorithm only with method \"nlopt\"",
                     "method \"" + method + "\"");
  }
  op.tolerance = o.number("tolerance", op.tolerance, {.min = 1e-14, .max = 1e-1});
  op.constraint_tolerance = o.number("constraint_tolerance", op.constraint_tolerance, {.min = 1e-12, .max = 1e-1});
  op.max_iterations = o.integer("max_iterations", op.max_iterations, {.max = double(limits.max_optimisation_iterations)});
  op.max_evaluations = o.integer("max_evaluations", op.max_evaluations, {.max = double(limits.max_optimisation_evaluations)});
  op.start = o.string("start", "zero", {"zero", "single_step"}) == "zero" ? hhc::StartPoint::kZero
                                                                           : hhc::StartPoint::kSingleStep;
  op.gradient = o.string("gradient", "exact", {"exact", "finite_difference"}) == "exact"
                    ? hhc::Gradient::kExact
                    : hhc::Gradient::kFiniteDifference;
  op.finite_difference_step_rad =
      o.number("finite_difference_step_deg", op.finite_difference_step_rad * kDegPerRad, {.min = 1e-6, .max = 1}) * kRadPerDeg;
  op.single_step_scheme = decode_scheme(o, "sensitivity_scheme", "exact");
  op.single_step_perturbation_rad =
      o.number("perturbation_deg", op.single_step_perturbation_rad * kDegPerRad, {.max = 10}) *
      kRadPerDeg;
  op.rank_tolerance = o.number("rank_tolerance", op.rank_tolerance);
  op.seed = static_cast<unsigned>(o.integer("seed", static_cast<int>(op.seed), {.min = 0, .max = 2147483647}));
  o.finish();
  root.finish();
  // The contract's own limits above; positive amplitudes, steps and weights, the constraints' signs and the
  // rank tolerance are OptimisationOptions::validate's, at their pointers and in degrees.
  require_valid(op.validate(static_cast<int>(nz)), "/optimisation",
                body.is_object() && body.contains("optimisation") ? body.at("optimisation") : json());
  return req;
}

SweepRequest decode_sweep_request(const json& body, const Limits& limits) {
  Reader root(body);
  SweepRequest req;
  req.performance = decode_case(root, limits);
  Reader o = root.object("sweep");
  auto& s = req.options;
  s.harmonics = decode_harmonics(o, "harmonics", s.harmonics, limits.max_sweep_harmonics,
                                 top_harmonic(req.performance.rotor_case, limits));
  Reader a = o.object("amplitudes_deg");
  const double amax = limits.max_hhc_amplitude_deg;
  s.min_amplitude_rad = a.number("min", 0.0, {.max = amax}) * kRadPerDeg;
  s.max_amplitude_rad = a.number("max", 10.0, {.max = amax}) * kRadPerDeg;
  s.amplitude_count = a.integer("count", 11, {.max = 1000});
  a.finish();
  s.phase_count = o.integer("phase_count", 24, {.max = 3600});
  o.finish();
  root.finish();
  s.threads = std::max(1, limits.sweep_threads);
  // The contract's own limits above (the largest amplitude, 1000 amplitudes, 3600 phases, the points below);
  // harmonics >= 1 and once each, 0 <= min <= max, the counts >= 1 (one amplitude when max = min) are
  // SweepOptions::validate's, at their pointers and in degrees.
  require_valid(s.validate(), "/sweep",
                Renames{{"min_amplitude_rad", {"amplitudes_deg", "min"}},
                        {"max_amplitude_rad", {"amplitudes_deg", "max"}},
                        {"amplitude_count", {"amplitudes_deg", "count"}}});
  if (s.point_count() > limits.max_sweep_points) {
    throw FieldError(code::kOutOfRange, "/sweep",
                     "at most " + std::to_string(limits.max_sweep_points) + " grid points (harmonics x count x phase_count)",
                     std::to_string(s.point_count()));
  }
  return req;
}

SensitivityCache& SensitivityCache::instance() {
  static SensitivityCache cache;
  return cache;
}

std::string SensitivityCache::key(const PerformanceRequest& p, const std::vector<int>& harmonics, hhc::Scheme scheme,
                                  double perturbation_rad) {
  char h[40];
  std::snprintf(h, sizeof h, "%.17g", perturbation_rad);
  return json{{"case", p.case_key}, {"harmonics", harmonics}, {"scheme", hhc::to_string(scheme)}, {"perturbation_rad", h}}
      .dump();
}

std::string SensitivityCache::digest(const std::string& key) {
  std::uint64_t x = 1469598103934665603ull;  // FNV-1a 64
  for (unsigned char c : key) x = (x ^ c) * 1099511628211ull;
  char out[20];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(x));
  return out;
}

std::shared_ptr<const SensitivityCache::Entry> SensitivityCache::find(const std::string& key) {
  const std::lock_guard lock(mu_);
  for (auto it = entries_.begin(); it != entries_.end(); ++it) {
    if (it->first != key) continue;
    entries_.splice(entries_.begin(), entries_, it);
    return entries_.front().second;
  }
  return nullptr;
}

void SensitivityCache::put(const std::string& key, Entry entry) {
  const std::lock_guard lock(mu_);
  entries_.remove_if([&](const auto& e) { return e.first == key; });
  entries_.emplace_front(key, std::make_shared<const Entry>(std::move(entry)));
  while (entries_.size() > kCapacity) entries_.pop_back();
}

void SensitivityCache::clear() {
  const std::lock_guard lock(mu_);
  entries_.clear();
}

std::size_t SensitivityCache::size() {
  const std::lock_guard lock(mu_);
  return entries_.size();
}

namespace {

// An inflow model with unknowns is warm-started from the baseline's (one evaluation up front); "none" has none.
bool warm_start(const rotor::PerformanceCase& c) { return c.model.inflow != "none"; }

// Matrices by differences (the scheme asked for, or forward in place of exact derivatives the model lacks).
long difference_columns(int inputs, hhc::Scheme scheme) { return scheme == hhc::Scheme::kCentral ? 2L * inputs : inputs; }

}  // namespace

long expected_evaluations(const SensitivityRequest& req) {
  const auto& c = req.performance.rotor_case;
  const int k = 2 * static_cast<int>(req.options.harmonics.size());
  const bool vortex = c.model.aerodynamics == "vortex";
  const bool exact = !vortex && req.options.scheme == hhc::Scheme::kExact;
  const hhc::Scheme used = req.options.scheme == hhc::Scheme::kExact ? hhc::Scheme::kForward : req.options.scheme;
  if (vortex && SensitivityCache::instance().find(
                    SensitivityCache::key(req.performance, req.options.harmonics, used, req.options.perturbation_rad)))
    return 0;  // the matrix and the baseline from the cache
  return (warm_start(c) ? 1 : 0) + 1 + (exact ? 0 : difference_columns(k, used)) + 1;
}

long expected_evaluations(const OptimisationRequest& req) {
  const auto& c = req.performance.rotor_case;
  const auto& op = req.options;
  const int k = 2 * static_cast<int>(op.harmonics.size());
  const bool vortex = c.model.aerodynamics == "vortex";
  long n = (warm_start(c) ? 1 : 0) + 1 + 1 + 2;  // baseline, optimised, the two re-runs reported
  if (op.constraints.min_thrust_ratio || op.constraints.min_power_loading_ratio) ++n;
  const bool step = op.method == hhc::Method::kSingleStep || op.start == hhc::StartPoint::kSingleStep;
  const hhc::Scheme step_used = op.single_step_scheme == hhc::Scheme::kExact ? hhc::Scheme::kForward : op.single_step_scheme;
  if (vortex && op.method == hhc::Method::kSingleStep &&
      SensitivityCache::instance().find(
          SensitivityCache::key(req.performance, op.harmonics, step_used, op.single_step_perturbation_rad)))
    return 2;  // the matrix and the baseline from the cache: the optimised inputs and their reported re-run
  if (step) {
    const bool exact = !vortex && (op.method == hhc::Method::kSingleStep ? op.single_step_scheme == hhc::Scheme::kExact
                                                                           : op.gradient == hhc::Gradient::kExact);
    const hhc::Scheme used = op.single_step_scheme == hhc::Scheme::kExact ? hhc::Scheme::kForward : op.single_step_scheme;
    n += exact ? 0 : difference_columns(k, used);
  }
  const long gradient = (vortex || op.gradient == hhc::Gradient::kFiniteDifference) ? 1 + 2L * k : 1;
  if (op.method == hhc::Method::kIpopt) n += long(op.max_iterations) * gradient;
  if (op.method == hhc::Method::kNlopt) {
    const bool uses_gradient = op.nlopt_algorithm == hhc::NloptAlgorithm::kSlsqp || op.nlopt_algorithm == hhc::NloptAlgorithm::kMma;
    n += long(op.max_evaluations) * (uses_gradient ? gradient : 1);
  }
  return n;
}

SensitivityResult run_sensitivity(const SensitivityRequest& req, const Limits& limits,
                                  const std::function<void(double)>& progress) {
  const auto& c = req.performance.rotor_case;
  const rotor::RotorModel model(c);
  // A model without exact derivatives: its matrix by differences is costly, and kept by case.
  const bool cacheable = !model.supports_exact_derivatives();
  const hhc::Scheme used = req.options.scheme == hhc::Scheme::kExact ? hhc::Scheme::kForward : req.options.scheme;
  const std::string key =
      cacheable ? SensitivityCache::key(req.performance, req.options.harmonics, used, req.options.perturbation_rad) : "";
  if (cacheable) {
    if (auto hit = SensitivityCache::instance().find(key)) {
      SensitivityResult r{req, hit->summary, hit->baseline, true, SensitivityCache::digest(key)};
      r.summary.work = {};
      r.summary.wall_time_s = 0.0;
      r.summary.note.clear();
      if (req.options.scheme == hhc::Scheme::kExact) {  // the fallback's reason, as compute_sensitivity gives it
        const hhc::RotorResponse response(model, req.options.harmonics, {.warm_start = false, .pitch_extrema = false});
        std::string why;
        (void)response.exact_derivatives(&why);
        r.summary.note = why + "; forward differences with a " + format_number(req.options.perturbation_rad * kDegPerRad) +
                         " deg perturbation instead";
      }
      return r;
    }
  }
  const MarchWatch watch(limits, progress, expected_evaluations(req));
  const hhc::RotorResponse response(model, req.options.harmonics,
                                    {.warm_start = warm_start(c), .pitch_extrema = false, .budget = limits.budget});
  hhc::SensitivitySummary s = hhc::compute_sensitivity(response, req.options);
  charge(limits);
  SensitivityResult r{req, std::move(s), model.evaluate(), std::nullopt, {}};
  if (cacheable) {
    SensitivityCache::instance().put(key, {r.summary, r.baseline});
    r.cached = false;
    r.cache_key = SensitivityCache::digest(key);
  }
  return r;
}

json encode_sensitivity_result(const SensitivityRequest& req, const rotor::RotorModel& model,
                               const hhc::SensitivitySummary& s, const Limits& limits) {
  charge(limits);
  return encode_sensitivity({req, s, model.evaluate()});
}

json encode_sensitivity(const SensitivityResult& r) {
  const SensitivityRequest& req = r.request;
  const hhc::SensitivitySummary& s = r.summary;
  json matrix = json::array();
  for (Eigen::Index i = 0; i < s.matrix.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < s.matrix.cols(); ++j) row.push_back(s.matrix(i, j) * kRadPerDeg);
    matrix.push_back(row);
  }
  json out;
  out["scheme"] = hhc::to_string(s.scheme);  // the scheme used: forward differences in place of exact derivatives a model lacks
  out["perturbation_deg"] = s.scheme == hhc::Scheme::kExact ? json(nullptr) : json(req.options.perturbation_rad * kDegPerRad);
  if (!s.note.empty()) out["note"] = s.note;
  out["harmonics"] = req.options.harmonics;
  out["units"] = "per_deg";
  out["rows"] = s.rows;
  out["columns"] = s.columns;
  out["matrix"] = matrix;
  out["baseline"] = encode_state(r.baseline, req.performance, req.performance.rotor_case.harmonics);
  out["statistics"] = statistics(s.work, s.wall_time_s);
  if (r.cached) out["sensitivity"] = {{"cached", *r.cached}, {"key", r.cache_key}};
  require_finite(out);
  return out;
}

json run_sensitivity(const json& body, const Limits& limits) {
  return encode_sensitivity(run_sensitivity(decode_sensitivity_request(body, limits), limits));
}

OptimisationResult run_optimisation(const OptimisationRequest& req, const Limits& limits,
                                    const std::function<void(double)>& progress) {
  const auto& c = req.performance.rotor_case;
  const auto& op = req.options;
  const rotor::RotorModel model(c);
  // A single step on a model without exact derivatives: its difference matrix from the cache when there.
  const bool cacheable = !model.supports_exact_derivatives() && op.method == hhc::Method::kSingleStep;
  const hhc::Scheme used = op.single_step_scheme == hhc::Scheme::kExact ? hhc::Scheme::kForward : op.single_step_scheme;
  const std::string key =
      cacheable ? SensitivityCache::key(req.performance, op.harmonics, used, op.single_step_perturbation_rad) : "";
  const std::shared_ptr<const SensitivityCache::Entry> hit = cacheable ? SensitivityCache::instance().find(key) : nullptr;
  hhc::OptimisationOptions options = op;
  if (hit) {
    options.known_sensitivity = hit->summary.matrix;
    options.known_baseline = hit->summary.baseline;
  }
  const MarchWatch watch(limits, progress, hit ? 2 : expected_evaluations(req));
  const hhc::RotorResponse response(model, op.harmonics,
                                    {.warm_start = warm_start(c),
                                     .pitch_extrema = op.constraints.max_abs_pitch_rad.has_value(),
                                     .budget = limits.budget});
  std::optional<rotor::PerformanceResult> baseline;
  if (hit) baseline = hit->baseline;
  if (op.constraints.min_thrust_ratio || op.constraints.min_power_loading_ratio) {
    // Ratios to the baseline need a baseline with thrust: a zero eccentricity gives round-off only.
    if (!baseline) {
      charge(limits);
      baseline = model.evaluate();
    }
    if (!(baseline->mean.thrust_n > 1e-9 * model.force_reference_n())) {
      const char* which = op.constraints.min_thrust_ratio ? "min_thrust_ratio" : "min_power_loading_ratio";
      throw FieldError(code::kInfeasible, std::string("/optimisation/constraints/") + which,
                       "a baseline with thrust (a ratio to zero thrust is undefined)",
                       "baseline thrust " + format_number(baseline->mean.thrust_n) + " N");
    }
  }
  OptimisationResult r{req, hhc::optimise(response, options), {}, {}, {}, std::nullopt, {}};
  // Baseline and optimised as the performance operation reports them (cold re-runs; the cache's baseline).
  if (!hit) {
    charge(limits);
    baseline = model.evaluate();
  }
  r.baseline = *baseline;
  charge(limits);
  r.inputs = response.inputs(r.summary.u);
  r.optimised = model.evaluate(response.schedule(r.summary.u));
  if (cacheable) {
    if (!hit && r.summary.sensitivity.size() > 0) {
      hhc::SensitivitySummary s;
      s.matrix = r.summary.sensitivity;
      s.rows = response.output_labels();
      s.columns = hhc::input_labels(op.harmonics);
      s.baseline = r.summary.baseline;
      s.scheme = used;
      SensitivityCache::instance().put(key, {std::move(s), r.baseline});
    }
    r.cached = hit != nullptr;
    r.cache_key = SensitivityCache::digest(key);
  }
  return r;
}

json encode_optimisation(const OptimisationResult& r) {
  const auto& req = r.request;
  const auto& c = req.performance.rotor_case;
  const auto& op = req.options;
  const hhc::OptimisationSummary& s = r.summary;
  const rotor::PerformanceResult& base = r.baseline;
  const rotor::PerformanceResult& opt = r.optimised;
  const Eigen::VectorXd wz = op.output_weights.size() ? op.output_weights : Eigen::VectorXd::Ones(base.vibration.z.size());
  const Eigen::VectorXd zref = op.reference_z.size() ? op.reference_z : Eigen::VectorXd::Zero(base.vibration.z.size());
  auto residual = [&](const std::vector<double>& zv) {
    const Eigen::VectorXd d = zref - Eigen::Map<const Eigen::VectorXd>(zv.data(), static_cast<Eigen::Index>(zv.size()));
    return d.dot(wz.cwiseProduct(d));
  };
  const double r_base = residual(base.vibration.z), r_opt = residual(opt.vibration.z);

  json out;
  out["method"] = hhc::to_string(op.method);
  if (op.method == hhc::Method::kNlopt) out["nlopt_algorithm"] = hhc::to_string(op.nlopt_algorithm);
  out["status"] = hhc::to_string(s.status);
  out["message"] = s.message;
  json in = json::array();
  for (const auto& h : r.inputs) in.push_back(encode_hhc_input(h));
  out["inputs"] = in;
  out["baseline"] = encode_state(base, req.performance, c.harmonics);
  out["optimised"] = encode_state(opt, req.performance, merged_schedule(c, r.inputs));
  out["objective"] = {{"definition", "J = U^T Wz U + u^T Wu u, U = z_ref - z"},
                      {"baseline_j", r_base},
                      {"optimised_j", r_opt},
                      {"baseline_v", std::sqrt(r_base)},
                      {"optimised_v", std::sqrt(r_opt)},
                      {"input_penalty", s.objective_optimised - s.residual_optimised}};
  out["reduction"] = encode_reduction(r_base, r_opt);
  auto ratio = [](double a, double b) { return b != 0 ? json(a / b) : json(nullptr); };
  out["ratios"] = {{"thrust", ratio(opt.mean.thrust_n, base.mean.thrust_n)},
                   {"power", ratio(opt.mean.power_w, base.mean.power_w)},
                   {"power_loading", ratio(opt.mean.power_loading_n_per_w, base.mean.power_loading_n_per_w)}};
  json cons = json::array();
  for (const auto& k : s.constraints) {
    cons.push_back({{"name", k.name}, {"value", k.value}, {"limit", k.limit}, {"kind", k.lower ? "min" : "max"},
                    {"satisfied", k.satisfied}});
  }
  out["constraints"] = cons;
  if (s.predicted_z) {
    const std::vector<double> zp(s.predicted_z->data(), s.predicted_z->data() + s.predicted_z->size());
    const double r_pred = residual(zp);
    out["linear_prediction"] = {{"z", zp},
                                {"j", r_pred},
                                {"v", std::sqrt(r_pred)},
                                {"reduction", encode_reduction(r_base, r_pred)}};
  }
  json st = statistics(s.work, s.wall_time_s);
  st["iterations"] = s.iterations;
  st["gradient"] = s.gradient;
  out["statistics"] = st;
  if (r.cached) out["sensitivity"] = {{"cached", *r.cached}, {"key", r.cache_key}};
  require_finite(out);
  return out;
}

json run_optimisation(const json& body, const Limits& limits) {
  return encode_optimisation(run_optimisation(decode_optimisation_request(body, limits), limits));
}

SweepResult run_sweep(const SweepRequest& req, const Limits& limits, const std::function<void(double)>& progress,
                      const std::atomic<bool>* cancel) {
  const rotor::RotorModel model(req.performance.rotor_case);
  hhc::SweepOptions options = req.options;
  options.budget = limits.budget;
  hhc::SweepSummary s = hhc::run_sweep(model, options, progress, cancel);
  charge(limits);
  return {req, std::move(s), model.evaluate()};
}

json encode_sweep_result(const SweepRequest& req, const rotor::RotorModel& model, const hhc::SweepSummary& s,
                         const Limits& limits) {
  charge(limits);
  return encode_sweep({req, s, model.evaluate()});
}

json encode_sweep(const SweepResult& r) {
  const SweepRequest& req = r.request;
  const hhc::SweepSummary& s = r.summary;
  const auto& c = req.performance.rotor_case;
  const rotor::PerformanceResult& base = r.baseline;
  json out;
  out["status"] = s.cancelled ? "cancelled" : "completed";
  out["definitions"] = {{"j", "J = z^T z"},
                        {"v", "V = sqrt(J)"},
                        {"reduction_j", "1 - J / J_baseline"},
                        {"reduction_v", "1 - V / V_baseline"},
                        {"grid", "rows: amplitudes_deg, columns: phases_deg; theta_n = A sin(n (psi + phi))"}};
  out["baseline"] = encode_state(base, req.performance, c.harmonics);
  json hs = json::array();
  for (const auto& h : s.harmonics) {
    json amps = json::array(), phases = json::array();
    for (double a : h.amplitudes_rad) amps.push_back(a * kDegPerRad);
    for (double p : h.phases_rad) phases.push_back(p * kDegPerRad);
    json gj = json::array(), gv = json::array(), grj = json::array(), grv = json::array();
    const std::size_t np = h.phases_rad.size();
    for (std::size_t a = 0; a < h.amplitudes_rad.size(); ++a) {
      json rj = json::array(), rv = json::array(), rrj = json::array(), rrv = json::array();
      for (std::size_t p = 0; p < np; ++p) {
        const auto& pt = h.points[a * np + p];
        rj.push_back(pt.done ? json(pt.j) : json(nullptr));
        rv.push_back(pt.done ? json(pt.v) : json(nullptr));
        rrj.push_back(pt.done ? json(pt.reduction_j) : json(nullptr));
        rrv.push_back(pt.done ? json(pt.reduction_v) : json(nullptr));
      }
      gj.push_back(rj), gv.push_back(rv), grj.push_back(rrj), grv.push_back(rrv);
    }
    json best = nullptr;
    if (h.best >= 0) {
      const auto& b = h.points[h.best];
      best = {{"amplitude_deg", b.amplitude_rad * kDegPerRad}, {"phase_deg", b.phase_rad * kDegPerRad},
              {"sine_deg", b.sine_rad * kDegPerRad},           {"cosine_deg", b.cosine_rad * kDegPerRad},
              {"j", b.j},                                      {"v", b.v},
              {"reduction_j", b.reduction_j},                  {"reduction_v", b.reduction_v}};
    }
    hs.push_back({{"harmonic", h.harmonic}, {"amplitudes_deg", amps}, {"phases_deg", phases}, {"j", gj}, {"v", gv},
                  {"reduction_j", grj}, {"reduction_v", grv}, {"best", best}});
  }
  out["harmonics"] = hs;
  json st = statistics(s.work, s.wall_time_s);
  st["points"] = s.points;
  st["points_done"] = s.points_done;
  st["threads"] = s.threads;
  out["statistics"] = st;
  require_finite(out);
  return out;
}

json run_sweep(const json& body, const Limits& limits, const std::function<void(double)>& progress,
               const std::atomic<bool>* cancel) {
  return encode_sweep(run_sweep(decode_sweep_request(body, limits), limits, progress, cancel));
}

}  // namespace cyclo::api
