#include "cyclo/hhc/sweep.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

namespace cyclo::hhc {

namespace {

/// A point from its J (v, both reductions against the baseline): the one formula run_sweep and
/// assemble_sweep share, so a chunked sweep reports the same bits.
void fill_point(SweepPoint& p, double j, bool converged, const SweepSummary& s) {
  p.j = j;
  p.v = std::sqrt(p.j);
  p.reduction_j = s.j_baseline > 0 ? 1.0 - p.j / s.j_baseline : 0.0;
  p.reduction_v = s.v_baseline > 0 ? 1.0 - p.v / s.v_baseline : 0.0;
  p.converged = converged;
  p.done = true;
}

void pick_best(SweepSummary& s) {
  for (auto& sh : s.harmonics) {
    for (std::size_t i = 0; i < sh.points.size(); ++i) {
      if (sh.points[i].done && (sh.best < 0 || sh.points[i].j < sh.points[sh.best].j)) sh.best = static_cast<int>(i);
    }
  }
}

void add_work(Counters& to, const Counters& c) {
  to.solves += c.solves, to.derivative_passes += c.derivative_passes, to.revolutions += c.revolutions;
}

}  // namespace

rotor::Validation SweepOptions::validate() const {
  using rotor::angle_issue;
  using rotor::FieldIssue;
  if (auto v = validate_harmonics(harmonics)) return v;
  if (!(min_amplitude_rad >= 0) || !std::isfinite(min_amplitude_rad))
    return angle_issue({"min_amplitude_rad"}, "a number >= 0 (an amplitude)", min_amplitude_rad, "rad",
                       "the minimum amplitude must be >= 0");
  if (!(max_amplitude_rad >= min_amplitude_rad) || !std::isfinite(max_amplitude_rad))
    return angle_issue({"max_amplitude_rad"}, "an amplitude >= the minimum amplitude", max_amplitude_rad, "rad",
                       "the maximum amplitude must be >= the minimum");
  if (amplitude_count < 1)
    return FieldIssue{{"amplitude_count"}, "an integer >= 1 (amplitudes)", std::to_string(amplitude_count),
                      "the amplitude count must be >= 1"};
  if (amplitude_count > 1 && !(max_amplitude_rad > min_amplitude_rad))
    return FieldIssue{{"amplitude_count"}, "1 when the maximum amplitude equals the minimum",
                      std::to_string(amplitude_count), "several amplitudes need max > min"};
  if (phase_count < 1)
    return FieldIssue{{"phase_count"}, "an integer >= 1 (phases)", std::to_string(phase_count),
                      "the phase count must be >= 1"};
  if (threads < 1)
    return FieldIssue{{"threads"}, "an integer >= 1 (threads)", std::to_string(threads), "threads must be >= 1"};
  return std::nullopt;
}

bool SweepOptions::IsValid(std::string* why) const {
  const rotor::Validation v = validate();
  if (v && why) *why = v->message;
  return !v;
}

std::vector<SweepHarmonic> sweep_grid(const SweepOptions& o) {
  std::vector<SweepHarmonic> grid;
  for (int n : o.harmonics) {
    SweepHarmonic sh;
    sh.harmonic = n;
    for (int a = 0; a < o.amplitude_count; ++a) {
      const double f = o.amplitude_count == 1 ? 0.0 : double(a) / (o.amplitude_count - 1);
      sh.amplitudes_rad.push_back(o.min_amplitude_rad + f * (o.max_amplitude_rad - o.min_amplitude_rad));
    }
    for (int p = 0; p < o.phase_count; ++p) sh.phases_rad.push_back(2.0 * rotor::kPi / n * p / o.phase_count);
    for (int a = 0; a < o.amplitude_count; ++a) {
      for (int p = 0; p < o.phase_count; ++p) {
        SweepPoint pt;
        const auto hi = rotor::harmonic_from_polar(n, sh.amplitudes_rad[a], sh.phases_rad[p]);
        pt.amplitude_rad = sh.amplitudes_rad[a], pt.phase_rad = sh.phases_rad[p];
        pt.sine_rad = hi.sine_rad, pt.cosine_rad = hi.cosine_rad;
        sh.points.push_back(pt);
      }
    }
    grid.push_back(std::move(sh));
  }
  return grid;
}

SweepSummary run_sweep(const rotor::RotorModel& model, const SweepOptions& o,
                       const std::function<void(double)>& progress, const std::atomic<bool>* cancel) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  const auto t0 = std::chrono::steady_clock::now();
  SweepSummary s;
  s.threads = o.threads;
  s.points = o.point_count();

