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

#include "cyclo/api/performance.h"
#include "cyclo/rig/calibration.h"
#include "cyclo/rig/identification.h"
#include "cyclo/rig/reduction.h"

namespace cyclo::api {

/// Reads a record object (units, arrays or csv); `with_rotation` false for tare records.
rig::Record decode_record(Reader r, bool with_rotation = true);

/// A transfer function: {"points": [{"frequency_hz", "magnitude", "phase_deg"}]} or
/// {"shaker": [{"frequency_hz", "units", "time", "input", "output"}]}.
rig::TransferFunction decode_transfer_function(Reader r);

/// POST /v1/reductions and `cyclo reduce`: revolutions, speed statistics, per-channel mean, phase-averaged
/// curve and scatter, harmonics with 95 % half-widths, coefficients with the measured air, the vibration
/// vector z (labels as the model's), and, with a calibration, the corrected harmonics.
json run_reduction(const json& body, const Limits& limits = {});

/// POST /v1/identifications and `cyclo identify`: the sensitivity matrix from perturbation runs (least
/// squares, residuals, condition number), the model's matrix beside it, and the single-step inputs.
json run_identification(const json& body, const Limits& limits = {});

}  // namespace cyclo::api
