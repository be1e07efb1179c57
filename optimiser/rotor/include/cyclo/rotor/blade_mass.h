// Blade mass properties: what the inertial hub loads and the pitch-pin moment need (MODEL.md 11.3-11.4).
//
//   BladeMassProperties m;                        // the documented Bath-blade estimate below
//   m.blade_mass_kg = 0.040;                      // better: weigh the blade, fittings and pin bearing
//   m.cg_behind_pitch_axis_m = 0.004;             // balance it on a knife edge
//   m.pitch_inertia_kg_m2 = 1.2e-5;               // e.g. from a bifilar or torsion-pendulum swing
//   std::string why;
//   if (!m.IsValid(&why)) throw std::invalid_argument(why);
//
// Three numbers describe a rigid blade moving in the rotor plane: its mass m (with the end fittings and
// everything that pitches with it: pins and the pin bearing), the chordwise distance x_g of its centre of
// gravity behind the pitch axis (positive towards the trailing edge) and its moment of inertia I_p about the
// pitch axis. The hub force depends on m and on the mass moment m x_g only; the pin moment and the torque
// also on I_p. A spanwise CG offset or a CG off the chord line change nothing in the plane and are ignored.
//
// The default: an estimate, not a measurement. The Bath blade (NACA 0018, c = 50 mm, S = 230 mm, carbon
// skin on a foam core, aluminium end fittings) has no published mass, so `estimate_blade_mass` builds one
// from stated assumptions (`BladeConstruction`, each default with its reason):
//
//   section      NACA 00xx thickness y_t = 5 tau c (0.2969 sqrt(x) - 0.1260 x - 0.3516 x^2 + 0.2843 x^3
//                - 0.1015 x^4), integrated exactly (x = u^2 makes it a polynomial): area 0.685 tau c^2,
//                centroid, perimeter and the second moments about the pitch axis
//   skin         a shell on the outline: perimeter x skin thickness x laminate density, at the perimeter's
//                centroid, inertia from the line integral of the squared distance to the pitch axis
//   core         foam filling the section inside the skin
//   end fittings two aluminium plates of the section's outline (one per end)
//   pins         two steel pivot pins on the pitch axis, one steel pitch pin and its ball bearing at the pin
//                offset t = (x_pin - x_p) c behind the axis
//
// With the defaults this gives m = 20.7 g, x_g = 10.7 mm, I_p = 6.0e-6 kg m^2, m x_g = 2.22e-4 kg m:
//
//   part                    mass (g)   CG behind axis (mm)   I_p (kg m^2)
//   carbon skin              8.97          11.9               3.35e-6
//   foam core                3.38           8.2               0.68e-6
//   aluminium end fittings   4.99           8.5               1.08e-6
//   pivot pins               1.11           0                 0.00e-6
//   pitch pin                0.67          20.0               0.27e-6
//   pin bearing              1.60          20.0               0.64e-6
//
// (section: area 0.6851 tau c^2 = 308 mm^2 with its centroid at 0.420 c, perimeter 2.080 c with its centroid at
// 0.488 c). A blade of uniform construction has its CG near 0.42-0.49 c, 8-12 mm behind a quarter-chord pitch
// axis; only a leading-edge mass would bring it to the 4 mm that issue 13 quotes for a 40 g blade
// (m x_g = 1.6e-4 kg m). The estimate has about half that mass and 2.7 times that offset, so a mass moment
// 1.39 times larger. The hub force scales with m x_g, so that is the number a lab should measure: weigh its own
// blade (with fittings, pins and bearing) and find x_g by balancing it on a knife edge parallel to the span.
#pragma once

#include <string>
#include <vector>

#include "cyclo/rotor/validation.h"

namespace cyclo::rotor {

/// The estimate's values (the defaults of BladeMassProperties), computed once from BladeConstruction{}.
double default_blade_mass_kg();
double default_cg_behind_pitch_axis_m();
double default_pitch_inertia_kg_m2();

struct BladeMassProperties {
  double blade_mass_kg = default_blade_mass_kg();                    ///< m, with fittings, pins and pin bearing
  double cg_behind_pitch_axis_m = default_cg_behind_pitch_axis_m();  ///< x_g, chordwise, + towards the TE
  double pitch_inertia_kg_m2 = default_pitch_inertia_kg_m2();        ///< I_p, about the pitch axis

