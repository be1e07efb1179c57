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
#include "cyclo/hhc/sensitivity.h"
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
/// Its typed steps (api/operations.h). A calibration's transfer functions are built as it is decoded (tables
/// read, shaker records reduced), so its run step returns them as they are and the encoder writes the answer.
struct CalibrationRequest {
  std::optional<std::string> name;
  std::string description;
  struct Axis {
    std::string axis;    ///< fx, fy, mz
    std::string source;  ///< table or shaker
    rig::TransferFunction transfer_function;
  };
  std::vector<Axis> axes;  ///< in the order fx, fy, mz; at least one
};
CalibrationRequest decode_calibration_request(const json& body, const Limits& limits = {}, bool name_required = false);
json encode_calibration(const CalibrationRequest& calibration);

/// Finds a stored calibration by name: its "axes" object, or nullopt when there is none of that name.
using CalibrationLookup = std::function<std::optional<json>(const std::string& name)>;

/// A decoded record with where it came from (its pointer; CSV text or arrays), for errors found later.
struct DecodedRecord {
  rig::Record record;
  bool csv = false;
  std::string pointer;
};

/// The transfer functions of a reduction's "calibration": inline ({fx, fy, mz}) or a stored one by name.
struct ReductionCalibration {
  std::optional<rig::TransferFunction> axis[3];
  json name;  ///< the stored calibration's name, or null when inline
};

/// The reduction's typed steps (api/operations.h).
struct ReductionRequest {
  rotor::RotorGeometry rotor;
  rotor::AirProperties air;
  bool air_given = false;
  rig::ReductionOptions options;
  int vibration_harmonics = 4;
  DecodedRecord record;
  std::optional<DecodedRecord> tare_before, tare_after;
  ReductionCalibration calibration;
  std::string calibration_pointer;
};
struct ReductionResult {
  ReductionRequest request;
  rig::Reduction reduction;
  std::optional<std::vector<rig::CorrectedHarmonic>> corrected[3];  ///< fx, fy, mz: with a calibration of that axis
};
ReductionRequest decode_reduction_request(const json& body, const Limits& limits = {}, const CalibrationLookup& lookup = {},
                                          const std::string& base = "");
/// The reduction, its sample-rate check and the calibration's corrections (errors at the request's pointers).
ReductionResult run_reduction(const ReductionRequest& request);
json encode_reduction_result(const ReductionResult& result);

/// POST /v1/reductions and `cyclo reduce`: revolutions, speed statistics, per-channel mean, phase-averaged
/// curve and scatter, harmonics with 95 % half-widths, coefficients with the measured air, the vibration
/// vector z (labels as the model's), and, with a calibration, the corrected harmonics. "calibration" is
/// inline ({fx, fy, mz} transfer functions) or the name of a stored one, found with `lookup` (without a
/// lookup, as in the CLI, a name is an error that says so). Errors point into `body` read at `base` (the
/// document's own pointer when it is a member of another: a campaign run's "/reduction").
json run_reduction(const json& body, const Limits& limits = {}, const CalibrationLookup& lookup = {},
                   const std::string& base = "");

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
IdentificationRequest decode_identification_request(const json& body, const Limits& limits = {});
/// The operation's typed result: the fit, the single step on the identified matrix (inputs, predicted z, rank)
/// and, with compare_model, the model's matrix and its vibration at the single-step inputs.
struct IdentificationResult {
  IdentificationRequest request;
  std::vector<std::string> labels;  ///< the model's z labels
  rig::Identification identification;
  std::vector<rotor::HarmonicInput> inputs;  ///< the single step
  Eigen::VectorXd predicted_z;
  int rank = 0;
  std::optional<hhc::SensitivitySummary> model_sensitivity;
  std::optional<rotor::Vibration> model_at_single_step;
};
/// The operation on decoded parameters: too few or collinear runs are 422 infeasible at `runs_pointer`.
IdentificationResult run_identification(const IdentificationRequest& request, const Limits& limits,
                                        const std::string& runs_pointer = "/identification/runs");
json encode_identification(const IdentificationResult& result);
/// Both at once.
json identify(const IdentificationRequest& request, const Limits& limits, const std::string& runs_pointer);
/// One run {hhc, z} (errors under r's pointer): inputs at the identified harmonics only.
rig::IdentificationRun read_identification_run(Reader r, const std::vector<int>& harmonics, const std::vector<std::string>& labels);
/// A baseline {z}, and the optional "reference_z" member of `r`, in the model's labels.
Eigen::VectorXd read_baseline_z(Reader r, const std::vector<std::string>& labels);
Eigen::VectorXd read_reference_z(Reader& r, const std::vector<std::string>& labels);

}  // namespace cyclo::api
