// The aerofoil on its own (issue 14 item 7): the chosen aerodynamics driven by a time series, as OpenFAST's
// UnsteadyAero driver runs it. `cyclo aerofoil-response` and POST /v1/aerofoil-responses.
//
//   {"aerodynamics": "dynamic_stall",                  // or "quasi_steady_table"
//    "dynamic_stall": {"formulation": "hgm", "f_st": "monotone", "integrator": "indicial", "T_f0": 3, ...},
//    "aerofoil": {"format": "aerodyn", "text": "..."},  // or a stored name (service); absent: NACA 0018
//    "chord_m": 0.05,
//    "time_series": {"time_s": [...], "alpha_deg": [...], "speed_m_s": [...], "pitch_rate_deg_s": [...]}}
//   ... or "time_series": {"csv": "time_s,alpha_deg,speed_m_s,pitch_rate_deg_s\n0,0,6.8,0\n..."}
//   ... or "sinusoidal": {"mean_deg": 10, "amplitude_deg": 10, "reduced_frequency": 0.1, "cycles": 6}
//
// alpha_deg is the three-quarter-chord angle alpha_34 (the quasi-steady angle, which carries the pitch rate);
// alpha_ac_deg (the quarter-chord angle) may be given per sample, else alpha_34 - omega c / (2 V) (the
// small-angle form of the two angles of a section pitching in a stream: they differ by the pitch rate's
// normal wash over half a chord). The Reynolds number per sample is `reynolds` if given, else
// V c / kinematic_viscosity_m2_s. "quasi_steady_table" reads the table at alpha_34 and Re; "dynamic_stall"
// runs rotor::run_time_series (steady start at the first sample, `substeps` steps between samples).
// The sinusoidal shorthand is rotor::sinusoidal_pitching (OpenFAST driver SimMod 1: pitching about mid-chord,
// speed_m_s default 6.8, steps_per_cycle 1440).
#pragma once

#include "cyclo/api/performance.h"
#include "cyclo/rotor/dynamic_stall.h"

#include <vector>

namespace cyclo::api {

/// The decoded request: the aerodynamics, the aerofoil, the chord and the time series (degrees resolved to radians).
struct AerofoilResponseRequest {
  bool dynamic = true;  ///< dynamic_stall; false: quasi_steady_table
  rotor::DynamicStallOptions options;
  rotor::Aerofoil aerofoil;
  double chord_m = 0.05;
  int substeps = 1;
  rotor::AerofoilTimeSeries series;
};

/// What the run gives: per sample C_L, C_D, C_M (quasi-steady table) or the model's outputs and states (dynamic stall).
struct AerofoilResponseResult {
  AerofoilResponseRequest request;
  std::vector<double> cl, cd, cm;       ///< quasi_steady_table only
  long reynolds_clamped_samples = 0;    ///< quasi_steady_table only (dynamic stall: counted from the samples)
  std::vector<rotor::DriverSample> samples;  ///< dynamic_stall only
};

/// The typed steps (api/operations.h): decode (every bad field a FieldError), run, encode.
AerofoilResponseRequest decode_aerofoil_response_request(const json& body, const Limits& limits = {});
AerofoilResponseResult run_aerofoil_response(const AerofoilResponseRequest& request, const Limits& limits = {});
json encode_aerofoil_response(const AerofoilResponseResult& result);

/// Decodes the whole request (every bad field a FieldError) without running it.
void validate_aerofoil_response(const json& body, const Limits& limits = {});

/// {aerodynamics, chord_m, samples, series: {time_s, alpha_deg, alpha_ac_deg, speed_m_s, pitch_rate_deg_s,
///  reynolds, cl, cd, cm, and for dynamic_stall cn, cc, alpha_e_deg, f, f_st_alpha_e, ua_weight, vortex_on,
///  x1_rad, x2_rad, x3, x4_f, x5_cn_vortex}, units}
json run_aerofoil_response(const json& body, const Limits& limits = {});

}  // namespace cyclo::api
