#include "cyclo/api/stall_parameters.h"

#include <cmath>
#include <stdexcept>

#include "cyclo/rotor/separation.h"

namespace cyclo::api {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

json table_doc(const rotor::UaTableParameters& t, rotor::SeparationConstruction construction) {
  json d = {{"reynolds", t.reynolds}, {"usable", t.usable}};
  if (!t.usable) {
    d["reason"] = t.reason;
    return d;
  }
  d["alpha_0_deg"] = t.alpha0 * kDeg;
  d["lift_slope_per_rad"] = t.c_lalpha;
  d["normal_force_slope_per_rad"] = t.c_nalpha;
  d["cd0"] = t.cd0;
  d["cm0"] = t.cm0;
  d["alpha_1_deg"] = t.alpha1 * kDeg;
  d["alpha_2_deg"] = t.alpha2 * kDeg;
  d["cn1"] = t.cn1;
  d["cn2"] = t.cn2;
  d["alpha_upper_deg"] = t.alpha_upper * kDeg;
  d["alpha_lower_deg"] = t.alpha_lower * kDeg;
  if (construction == rotor::SeparationConstruction::monotone) {
    d["f_st_zero_upper_deg"] = t.alpha_f_zero_upper * kDeg;
    d["f_st_zero_lower_deg"] = t.alpha_f_zero_lower * kDeg;
  }
  json alpha = json::array();
  for (double a : t.alpha_rad) alpha.push_back(a * kDeg);
  d["separation"] = {{"alpha_deg", alpha}, {"f_st", t.f_st}, {"c_fs", t.c_fs}};
  return d;
}

}  // namespace

json encode_dynamic_stall_parameters(const rotor::Aerofoil& aerofoil, const rotor::DynamicStallOptions& options) {
  const rotor::DynamicStallTables tables(aerofoil, options.formulation, options.construction);
  json list = json::array();
  for (const auto& t : tables.report()) list.push_back(table_doc(t, options.construction));
  return {{"formulation", rotor::to_string(options.formulation)},
          {"f_st", rotor::to_string(options.construction)},
          {"separation_on", rotor::uses_normal_force(options.formulation) ? "cn" : "cl"},
          {"T_f0", options.T_f0},
          {"T_p", options.T_p},
          {"T_V0", options.T_V0},
          {"T_VL", options.T_VL},
          {"tables", list}};
}

}  // namespace cyclo::api
