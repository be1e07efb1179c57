// Shared inside camgen only.
#pragma once

#include <string>

#include "cyclo/camgen/cam.h"

namespace cyclo::camgen::detail {

/// Triangulated extrusion of the plate (caps by constrained Delaunay triangulation of the outlines,
/// side walls as quads). Returns false with a reason when the outlines cross.
bool build_mesh(const CamGeometry& g, TriangleMesh* mesh, std::string* why);

/// Signed area (mm^2, positive counter-clockwise) of a closed polyline.
double polygon_area(const Polyline& p);

}  // namespace cyclo::camgen::detail
