// The 3MF writer read back by lib3mf's own reader against the binary STL of the same mesh: the same triangle
// count, the same triangles and the same enclosed volume, both computed here from the triangles each file
// holds (divergence theorem), unit millimetre, the material and the metadata.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cyclo/camgen/export.h"
#include "test_util.h"
#include "threemf_reader.h"

namespace cyclo::camgen {
namespace {

using testing::area;
using testing::hhc_inputs;
using testing::meta;
using testing::Read3mf;
using testing::read_3mf;
using testing::read_stl;
using testing::schedule;
using testing::Triangle;
using testing::volume;

const CamResult& hhc_cam() {
  static const CamResult r = generate_cam(schedule(40.0, hhc_inputs()), CamOptions{}, 600.0);
  return r;
}

ThreeMfInfo info() {
  ThreeMfInfo i;
  i.name = "cyclo face cam: e = 13.500 mm, 3/rev 2.00 deg @ 10.0 deg";
  i.part_number = "01JF0000000000000000000000";
  i.request_id = "01JF0000000000000000000000";
  i.request_sha256 = std::string(64, 'a');
  i.created_at = "2026-12-15T18:00:00Z";
  i.description = "test cam";
  return i;
}

TEST(ThreeMf, ReadsBackWithTheStlsTrianglesAndVolume) {
  const CamResult& cam = hhc_cam();
  ASSERT_TRUE(cam.mesh_report.ok()) << cam.mesh_report.message;
  const std::vector<Triangle> stl = read_stl(stl_binary(cam.mesh, "cyclo cam"));
  ASSERT_EQ(stl.size(), cam.mesh.triangles.size());
  const Read3mf r = read_3mf(threemf(cam.mesh, info()));
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.warnings, 0u);
  EXPECT_EQ(r.unit, static_cast<DWORD>(NMR::MODELUNIT_MILLIMETER));
  EXPECT_EQ(r.mesh_objects, 1);
  EXPECT_EQ(r.build_items, 1);
  EXPECT_TRUE(r.manifold_and_oriented);  // lib3mf's own check, beside CGAL's in the mesh report
  ASSERT_EQ(r.triangles.size(), stl.size());
  EXPECT_EQ(r.vertex_count, cam.mesh.vertices_mm.size());  // shared vertices, as the mesh indexes them

  // Both files hold single-precision coordinates of the same vertices. lib3mf 1.8 prints them truncated (not
  // rounded) to 6 decimals, formatting in single precision (measured on this mesh: up to 1e-6 mm below 32 mm,
  // half an ulp above), and reads the text back to a float (half an ulp more).
  constexpr double kPrintTruncationMm = 1e-6;
  constexpr double kFloatRelative = 0x1p-23;  // one ulp of a float, relative
  double worst = 0, worst_allowed = 0;
  for (std::size_t i = 0; i < stl.size(); ++i)
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k) {
        const double d = std::abs(r.triangles[i][v][k] - stl[i][v][k]);
        const double allowed = kPrintTruncationMm + kFloatRelative * std::abs(stl[i][v][k]);
        ASSERT_LE(d, allowed) << "triangle " << i << " vertex " << v << " axis " << k;
        if (d > worst) worst = d, worst_allowed = allowed;
      }
  // The volume then differs by at most the surface area times the largest normal displacement of a vertex
  // (sqrt(3) x the per-axis bound at the largest coordinate).
  double max_abs = 0;
  for (const auto& t : stl)
    for (const auto& p : t)
      for (double x : p) max_abs = std::max(max_abs, std::abs(x));
  const double a = area(stl);
  const double volume_tolerance_mm3 = a * std::sqrt(3.0) * (kPrintTruncationMm + kFloatRelative * max_abs);
  const double v_stl = volume(stl), v_3mf = volume(r.triangles);
  EXPECT_NEAR(v_3mf, v_stl, volume_tolerance_mm3) << "area " << a << " mm2, worst coordinate " << worst << " of "
                                                  << worst_allowed << " mm";
  RecordProperty("triangles", static_cast<int>(stl.size()));
  RecordProperty("volume_stl_mm3", std::to_string(v_stl));
  RecordProperty("volume_3mf_mm3", std::to_string(v_3mf));
  RecordProperty("volume_tolerance_mm3", std::to_string(volume_tolerance_mm3));
  RecordProperty("worst_coordinate_mm", std::to_string(worst));
  EXPECT_GT(v_stl, 0.0);  // outward triangles enclose a positive volume
  // And the STL is the mesh CGAL measured in double precision, rounded to the nearest float (half an ulp).
  EXPECT_NEAR(v_stl, cam.mesh_report.volume_mm3, a * std::sqrt(3.0) * 0.5 * kFloatRelative * max_abs);
}

TEST(ThreeMf, CarriesNameUnitMaterialAndMetadata) {
  const Read3mf r = read_3mf(threemf(hhc_cam().mesh, info()));
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.name, info().name);
  EXPECT_EQ(r.part_number, info().part_number);
  EXPECT_EQ(r.material_name, "PA12");
  EXPECT_TRUE(r.object_has_material);
  EXPECT_EQ(r.colour[3], 0xFF) << "the material's display colour must be opaque";
  EXPECT_EQ(meta(r, "Title"), info().name);
  EXPECT_EQ(meta(r, "CreationDate"), "2026-12-15T18:00:00Z");
  EXPECT_EQ(meta(r, "Designer"), "cyclo");
  EXPECT_EQ(meta(r, "Application"), "cyclo");
  const std::string d = meta(r, "Description");
  EXPECT_EQ(d.rfind("test cam\n", 0), 0u) << d;
  for (const std::string& line : std::vector<std::string>{"material=PA12", "units=millimetre", "request_id=01JF0000000000000000000000",
                                 "request_sha256=" + std::string(64, 'a'), "created_at=2026-12-15T18:00:00Z",
                                 "triangles=" + std::to_string(hhc_cam().mesh.triangles.size())})
    EXPECT_NE(d.find("\n" + line), std::string::npos) << line << " in\n" << d;
  // Only the core specification's well-known names: anything else would need a declared XML namespace.
  for (const auto& [k, v] : r.metadata)
    EXPECT_TRUE(k == "Title" || k == "Designer" || k == "Application" || k == "CreationDate" || k == "Description") << k;
}

TEST(ThreeMf, LeavesOutEmptyFields) {
  ThreeMfInfo i;
  i.created_at = "2026-12-15T18:00:00Z";
  const Read3mf r = read_3mf(threemf(hhc_cam().mesh, i));
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(meta(r, "Title"), "<absent>");
  const std::string d = meta(r, "Description");
  EXPECT_EQ(d.find("request_id="), std::string::npos) << d;
  EXPECT_EQ(d.rfind("material=PA12\n", 0), 0u) << d;
}

TEST(ThreeMf, RefusesAnEmptyOrBrokenMesh) {
  EXPECT_THROW(threemf(TriangleMesh{}, info()), std::invalid_argument);
  TriangleMesh m;
  m.vertices_mm = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 3}};
  EXPECT_THROW(threemf(m, info()), std::invalid_argument);
}

}  // namespace
}  // namespace cyclo::camgen
