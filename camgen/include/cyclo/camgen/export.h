// Writers for a generated cam: binary STL, DXF R2000 and SVG previews, all in millimetres.
//
//   CamResult cam = generate_cam(schedule, options, rpm);
//   std::ofstream("cam.stl", std::ios::binary) << stl_binary(cam.mesh, "cyclo cam");
//   std::ofstream("cam.dxf") << dxf_r2000(cam.geometry, {"eccentricity 13.50 mm", "3/rev 2.0 deg"});
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "cyclo/camgen/cam.h"

namespace cyclo::camgen {

/// Binary STL: 80-byte header (text truncated/padded), facet normals from the vertices.
std::string stl_binary(const TriangleMesh& mesh, std::string_view header);

/// DXF R2000 (AC1015) written with dxflib: $INSUNITS = 4 (mm); closed LWPOLYLINEs on layers OUTLINE,
/// BORE, HOLES, NOTCH, GROOVE_INNER, GROOVE_OUTER and CENTRELINE; text_lines as TEXT entities on
/// layer TEXT beside the part.
std::string dxf_r2000(const CamGeometry& g, const std::vector<std::string>& text_lines);

/// Plan view seen from +Z (X right, Y up): plate, bore, holes, notch, groove, centreline, and the
/// baseline circle (radius L about E) dashed. caption goes under the drawing.
std::string preview_svg(const CamGeometry& g, std::string_view caption);

/// The groove centreline's radial departure from the baseline circle, |P - E| - L, against the rotor
/// azimuth psi, with its own (magnified) millimetre scale.
std::string departure_svg(const CamGeometry& g, std::string_view caption);

}  // namespace cyclo::camgen
