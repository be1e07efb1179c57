// The CGAL part of camgen: the plate's cap triangulations and the independent mesh inspection.
// One kernel for everything: exact predicates, inexact constructions (no construction is needed:
// the triangulations only connect given vertices, and the inspection only asks predicates, apart
// from the volume, which is a sum of determinants).
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_mesh_to_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/boost/graph/helpers.h>

#include <deque>
#include <utility>
#include <vector>

#include "internal.h"

namespace cyclo::camgen {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

struct FaceInfo {
  int nesting = -1;
  bool in_domain() const { return nesting % 2 == 1; }
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Crossing constraints would need constructed points; they throw instead (a failed draft).
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>;

/// Nesting depth of each face in the constraint loops (the CGAL polygon-triangulation recipe):
/// odd depths are material.
void mark_domains(CDT& cdt) {
  for (auto f : cdt.all_face_handles()) f->info().nesting = -1;
  std::deque<std::pair<CDT::Face_handle, int>> seeds{{cdt.infinite_face(), 0}};
  while (!seeds.empty()) {
    auto [start, level] = seeds.front();
    seeds.pop_front();
    if (start->info().nesting != -1) continue;
    std::deque<CDT::Face_handle> queue{start};
    while (!queue.empty()) {
      CDT::Face_handle f = queue.front();
      queue.pop_front();
      if (f->info().nesting != -1) continue;
      f->info().nesting = level;
      for (int i = 0; i < 3; ++i) {
        CDT::Face_handle n = f->neighbor(i);
        if (n->info().nesting != -1) continue;
        if (cdt.is_constrained({f, i})) {
          seeds.emplace_back(n, level + 1);
        } else {
          queue.push_back(n);
        }
      }
    }
  }
}

struct Loop {
  const Polyline* line;
  int first_index;  // mesh index of line->points[0] at this cap's height
};

/// Triangulates the material between the loops, appending triangles (counter-clockwise seen from
/// +Z, or clockwise when flip) that use only the loops' own vertices.
bool triangulate_cap(const std::vector<Loop>& loops, bool flip, std::vector<std::array<int, 3>>* out,
                     std::string* why) {
  CDT cdt;
  try {
    for (const Loop& l : loops) {
      const auto& pts = l.line->points;
      std::vector<CDT::Vertex_handle> vh;
      vh.reserve(pts.size());
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const std::size_t before = cdt.number_of_vertices();
        CDT::Vertex_handle v = cdt.insert(K::Point_2(pts[i].x, pts[i].y));
        if (cdt.number_of_vertices() == before) {
          *why = "two outline vertices coincide";
          return false;
        }
        v->info() = l.first_index + static_cast<int>(i) + 1;  // 1-based; 0 would be a vertex nobody gave
        vh.push_back(v);
      }
      for (std::size_t i = 0; i < vh.size(); ++i) cdt.insert_constraint(vh[i], vh[(i + 1) % vh.size()]);
    }
  } catch (const std::exception&) {
    *why = "outlines cross each other (groove, holes, bore or edge overlap)";
    return false;
  }
  mark_domains(cdt);
  for (auto f : cdt.finite_face_handles()) {
    if (!f->info().in_domain()) continue;
    std::array<int, 3> t{};
    for (int i = 0; i < 3; ++i) {
      const int info = f->vertex(i)->info();
      if (info <= 0) {
        *why = "a triangulation vertex is not an outline vertex";
        return false;
      }
      t[i] = info - 1;
    }
    if (flip) std::swap(t[1], t[2]);
    out->push_back(t);
  }
  return true;
}

/// Side wall between two rings of one loop (indices lo + i and hi + i). material_left: the solid is
/// on the left of the loop's counter-clockwise direction (outer edge, inner groove wall).
void side_wall(std::size_t n, int lo, int hi, bool material_left, std::vector<std::array<int, 3>>* out) {
  for (std::size_t i = 0; i < n; ++i) {
    const int a = static_cast<int>(i), b = static_cast<int>((i + 1) % n);
    if (material_left) {
      out->push_back({lo + a, lo + b, hi + b});
      out->push_back({lo + a, hi + b, hi + a});
    } else {
      out->push_back({lo + b, lo + a, hi + a});
      out->push_back({lo + b, hi + a, hi + b});
    }
  }
}

}  // namespace