  // One response per harmonic (each holds the baseline inflow for warm starts).
  std::vector<std::unique_ptr<RotorResponse>> responses;
  for (int n : o.harmonics)
    responses.push_back(std::make_unique<RotorResponse>(
        model, std::vector<int>{n}, RotorResponse::Options{.warm_start = true, .pitch_extrema = false, .budget = o.budget}));
  s.baseline = responses[0]->Evaluate(Eigen::VectorXd::Zero(2), nullptr);
  s.j_baseline = s.baseline.z.squaredNorm();
  s.v_baseline = std::sqrt(s.j_baseline);
  auto fill = [&](SweepPoint& p, const Evaluation& e) { fill_point(p, e.z.squaredNorm(), e.converged, s); };

  s.harmonics = sweep_grid(o);
  struct Task { int h; int point; };
  std::vector<Task> tasks;
  for (std::size_t h = 0; h < s.harmonics.size(); ++h) {
    for (std::size_t i = 0; i < s.harmonics[h].points.size(); ++i) {
      SweepPoint& pt = s.harmonics[h].points[i];
      if (pt.amplitude_rad == 0.0) {
        fill(pt, s.baseline);  // the baseline itself
      } else {
        tasks.push_back({static_cast<int>(h), static_cast<int>(i)});
      }
    }
  }

