// The dynamic-stall parameters a run used (issue 14 item 3: "parameters derived from the table (alpha_0, lift
// slope, f_st, C_L,fs; the values used are reported)"): for each table of the aerofoil, what
// rotor::DynamicStallTables derives from it for the formulation and f_st construction (cyclo/rotor/separation.h,
// OpenFAST v4.0.5's CalculateUACoeffs), and the time constants. The performance response (model.aerodynamics
// "dynamic_stall") and the aerofoil-response (aerodynamics "dynamic_stall") carry it as
// "dynamic_stall_parameters".
//
//   {"formulation": "hgm", "f_st": "monotone", "separation_on": "cl", "T_f0": 3, "T_p": 1.7, "T_V0": 6, "T_VL": 11,
//    "tables": [{"reynolds": 40000, "usable": true, "alpha_0_deg": 0, "lift_slope_per_rad": 5.36288,
//                "normal_force_slope_per_rad": 5.36217, "cd0": 0.0214, "cm0": 0, "alpha_1_deg": 5.56, ...,
//                "separation": {"alpha_deg": [...], "f_st": [...], "c_fs": [...]}}, ...]}
//
// The derivation is deterministic: the same aerofoil and settings give the model's own tables (the rotor's
// DynamicStallModel and the aerofoil-response's build theirs the same way).
#pragma once

#include "cyclo/api/reader.h"
#include "cyclo/rotor/aerofoil.h"
#include "cyclo/rotor/dynamic_stall.h"

namespace cyclo::api {

/// The parameters derived from `aerofoil` for `options` (its formulation, construction and time constants).
json encode_dynamic_stall_parameters(const rotor::Aerofoil& aerofoil, const rotor::DynamicStallOptions& options);

}  // namespace cyclo::api
