// The simulated campaign's documents (hhc/campaign_simulation.h): `cyclo simulate-campaign` and
// POST /v1/campaign-simulations (a job with progress and cancellation) run this one operation.
//
//   {"plant": {<a performance request: operating_point, hhc, rotor, air, model>},
//    "controller_model": {"model": {"apparent_mass": false}},   // the plant's document with these members
//                                                              // changed (RFC 7386 merge patch); absent = plant
//    "rig": {"measurement_sd": 7e-4, "cam_error_deg": 0.1,
//            "gains": [{"magnitude": 1.05, "phase_deg": -8}, ...]},   // one per (sine, cosine) pair of z
//    "start": {"strategy": "model_matrix" | "perturbations", "perturbation_deg": 3, "both_signs": false},
//    "controller": {"identification": "kalman", "update": "deterministic", "harmonics": [3], ...},
//    "seeds": {"first": 1, "count": 1}}
//
// Noise is in z units (the vibration vector's: force coefficients, MODEL 8); the answer gives the force
// reference (N per z unit) to convert. Every bad member is a FieldError at its pointer (a forgetting factor
// outside (0, 1] at /controller/forgetting_factor, a negative noise at /rig/measurement_sd, an unknown
// strategy at /controller/identification), raised before any work.
#pragma once

#include <atomic>
#include <functional>

#include "cyclo/api/performance.h"
#include "cyclo/hhc/campaign_simulation.h"

namespace cyclo::api {

/// Bounds of the simulation request (the contract states them).
inline constexpr int kMaxSimulationSeeds = 1000;
inline constexpr int kMaxSimulationIterations = 100;

struct SimulationRequest {
  PerformanceRequest plant, controller_model;
  hhc::CampaignSimulationOptions options;
  int seeds = 1;  ///< campaigns, seeds options.seed, options.seed + 1, ...
};

/// Reads a controller's settings object (the simulation's "controller" member; a stored campaign's controller)
/// for a model of case `c`: identification, update, limits, weights, noise, stopping rule. With `harmonics`
/// given (a campaign's), a "harmonics" member is refused and those are used. Does not check the options
/// against each other (ControllerOptions::IsValid does).
void decode_controller_settings(Reader o, hhc::ControllerOptions& options, const rotor::PerformanceCase& c,
                                const Limits& limits, const std::vector<int>* harmonics);

SimulationRequest decode_simulation_request(const json& body, const Limits& limits = {});

/// Runs the campaign of the first seed (per run: inputs, measured and true J and V, the prediction, the matrix
/// error; totals) and, for more than one seed, the Monte Carlo summary (median and 90th percentile of the cams
/// to 50, 90 and 99 % of V). `progress` gets non-decreasing fractions in [0, 1]; when *cancel becomes true the
/// work stops and the answer has "status": "cancelled" with what was finished.
json run_simulation(const json& body, const Limits& limits, const std::function<void(double)>& progress,
                    const std::atomic<bool>* cancel);

/// In chunks (api/chunked.h): with more than one seed, chunks 0 .. S-1 run kSimulationChunkSeeds seeds each and the
/// last chunk the reported campaign of the first seed; one seed is one chunk. The assembly is run_simulation's
/// document, the same member for member.
constexpr long kSimulationChunkSeeds = 25;
long simulation_chunk_count(const json& body, const Limits& limits);
json run_simulation_chunk(const json& body, long index, const Limits& limits, const std::function<void(double)>& progress,
                          const std::atomic<bool>* cancel);
json assemble_simulation(const json& body, const std::vector<json>& chunks, bool cancelled, const Limits& limits);

}  // namespace cyclo::api
