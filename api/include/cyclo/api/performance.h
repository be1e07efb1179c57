// The performance operation's documents: request -> rotor::PerformanceCase, PerformanceResult -> JSON.
// The CLI (`cyclo performance`) and the HTTP service (POST /v1/performance) both use exactly these.
//
// Other operations extend the performance request with one more top-level member: they call
// decode_case(root) on their Reader, read their own member, then root.finish().
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "cyclo/api/reader.h"
#include "cyclo/rotor/model.h"
#include "cyclo/rotor/vortex/rotor.h"

namespace cyclo::hhc {
class Budget;
}

namespace cyclo::api {

/// Limits on the work one request may ask for (documented in the contract).
struct Limits {
  int max_steps_per_revolution = 3600;
  int max_hhc_inputs = 16;
  int max_harmonic = 64;
  double max_hhc_amplitude_deg = 30.0;
  double max_rpm = 20000.0;
  // HHC operations (api/hhc.h).
  int max_sensitivity_harmonics = 32;     ///< columns = 2 x harmonics
  int max_optimisation_harmonics = 8;     ///< inputs = 2 x harmonics
  int max_optimisation_iterations = 1000; ///< Ipopt iterations
  int max_optimisation_evaluations = 20000;  ///< NLopt objective evaluations
  int max_sweep_harmonics = 32;
  long max_sweep_points = 100000;         ///< harmonics x amplitudes x phases
  int sweep_threads = 2;                  ///< worker threads per sweep
  // Cam output (api/cam.h): refused up front from an estimate, and after generation from the mesh. The
  // defaults pass the default plate at the finest chord tolerance (1e-4 mm: 55 000 triangles, 4.6 MB with the 3MF).
  long max_cam_triangles = 75000;         ///< triangles of the STL mesh
  std::size_t max_cam_bytes = 5u << 20;   ///< STL + 3MF + DXF + both SVGs
  /// Per request, not configuration: bounds on the model work (deadline, evaluations, cancellation),
  /// charged before every model evaluation. Null: unbounded (the CLI).
  const hhc::Budget* budget = nullptr;
  /// Per service, not a bound: the stored aerofoils by name (their AeroDyn text; api/aerofoil.h), so that
  /// rotor.aerofoil may name one in every operation. Empty: none stored (the CLI); a name is then an error.
  std::function<std::optional<std::string>(const std::string& name)> aerofoils;
};

/// Charges limits.budget for one model evaluation (nothing without a budget); throws hhc::Interrupted.
void charge(const Limits& limits);

/// The CPU time one model evaluation of the case is expected to take, s: for the vortex model its march,
/// scaled from the measured default case (11.6 s for 12 revolutions of 180 steps at 40 deg; README, "The
/// vortex model") as (steps x max_revolutions)^2, the march's cost growing with the vortices it sheds; 0 for
/// the blade-element models (milliseconds).
double estimated_evaluation_cpu_s(const rotor::PerformanceCase& c);

/// While it lives, on the calling thread: before each revolution of a marched model (the vortex model;
/// rotor::ScopedMarchObserver) the budget is checked (its deadline and cancellation: hhc::Interrupted, which
/// stops the march) and `progress` (may be empty) receives (marches begun - 1 + revolution / most) /
/// evaluations, clamped to [0, 1] and never decreasing. A model without a march calls neither.
class MarchWatch {
 public:
  MarchWatch(const Limits& limits, std::function<void(double)> progress, long evaluations);

 private:
  struct State {
    const hhc::Budget* budget = nullptr;
    std::function<void(double)> progress;
    long evaluations = 1, marches = 0;
    double last = 0.0;
  };
  std::shared_ptr<State> state_;
  rotor::ScopedMarchObserver scope_;
};

struct PerformanceRequest {
  rotor::PerformanceCase rotor_case;   ///< eccentricity resolved from the nominal amplitude if given
  double nominal_amplitude_deg = 0.0;  ///< positive peak of the baseline schedule
  /// The case as it was given (its members as canonical JSON, a stored aerofoil by its table): equal
  /// strings are equal cases (the key of the HHC sensitivity cache, api/hhc.h).
  std::string case_key;
};

/// Reads operating_point, hhc, rotor, air and model from `root` (marks them read; does not finish).
PerformanceRequest decode_case(Reader& root, const Limits& limits = {});

/// The rotor and air objects alone (for documents about measured data).
void decode_rotor(Reader r, rotor::RotorGeometry& g);
/// The same, with rotor.aerofoil as a stored name resolved through limits.aerofoils.
void decode_rotor(Reader r, rotor::RotorGeometry& g, const Limits& limits);
void decode_air(Reader r, rotor::AirProperties& a);

/// A whole performance request document.
PerformanceRequest decode_performance_request(const json& body, const Limits& limits = {});

/// The documents' harmonic input form {harmonic, sine_deg, cosine_deg, amplitude_deg, phase_deg}.
json encode_hhc_input(const rotor::HarmonicInput& h);

/// The response parts that other operations reuse.
json encode_pitch(const rotor::PerformanceResult& r, const rotor::PerformanceCase& c, double nominal_amplitude_deg,
                  std::span<const rotor::HarmonicInput> hhc);
json encode_mean(const rotor::PerformanceResult& r);
json encode_vibration(const rotor::Vibration& v);

/// The flow pictures of a vortex-model evaluation: azimuths, times, vortex counts and one SVG per frame
/// (vortex/svg.h, one circulation scale for all).
json encode_flow(std::span<const rotor::vortex::FlowSnapshot> frames);

/// The full performance response.
json encode_performance(const rotor::PerformanceResult& r, const PerformanceRequest& req);

/// Throws FieldError(kInfeasible) naming the first number in `result` that is not finite (NaN or an
/// infinity would reach the client as null): no answer, stored or sent, carries one.
void require_finite(const json& result);

/// The typed steps (api/operations.h): the evaluation on decoded parameters, and its document.
struct PerformanceAnswer {
  PerformanceRequest request;
  rotor::PerformanceResult result;
};
/// `progress` (may be empty): the vortex model's march per revolution (MarchWatch); the budget is checked
/// there too, so a cancelled job or a passed deadline stops a march within a revolution.
PerformanceAnswer run_performance(const PerformanceRequest& request, const Limits& limits,
                                  const std::function<void(double fraction)>& progress = {});
/// encode_performance, refused (require_finite) when a number is not finite.
json encode_performance_answer(const PerformanceAnswer& answer);

/// Runs a performance request end to end (decode, evaluate, encode).
json run_performance(const json& body, const Limits& limits = {});

}  // namespace cyclo::api