  const long total = s.points;
  const long free_points = total - static_cast<long>(tasks.size());
  std::atomic<std::size_t> next{0};
  std::atomic<long> done{free_points};
  std::mutex progress_mutex;
  double reported = -1.0;
  auto report = [&](long d) {
    if (!progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    const double f = total ? double(d) / total : 1.0;
    if (f >= reported + 0.005 || (d == total && reported < 1.0)) {
      reported = std::max(reported, f);
      progress(reported);
    }
  };
  report(free_points);
  std::atomic<bool> stopped{false};  // one thread stopped (budget, or any exception): the others stop too
  std::exception_ptr interrupted;
  std::mutex interrupted_mutex;
  auto worker = [&] {
    try {
      for (;;) {
        if ((cancel && cancel->load()) || stopped.load()) return;
        const std::size_t i = next.fetch_add(1);
        if (i >= tasks.size()) return;
        const Task t = tasks[i];
        SweepPoint& pt = s.harmonics[t.h].points[t.point];
        Eigen::Vector2d u(pt.sine_rad, pt.cosine_rad);
        fill(pt, responses[t.h]->Evaluate(u, nullptr));
        report(done.fetch_add(1) + 1);
      }
    } catch (...) {  // rethrown on the calling thread: an exception must not end a std::thread
      std::lock_guard<std::mutex> lock(interrupted_mutex);
      if (!interrupted) interrupted = std::current_exception();
      stopped = true;
    }
  };
  const int extra = std::max(0, std::min<int>(o.threads, static_cast<int>(tasks.size())) - 1);
  std::vector<std::thread> pool;
  for (int i = 0; i < extra; ++i) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (interrupted) std::rethrow_exception(interrupted);

  s.cancelled = cancel && cancel->load() && done.load() < total;
  s.points_done = done.load();
  pick_best(s);
  for (const auto& r : responses) add_work(s.work, r->counters());
  s.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

SweepChunk run_sweep_chunk(const rotor::RotorModel& model, const SweepOptions& o, long first, long count,
                           const std::atomic<bool>* cancel) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  const long total = o.point_count();
  if (first < 0 || count < 0 || first + count > total)
    throw std::invalid_argument("sweep chunk [" + std::to_string(first) + ", " + std::to_string(first + count) +
                                ") is outside the grid of " + std::to_string(total) + " points");
  const long per_harmonic = static_cast<long>(o.amplitude_count) * o.phase_count;
  const std::vector<SweepHarmonic> grid = sweep_grid(o);
  SweepChunk c;
  c.first = first;
  c.j.assign(count, 0.0);
  c.converged.assign(count, 0);
  c.done.assign(count, 0);
  std::unique_ptr<RotorResponse> response;
  int response_h = -1;
  auto collect = [&] {
    if (response) add_work(c.work, response->counters());
  };
  try {
    for (long k = 0; k < count; ++k) {
      if (cancel && cancel->load()) break;
      const long flat = first + k;
      const int h = static_cast<int>(flat / per_harmonic);
      const SweepPoint& pt = grid[h].points[flat % per_harmonic];
      if (pt.amplitude_rad == 0.0) continue;  // the baseline: the assembly fills it in
      if (h != response_h) {  // one response per harmonic, as run_sweep: the same baseline inflow warm-starts it
        collect();
        response = std::make_unique<RotorResponse>(
            model, std::vector<int>{o.harmonics[h]},
            RotorResponse::Options{.warm_start = true, .pitch_extrema = false, .budget = o.budget});
        response_h = h;
      }
      const Evaluation e = response->Evaluate(Eigen::Vector2d(pt.sine_rad, pt.cosine_rad), nullptr);
      c.j[k] = e.z.squaredNorm();
      c.converged[k] = e.converged;
      c.done[k] = 1;
    }
  } catch (...) {
    collect();
    throw;
  }
  collect();
  return c;
}

SweepSummary assemble_sweep(const rotor::RotorModel& model, const SweepOptions& o, const std::vector<SweepChunk>& chunks,
                            bool cancelled) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  const auto t0 = std::chrono::steady_clock::now();
  SweepSummary s;
  s.threads = o.threads;
  s.points = o.point_count();
  const RotorResponse response(model, std::vector<int>{o.harmonics[0]},
                               RotorResponse::Options{.warm_start = true, .pitch_extrema = false, .budget = o.budget});
  s.baseline = response.Evaluate(Eigen::VectorXd::Zero(2), nullptr);
  s.j_baseline = s.baseline.z.squaredNorm();
  s.v_baseline = std::sqrt(s.j_baseline);
  s.harmonics = sweep_grid(o);
  const long per_harmonic = static_cast<long>(o.amplitude_count) * o.phase_count;
  std::vector<char> seen(static_cast<std::size_t>(s.points), 0);
  for (const SweepChunk& c : chunks) {
    const long n = static_cast<long>(c.j.size());
    if (c.first < 0 || c.first + n > s.points || c.done.size() != c.j.size() || c.converged.size() != c.j.size())
      throw std::invalid_argument("a sweep chunk does not fit the grid");
    for (long k = 0; k < n; ++k) {
      const long flat = c.first + k;
      if (seen[flat]) throw std::invalid_argument("sweep point " + std::to_string(flat) + " is in two chunks");
      seen[flat] = 1;
      if (c.done[k]) fill_point(s.harmonics[flat / per_harmonic].points[flat % per_harmonic], c.j[k], c.converged[k], s);
    }
    add_work(s.work, c.work);
  }
  for (auto& sh : s.harmonics)
    for (auto& pt : sh.points)
      if (pt.amplitude_rad == 0.0) fill_point(pt, s.j_baseline, s.baseline.converged, s);  // the baseline itself
  for (const auto& sh : s.harmonics)
    for (const auto& pt : sh.points) s.points_done += pt.done ? 1 : 0;
  if (!cancelled && s.points_done != s.points)
    throw std::invalid_argument("the sweep's chunks leave " + std::to_string(s.points - s.points_done) +
                                " points out");
  s.cancelled = cancelled && s.points_done < s.points;
  pick_best(s);
  add_work(s.work, response.counters());
  s.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace cyclo::hhc