  /// m x_g (kg m): the only mass property the hub force depends on besides m itself.
  double mass_moment_kg_m() const { return blade_mass_kg * cg_behind_pitch_axis_m; }
  /// False with a reason naming the field for: negative or non-finite mass or inertia, a non-finite x_g, or an
  /// inertia below m x_g^2 (the parallel-axis theorem: the inertia about the CG cannot be negative).
  Validation validate() const;
  bool IsValid(std::string* why) const;
};

/// Integrals of a NACA 00xx section of chord c, per unit span, with x from the leading edge along the chord
/// and y across it (closed-form polynomial integrals after x = c u^2).
struct AerofoilSection {
  double chord_m = 0.0, thickness_ratio = 0.0;
  double area_m2 = 0.0;                 ///< 0.685 tau c^2
  double area_centroid_from_le_m = 0.0;
  double area_second_moment_x_m4 = 0.0;  ///< integral of x^2 dA (about the leading edge)
  double area_second_moment_y_m4 = 0.0;  ///< integral of y^2 dA (about the chord line)
  double perimeter_m = 0.0;
  double perimeter_centroid_from_le_m = 0.0;
  double perimeter_second_moment_x_m3 = 0.0;  ///< integral of x^2 ds
  double perimeter_second_moment_y_m3 = 0.0;  ///< integral of y^2 ds

  /// Polar second moment of the area about a point on the chord line at x = a from the leading edge.
  double area_polar_moment_m4(double a_m) const;
  double perimeter_polar_moment_m3(double a_m) const;
  /// Radius of gyration of the area about its own centroid (m).
  double area_radius_of_gyration_m() const;
};
AerofoilSection naca00xx_section(double chord_m, double thickness_ratio);

/// The assumptions behind the default estimate. SI; densities in kg/m^3.
struct BladeConstruction {
  double chord_m = 0.050;                     ///< thesis table 3.1
  double span_m = 0.230;
  double thickness_ratio = 0.18;              ///< NACA 0018
  double pitch_axis_chord_fraction = 0.25;    ///< x_p
  double pitch_pin_chord_fraction = 0.65;     ///< x_pin
  double skin_thickness_m = 0.25e-3;          ///< two plies of ~100 g/m^2 carbon cloth in epoxy
  double skin_density_kg_m3 = 1500.0;         ///< carbon/epoxy laminate at ~50 % fibre volume
  double core_density_kg_m3 = 52.0;           ///< PMI foam of the Rohacell 51 class
  int end_fitting_count = 2;                  ///< one per blade end
  double end_fitting_thickness_m = 3.0e-3;    ///< aluminium plate of the section's outline
  double end_fitting_density_kg_m3 = 2700.0;  ///< aluminium alloy
  int pivot_pin_count = 2;                    ///< steel pins on the pitch axis, one per end
  double pivot_pin_diameter_m = 3.0e-3;
  double pivot_pin_length_m = 10.0e-3;
  double pitch_pin_diameter_m = 3.0e-3;       ///< steel pin at the pin offset, one blade end
  double pitch_pin_length_m = 12.0e-3;
  double pin_bearing_mass_kg = 1.6e-3;        ///< 623 deep-groove ball bearing (3 x 10 x 4 mm), catalogue order
  double steel_density_kg_m3 = 7850.0;

  bool IsValid(std::string* why) const;
};

/// One part of the estimate: mass, CG behind the pitch axis and inertia about the pitch axis.
struct MassComponent {
  std::string name;
  double mass_kg = 0.0;
  double cg_behind_pitch_axis_m = 0.0;
  double inertia_about_pitch_axis_kg_m2 = 0.0;
};

struct BladeMassEstimate {
  BladeMassProperties properties;
  std::vector<MassComponent> components;  ///< skin, core, end fittings, pivot pins, pitch pin, pin bearing
  AerofoilSection section;
};

/// The estimate from stated assumptions (see the header comment). Throws std::invalid_argument when
/// !construction.IsValid().
BladeMassEstimate estimate_blade_mass(const BladeConstruction& construction);

}  // namespace cyclo::rotor
