// Independent readers agree with the writers: the DXF read back by ezdxf (Debian python3-ezdxf,
// recover mode with its auditor) and the STL checked by admesh. Both tools exit 0 even on bad files,
// so the tests read what they print.
#include "cyclo/camgen/export.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "test_util.h"

namespace cyclo::camgen {
namespace {

using testing::hhc_inputs;
using testing::run;
using testing::schedule;
using testing::TempDir;

const CamResult& hhc_cam() {
  static const CamResult r = generate_cam(schedule(40.0, hhc_inputs()), CamOptions{}, 600.0);
  return r;
}

constexpr const char* kEzdxfScript = R"PY(
import json, sys
from ezdxf import recover
doc, auditor = recover.readfile(sys.argv[1])
out = {"version": doc.dxfversion, "insunits": doc.header.get("$INSUNITS"),
       "errors": [e.message for e in auditor.errors],
       "layers": [l.dxf.name for l in doc.layers], "entities": []}
for e in doc.modelspace():
    d = {"type": e.dxftype(), "layer": e.dxf.layer}
    if e.dxftype() == "LWPOLYLINE":
        d["closed"] = bool(e.closed)
        d["count"] = len(e)
        d["points"] = [[p[0], p[1]] for p in e.get_points("xy")][:3]
    if e.dxftype() == "TEXT":
        d["text"] = e.dxf.text
    out["entities"].append(d)
print(json.dumps(out))
)PY";

TEST(Export, DxfReadsBackWithEzdxf) {
  const CamResult& r = hhc_cam();
  TempDir dir;
  const auto dxf = dir.write("cam.dxf", dxf_r2000(r.geometry, {"line one", "3/rev 2.0 deg"}));
  const auto script = dir.write("read.py", kEzdxfScript);
  const auto res = run("/usr/bin/python3 " + script.string() + " " + dxf.string() + " 2>&1");
  ASSERT_EQ(res.status, 0) << res.out;
  const auto j = nlohmann::json::parse(res.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << res.out;
  EXPECT_EQ(j["version"], "AC1015");  // R2000
  EXPECT_EQ(j["insunits"], 4);        // millimetres
  EXPECT_TRUE(j["errors"].empty()) << j["errors"].dump();
  std::map<std::string, int> per_layer;
  std::map<std::string, int> first_count;
  for (const auto& e : j["entities"]) {
    if (e["type"] == "LWPOLYLINE") {
      EXPECT_TRUE(e["closed"].get<bool>()) << e.dump();
      const std::string layer = e["layer"];
      ++per_layer[layer];
      first_count.emplace(layer, e["count"].get<int>());
    } else {
      EXPECT_EQ(e["type"], "TEXT");
      EXPECT_EQ(e["layer"], "TEXT");
      ++per_layer["TEXT"];
    }
  }
  for (const char* layer : {"OUTLINE", "BORE", "NOTCH", "GROOVE_INNER", "GROOVE_OUTER", "CENTRELINE"}) {
    EXPECT_EQ(per_layer[layer], 1) << layer;
    EXPECT_NE(std::find(j["layers"].begin(), j["layers"].end(), layer), j["layers"].end()) << layer;
  }
  EXPECT_EQ(per_layer["HOLES"], 6);
  EXPECT_EQ(per_layer["TEXT"], 2);
  EXPECT_EQ(first_count["GROOVE_INNER"], static_cast<int>(r.geometry.inner_wall.points.size()));
  EXPECT_EQ(first_count["OUTLINE"], static_cast<int>(r.geometry.outline.points.size()));
  // Coordinates survive in millimetres (the DXF writes 10 decimals).
  const auto& p0 = j["entities"][0]["points"][0];
  EXPECT_NEAR(p0[0].get<double>(), r.geometry.outline.points[0].x, 1e-9);
  EXPECT_NEAR(p0[1].get<double>(), r.geometry.outline.points[0].y, 1e-9);
}

std::string field(const std::string& text, const std::string& label) {
  // admesh prints "Label   :   original   final" and repairs in between by default, so the
  // original column is the file as written.
  const std::regex re(label + R"(\s*:\s*([-0-9.e+]+)\s+([-0-9.e+]+))");
  std::smatch m;
  return std::regex_search(text, m, re) ? m[1].str() : "";
}

std::string single(const std::string& text, const std::string& label) {
  const std::regex re(label + R"(\s*:\s*([-0-9.e+]+))");
  std::smatch m;
  return std::regex_search(text, m, re) ? m[1].str() : "";
}

TEST(Export, StlPassesAdmesh) {
  const CamResult& r = hhc_cam();
  const std::string stl = stl_binary(r.mesh, "cyclo cam test");
  ASSERT_EQ(stl.size(), 84 + 50 * r.mesh.triangles.size());
  std::uint32_t n = 0;
  std::memcpy(&n, stl.data() + 80, 4);
  EXPECT_EQ(n, r.mesh.triangles.size());
  TempDir dir;
  const auto path = dir.write("cam.stl", stl);
  const auto res = run("admesh " + path.string() + " 2>&1");
  ASSERT_EQ(res.status, 0) << res.out;
  ASSERT_NE(res.out.find("Binary STL"), std::string::npos) << res.out;
  EXPECT_EQ(field(res.out, "Number of facets"), std::to_string(r.mesh.triangles.size())) << res.out;
  EXPECT_EQ(field(res.out, "Total disconnected facets"), "0") << res.out;
  EXPECT_EQ(single(res.out, "Backwards edges"), "0") << res.out;
  EXPECT_EQ(single(res.out, "Degenerate facets"), "0") << res.out;
  EXPECT_EQ(single(res.out, "Edges fixed"), "0") << res.out;
  EXPECT_EQ(single(res.out, "Facets reversed"), "0") << res.out;
  EXPECT_EQ(single(res.out, "Normals fixed"), "0") << res.out;
  EXPECT_EQ(single(res.out, "Facets added"), "0") << res.out;
  EXPECT_EQ(single(res.out, "Facets removed"), "0") << res.out;
  EXPECT_EQ(single(res.out, "Number of parts"), "1") << res.out;
  // admesh's volume (single precision) against the analytic one: same 0.1% as the mesh test.
  const std::string vol = single(res.out, "Volume");
  ASSERT_FALSE(vol.empty()) << res.out;
  EXPECT_NEAR(std::stod(vol) / r.mesh_report.analytic_volume_mm3, 1.0, 1e-3);
}

TEST(Export, AdmeshNoticesABrokenStl) {
  // The parse above must be able to fail: drop one triangle and admesh reports disconnected facets.
  TriangleMesh broken = hhc_cam().mesh;
  broken.triangles.pop_back();
  TempDir dir;
  const auto path = dir.write("broken.stl", stl_binary(broken, "broken"));
  const auto res = run("admesh " + path.string() + " 2>&1");
  ASSERT_EQ(res.status, 0);
  EXPECT_NE(field(res.out, "Total disconnected facets"), "0") << res.out;
  EXPECT_NE(single(res.out, "Facets added"), "0") << res.out;
}

TEST(Export, SvgPreviewsCarryTheirParts) {
  const CamResult& r = hhc_cam();
  const std::string p = preview_svg(r.geometry, "HHC cam");
  EXPECT_EQ(p.rfind("<svg", 0), 0u);
  EXPECT_NE(p.find("stroke-dasharray"), std::string::npos);  // the baseline circle, dashed
  EXPECT_NE(p.find("</svg>"), std::string::npos);
  const std::string d = departure_svg(r.geometry, "departure");
  EXPECT_NE(d.find("rotor azimuth psi (deg)"), std::string::npos);
  EXPECT_NE(d.find("(mm)"), std::string::npos);
}

}  // namespace
}  // namespace cyclo::camgen