namespace detail {

double polygon_area(const Polyline& p) {
  double a = 0.0;
  const std::size_t n = p.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& u = p.points[i];
    const Point2& v = p.points[(i + 1) % n];
    a += u.x * v.y - v.x * u.y;
  }
  return 0.5 * a;
}

bool build_mesh(const CamGeometry& g, TriangleMesh* mesh, std::string* why) {
  mesh->vertices_mm.clear();
  mesh->triangles.clear();
  auto ring = [&](const Polyline& l, double z) {
    const int first = static_cast<int>(mesh->vertices_mm.size());
    for (const Point2& p : l.points) mesh->vertices_mm.push_back({p.x, p.y, z});
    return first;
  };
  const double top = g.plate_thickness_mm, floor = g.plate_thickness_mm - g.groove_depth_mm;

  // Loops that run through the whole plate, and the two groove walls.
  std::vector<const Polyline*> through{&g.outline, &g.bore};
  for (const auto& h : g.holes) through.push_back(&h);
  std::vector<Loop> bottom_loops, top_loops;
  for (const Polyline* l : through) {
    const int b = ring(*l, 0.0), t = ring(*l, top);
    bottom_loops.push_back({l, b});
    top_loops.push_back({l, t});
    side_wall(l->points.size(), b, t, l == &g.outline, &mesh->triangles);
  }
  std::vector<Loop> floor_loops;
  for (const Polyline* l : {&g.outer_wall, &g.inner_wall}) {
    const int f = ring(*l, floor), t = ring(*l, top);
    floor_loops.push_back({l, f});
    top_loops.push_back({l, t});
    side_wall(l->points.size(), f, t, l == &g.inner_wall, &mesh->triangles);
  }
  return triangulate_cap(bottom_loops, true, &mesh->triangles, why) &&
         triangulate_cap(top_loops, false, &mesh->triangles, why) &&
         triangulate_cap(floor_loops, false, &mesh->triangles, why);
}

}  // namespace detail

MeshReport inspect_mesh(const TriangleMesh& mesh) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  MeshReport r;
  r.built = !mesh.triangles.empty();
  r.vertex_count = mesh.vertices_mm.size();
  r.triangle_count = mesh.triangles.size();
  if (!r.built) {
    r.message = "no triangles";
    return r;
  }
  std::vector<K::Point_3> points;
  points.reserve(mesh.vertices_mm.size());
  for (const auto& v : mesh.vertices_mm) points.emplace_back(v[0], v[1], v[2]);
  std::vector<std::array<std::size_t, 3>> polygons;
  polygons.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    polygons.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2])});
  }
  r.two_manifold = PMP::is_polygon_soup_a_polygon_mesh(polygons);
  if (!r.two_manifold) {
    r.message = "the triangles do not form a 2-manifold (an edge is shared by other than two triangles, or "
                "orientations disagree)";
    return r;
  }
  Mesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
  r.closed = CGAL::is_closed(sm);
  r.self_intersecting = PMP::does_self_intersect(sm);
  if (r.closed && !r.self_intersecting) {
    r.outward_oriented = PMP::is_outward_oriented(sm);
    r.volume_mm3 = PMP::volume(sm);
  }
  if (!r.closed) r.message = "the mesh has boundary edges";
  else if (r.self_intersecting) r.message = "the mesh intersects itself";
  else if (!r.outward_oriented) r.message = "the mesh's normals point inwards";
  return r;
}

}  // namespace cyclo::camgen
