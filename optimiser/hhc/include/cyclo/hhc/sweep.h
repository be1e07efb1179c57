// Amplitude x phase sweeps of single HHC harmonics (thesis figures 8.5 and 8.7 analogues).
//
// For each harmonic n, the grid theta_n = A sin(n (psi + phi)) with A over [min, max] (count values)
// and phi over one period [0, 360/n) deg (count values) is run through the full model; each point
// reports J = z^T z, V = sqrt(J) and both reductions against the baseline. A = 0 is the baseline
// itself and is not re-run.
//
//   hhc::SweepOptions o;                          // harmonics 1..16, 0..10 deg, 24 phases, 2 threads
//   std::atomic<bool> stop{false};
//   auto s = hhc::run_sweep(model, o, [](double f) { std::fprintf(stderr, "%3.0f%%\r", 100 * f); }, &stop);
//
// Work is shared by `threads` std::threads. `progress` (may be empty) is called with a non-decreasing
// fraction in [0, 1], never concurrently, possibly from a worker thread; it must not throw.
// Setting *cancel stops the sweep at the next point; the summary then says cancelled and holds the
// points finished so far (the others have done = false).
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "cyclo/hhc/response.h"

namespace cyclo::hhc {

struct SweepOptions {
  std::vector<int> harmonics = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  double min_amplitude_rad = 0.0;
  double max_amplitude_rad = 10.0 * rotor::kRadPerDeg;
  int amplitude_count = 11;  ///< values from min to max inclusive (1: min only)
  int phase_count = 24;      ///< values over [0, 2 pi / n)
  int threads = 2;
  /// Charged before every evaluation on every thread; when it stops the work, run_sweep throws its
  /// Interrupted once the threads have finished (the cancel flag instead returns the partial summary).
  const Budget* budget = nullptr;
  /// The issue names the member (cyclo/rotor/validation.h): {"harmonics", "2"}, {"max_amplitude_rad"}; an
  /// amplitude's carries its unit ("rad") and the given number.
  rotor::Validation validate() const;
  /// False with validate()'s message.
  bool IsValid(std::string* why) const;
  long point_count() const { return static_cast<long>(harmonics.size()) * amplitude_count * phase_count; }
};

struct SweepPoint {
  double amplitude_rad = 0, phase_rad = 0, sine_rad = 0, cosine_rad = 0;
  double j = 0, v = 0;
  double reduction_j = 0;  ///< 1 - J / J_baseline
  double reduction_v = 0;  ///< 1 - V / V_baseline
  bool converged = true;   ///< inflow fixed point
  bool done = false;
};

struct SweepHarmonic {
  int harmonic = 0;
  std::vector<double> amplitudes_rad, phases_rad;
  std::vector<SweepPoint> points;  ///< amplitude-major: points[a * phases + p]
  int best = -1;                   ///< index of the lowest J among finished points
};

struct SweepSummary {
  Evaluation baseline;
  double j_baseline = 0, v_baseline = 0;
  std::vector<SweepHarmonic> harmonics;
  bool cancelled = false;
  long points = 0;           ///< grid points in all
  long points_done = 0;
  Counters work;
  double wall_time_s = 0;
  int threads = 1;
};

SweepSummary run_sweep(const rotor::RotorModel& model, const SweepOptions& options,
                       const std::function<void(double fraction)>& progress, const std::atomic<bool>* cancel);

/// The grid laid out, nothing evaluated: every harmonic's amplitudes, phases and points (coordinates set,
/// done = false) as run_sweep reports them. The flat index of a point runs over the harmonics in order,
/// then points[a * phases + p] within each.
std::vector<SweepHarmonic> sweep_grid(const SweepOptions& options);

/// A sweep in chunks any process can run on its own: chunk [first, first + count) of the flat index.
/// The points of amplitude 0 (the baseline) are not run; the assembly fills them in.
struct SweepChunk {
  long first = 0;
  std::vector<double> j;          ///< J = z^T z of each point of the range (meaningful where done)
  std::vector<char> converged;    ///< inflow fixed point
  std::vector<char> done;         ///< evaluated (not: a baseline point, or cancelled before it)
  Counters work;
};

/// Runs one chunk single-threaded: one RotorResponse per harmonic the range touches, each warm-started from
/// the same baseline inflow as run_sweep's, so every point is the same function of its inputs (the same bits).
/// *cancel stops it at the next point (the rest stay not done); the budget's Interrupted propagates.
SweepChunk run_sweep_chunk(const rotor::RotorModel& model, const SweepOptions& options, long first, long count,
                           const std::atomic<bool>* cancel);

/// The summary of a chunked sweep: the baseline evaluated as run_sweep does, each chunk's points filled in by
/// run_sweep's formulas, the best point per harmonic. Throws std::invalid_argument when a point is in two
/// chunks, or (unless `cancelled`) when a point is in none. The work adds the chunks' counters (each chunk
/// solves its harmonics' baselines again, so the counts exceed run_sweep's); threads is options.threads.
SweepSummary assemble_sweep(const rotor::RotorModel& model, const SweepOptions& options,
                            const std::vector<SweepChunk>& chunks, bool cancelled);

}  // namespace cyclo::hhc
