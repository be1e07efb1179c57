// Writers for a generated cam: binary STL, 3MF, DXF R2000 and SVG previews, all in millimetres.
//
//   CamResult cam = generate_cam(schedule, options, rpm);
//   std::ofstream("cam.stl", std::ios::binary) << stl_binary(cam.mesh, "cyclo cam");
//   std::ofstream("cam.3mf", std::ios::binary) << threemf(cam.mesh, {.name = "cyclo cam", .created_at = "2026-12-15"});
//   std::ofstream("cam.dxf") << dxf_r2000(cam.geometry, {"eccentricity 13.50 mm", "3/rev 2.0 deg"});
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "cyclo/camgen/cam.h"

namespace cyclo::camgen {

/// Binary STL: 80-byte header (text truncated/padded), facet normals from the vertices.
std::string stl_binary(const TriangleMesh& mesh, std::string_view header);

/// What a 3MF package says about the part besides its mesh. Empty strings are left out.
struct ThreeMfInfo {
  std::string name;            ///< the object's name and the model's Title
  std::string part_number;     ///< object and build item partnumber (a request id or hash)
  std::string material = "PA12";  ///< the one base material, assigned to the whole object
  std::string request_id;      ///< who asked for it (a stored cam's id)
  std::string request_sha256;  ///< hex SHA-256 of the request's canonical JSON text
  std::string created_at;      ///< CreationDate (RFC 3339 UTC)
  std::string designer = "cyclo";
  std::string application = "cyclo";
  std::string description;     ///< first line(s) of Description; the fields above follow as key=value lines
};

/// 3MF (core specification 1.2, written by lib3mf): one mesh object in millimetres (unit="millimeter"), vertices
/// shared as the mesh indexes them, one build item without a transform, one base material (info.material)
/// assigned to the object. Metadata uses only the core specification's well-known names: Title (name),
/// Designer, Application, CreationDate, and Description holding the description then the lines material=,
/// units=millimetre, request_id=, request_sha256=, created_at=, triangles=. Coordinates are single precision
/// as in the STL. Throws std::invalid_argument for an empty mesh or a bad index, std::runtime_error when
/// lib3mf fails.
std::string threemf(const TriangleMesh& mesh, const ThreeMfInfo& info);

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
