// The experimental loop's documents (thesis 4.3-4.6, 8.4.4): reduction of measured rig records and
// identification of the sensitivity matrix from perturbation runs.
//
// A record states its units; nothing is assumed:
//
//   {"record": {"units": {"time": "s", "force": "N", "torque": "N m"},
//               "time": [...], "fx": [...], "fy": [...], "mz": [...], "pulse": [...]},
//    "air": {"pressure_pa": 100800, "temperature_k": 291.2}}
//
// or the same samples as CSV text with a header naming the columns: "csv": "time,fx,fy,mz,pulse\n...".
// Channel errors point into the document: /record/time/17, /record/csv (line 18), /record/units/force.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "cyclo/api/performance.h"
#include "cyclo/rig/calibration.h"
#include "cyclo/rig/identification.h"
#include "cyclo/rig/reduction.h"

namespace cyclo::api {

/// A reduction refuses a record sampled at fewer than this many samples per period of the highest harmonic
/// of its vibration vector (vibration_harmonics x blade count; 16/Rev by default) at the measured speed:
/// 422 out_of_range at the record's time channel.
inline constexpr int kMinSamplesPerPeriod = 4;

/// Reads a record object (units, arrays or csv); `with_rotation` false for tare records.
rig::Record decode_record(Reader r, bool with_rotation = true);

/// A transfer function: {"points": [{"frequency_hz", "magnitude", "phase_deg"}]} or
/// {"shaker": [{"frequency_hz", "units", "time", "input", "output"}]}. A resolved table (an axis of
/// run_calibration's "axes") reads as points too: its "source", "min_hz", "max_hz" and
/// "near_resonance_hz" are results, accepted and recomputed.
rig::TransferFunction decode_transfer_function(Reader r);

/// A stored calibration's name: 1 to 64 of [A-Za-z0-9._-], starting with a letter or digit (it is a
/// path segment of /v1/calibrations/{name}).
bool valid_calibration_name(const std::string& name);

/// POST /v1/calibrations and `cyclo calibrate`: {"name"?, "description"?, "fx"?, "fy"?, "mz"?} with at
/// least one axis, each a transfer function (table or shaker records). Answers {"name", "description",
/// "axes": {axis: {"source": "table"|"shaker", "min_hz", "max_hz", "near_resonance_hz": [...],
/// "points": [{"frequency_hz", "magnitude", "phase_deg"}]}}}; the phase is unwrapped. The "axes" object
/// is what the service stores, and it can be given inline as a reduction's "calibration".
/// With `name_required` (the service, which stores it under its name) a body without "name" is 422 at /name.
json run_calibration(const json& body, const Limits& limits = {}, bool name_required = false);

/// Finds a stored calibration by name: its "axes" object, or nullopt when there is none of that name.
using CalibrationLookup = std::function<std::optional<json>(const std::string& name)>;

/// POST /v1/reductions and `cyclo reduce`: revolutions, speed statistics, per-channel mean, phase-averaged
/// curve and scatter, harmonics with 95 % half-widths, coefficients with the measured air, the vibration
/// vector z (labels as the model's), and, with a calibration, the corrected harmonics. "calibration" is
/// inline ({fx, fy, mz} transfer functions) or the name of a stored one, found with `lookup` (without a
/// lookup, as in the CLI, a name is an error that says so).
json run_reduction(const json& body, const Limits& limits = {}, const CalibrationLookup& lookup = {});

/// POST /v1/identifications and `cyclo identify`: the sensitivity matrix from perturbation runs (least
/// squares, residuals, condition number), the model's matrix beside it, and the single-step inputs.
json run_identification(const json& body, const Limits& limits = {});

/// The identification's typed parameters (what run_identification decodes; a campaign builds them from its
/// stored runs, each read with its own pointer /runs/i).
struct IdentificationRequest {
  PerformanceRequest performance;
  std::vector<int> harmonics;
  Eigen::VectorXd baseline_z;
  std::vector<rig::IdentificationRun> runs;  ///< inputs in rad
  Eigen::VectorXd reference_z;               ///< zeros when not given
  bool compare_model = true;
};
/// The operation on decoded parameters: too few or collinear runs are 422 infeasible at `runs_pointer`.
json identify(const IdentificationRequest& request, const Limits& limits, const std::string& runs_pointer);
/// One run {hhc, z} (errors under r's pointer): inputs at the identified harmonics only.
rig::IdentificationRun read_identification_run(Reader r, const std::vector<int>& harmonics, const std::vector<std::string>& labels);
/// A baseline {z}, and the optional "reference_z" member of `r`, in the model's labels.
Eigen::VectorXd read_baseline_z(Reader r, const std::vector<std::string>& labels);
Eigen::VectorXd read_reference_z(Reader& r, const std::vector<std::string>& labels);

}  // namespace cyclo::api
