// Aerofoils stored by name (issue 14 item 4): the document that defines one, its summary, its polar plot, and
// the resolution of a stored name in rotor.aerofoil. The service stores them (POST /v1/aerofoils) and gives
// every operation a lookup through Limits::aerofoils; the core only ever sees a parsed rotor::Aerofoil.
//
//   {"name": "naca0018-bath", "description": "tunnel polars, 2026",
//    "format": "csv", "reynolds": 40000, "text": "alpha_deg,cl,cd\n-180,0,0.02\n..."}
//   {"name": "...", "format": "aerodyn", "text": "<an AeroDyn v15 airfoil file, one or more tables>"}
//   {"name": "...", "format": "json",
//    "tables": [{"reynolds": 40000, "alpha_deg": [...], "cl": [...], "cd": [...], "cm": [...]}]}
//
// A bad table is 422 invalid_value naming the line (csv and aerodyn: the text's line, at /text; json: the
// row, at /tables/i/alpha_deg/j) and nothing is stored. The stored form is the aerofoil written as an AeroDyn
// file (rotor::write_aerodyn, which reads back to the same doubles), so a stored name and the table it was
// made from give the same model.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "cyclo/api/reader.h"
#include "cyclo/rotor/aerofoil.h"

namespace cyclo::api {

/// A stored aerofoil's AeroDyn text by name; nullopt when no aerofoil has that name.
using StoredAerofoils = std::function<std::optional<std::string>(const std::string& name)>;

/// 1-64 of A-Z a-z 0-9 . _ -, starting with a letter or digit (as calibration names).
bool valid_aerofoil_name(const std::string& name);

struct AerofoilDefinition {
  std::string name;
  std::string description;
  std::string aerodyn;  ///< the stored form
  json summary;         ///< encode_aerofoil of the parsed table
};

/// Reads a POST /v1/aerofoils body; every bad field (and every bad table) is a FieldError.
AerofoilDefinition decode_aerofoil_definition(const json& body);

/// {tables: [{reynolds, rows, alpha_min_deg, alpha_max_deg, has_cm, zero_lift_angle_deg, lift_slope_per_rad,
///  cl_max, alpha_cl_max_deg, cl_min, alpha_cl_min_deg, cd_min, alpha_cd_min_deg}], relative_thickness}
json encode_aerofoil(const rotor::Aerofoil& a);

/// The aerofoil back from its stored AeroDyn text (named `name`).
rotor::Aerofoil stored_aerofoil(const std::string& aerodyn, const std::string& name);

/// Resolves rotor.aerofoil given as a string: the stored aerofoil of that name. `pointer` is the member's
/// (/rotor/aerofoil). Throws FieldError(invalid_value) for a name that is not valid, not stored, or when
/// there is no store (`stored` empty: the CLI, where tables are given inline).
rotor::Aerofoil resolve_aerofoil_name(const json& value, const std::string& pointer, const StoredAerofoils& stored);

/// C_L, C_D and C_M against alpha (deg), one curve per Reynolds number, three panels with labelled axes.
std::string polar_svg(const rotor::Aerofoil& a);

}  // namespace cyclo::api
