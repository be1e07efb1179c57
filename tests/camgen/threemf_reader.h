// Test-side readers of a cam's files, independent of the writers: a binary STL's triangles, a 3MF package read
// by lib3mf's reader (strict mode), and the volume and area the triangles enclose.
#pragma once

#include <Model/COM/NMR_DLLInterfaces.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace cyclo::camgen::testing {

using Triangle = std::array<std::array<double, 3>, 3>;

// The triangles of a binary STL: 80-byte header, uint32 count, 50 bytes per facet (normal, 3 vertices, attribute).
inline std::vector<Triangle> read_stl(const std::string& stl) {
  std::vector<Triangle> out;
  if (stl.size() < 84) return out;
  std::uint32_t n = 0;
  std::memcpy(&n, stl.data() + 80, 4);
  if (stl.size() != 84 + 50ull * n) return out;
  for (std::uint32_t i = 0; i < n; ++i) {
    Triangle t;
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k) {
        float f = 0;
        std::memcpy(&f, stl.data() + 84 + 50ull * i + 12 + 12 * v + 4 * k, 4);
        t[v][k] = f;
      }
    out.push_back(t);
  }
  return out;
}

// Signed volume enclosed by outward triangles: sum of a . (b x c) / 6.
inline double volume(const std::vector<Triangle>& ts) {
  double v = 0;
  for (const auto& [a, b, c] : ts)
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  return v / 6.0;
}

inline double area(const std::vector<Triangle>& ts) {
  double s = 0;
  for (const auto& [a, b, c] : ts) {
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    s += 0.5 * std::hypot(u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]);
  }
  return s;
}

struct Release {
  void operator()(NMR::PLib3MFBase* p) const {
    if (p) NMR::lib3mf_release(p);
  }
};
using Handle = std::unique_ptr<NMR::PLib3MFBase, Release>;

inline std::string utf8(NMR::PLib3MFBase* on, LIB3MFRESULT (*get)(NMR::PLib3MFBase*, LPSTR, ULONG, ULONG*)) {
  ULONG needed = 0;
  if (get(on, nullptr, 0, &needed) != LIB3MF_OK) return "<error>";
  std::string s(needed + 1, '\0');
  if (get(on, s.data(), needed + 1, &needed) != LIB3MF_OK) return "<error>";
  s.resize(needed);
  return s;
}

// What lib3mf reads from a 3MF package.
struct Read3mf {
  std::string error;
  DWORD unit = 99;
  int mesh_objects = 0, build_items = 0;
  std::string name, part_number;
  std::vector<Triangle> triangles;
  std::size_t vertex_count = 0;
  bool manifold_and_oriented = false;
  std::vector<std::pair<std::string, std::string>> metadata;
  std::string material_name;
  bool object_has_material = false;
  std::array<BYTE, 4> colour{};
  unsigned warnings = 0;
};

inline Read3mf read_3mf(std::string bytes) {
  using namespace NMR;
  Read3mf r;
  PLib3MFModel* raw_model = nullptr;
  if (lib3mf_createmodel(&raw_model) != LIB3MF_OK) return {.error = "createmodel"};
  const Handle model(raw_model);
  PLib3MFModelReader* raw_reader = nullptr;
  if (lib3mf_model_queryreader(raw_model, "3mf", &raw_reader) != LIB3MF_OK) return {.error = "queryreader"};
  const Handle reader(raw_reader);
  lib3mf_reader_setstrictmodeactive(raw_reader, true);
  if (lib3mf_reader_readfrombuffer(raw_reader, reinterpret_cast<BYTE*>(bytes.data()), bytes.size()) != LIB3MF_OK) {
    DWORD code = 0;
    LPCSTR msg = nullptr;
    lib3mf_getlasterror(raw_reader, &code, &msg);
    return {.error = std::string("read: ") + (msg ? msg : "?")};
  }
  lib3mf_reader_getwarningcount(raw_reader, &r.warnings);
  lib3mf_model_getunit(raw_model, &r.unit);

  DWORD count = 0;
  lib3mf_model_getmetadatacount(raw_model, &count);
  for (DWORD i = 0; i < count; ++i) {
    const auto get = [&](auto fn) {
      ULONG needed = 0;
      fn(raw_model, i, nullptr, 0, &needed);
      std::string s(needed + 1, '\0');
      fn(raw_model, i, s.data(), needed + 1, &needed);
      s.resize(needed);
      return s;
    };
    r.metadata.emplace_back(get(lib3mf_model_getmetadatakeyutf8), get(lib3mf_model_getmetadatavalueutf8));
  }

  DWORD material_group = 0;
  {
    PLib3MFModelResourceIterator* raw_it = nullptr;
    lib3mf_model_getbasematerials(raw_model, &raw_it);
    const Handle it(raw_it);
    BOOL more = false;
    if (raw_it && lib3mf_resourceiterator_movenext(raw_it, &more) == LIB3MF_OK && more) {
      PLib3MFModelResource* raw_res = nullptr;
      lib3mf_resourceiterator_getcurrent(raw_it, &raw_res);
      const Handle res(raw_res);
      lib3mf_resource_getresourceid(raw_res, &material_group);
      ULONG needed = 0;
      lib3mf_basematerial_getnameutf8(raw_res, 0, nullptr, 0, &needed);
      std::string s(needed + 1, '\0');
      lib3mf_basematerial_getnameutf8(raw_res, 0, s.data(), needed + 1, &needed);
      s.resize(needed);
      r.material_name = s;
      lib3mf_basematerial_getdisplaycolor(raw_res, 0, &r.colour[0], &r.colour[1], &r.colour[2], &r.colour[3]);
    }
  }

  PLib3MFModelResourceIterator* raw_it = nullptr;
  if (lib3mf_model_getmeshobjects(raw_model, &raw_it) != LIB3MF_OK) return {.error = "getmeshobjects"};
  const Handle it(raw_it);
  BOOL more = false;
  while (lib3mf_resourceiterator_movenext(raw_it, &more) == LIB3MF_OK && more) {
    ++r.mesh_objects;
    PLib3MFModelResource* raw_obj = nullptr;
    lib3mf_resourceiterator_getcurrent(raw_it, &raw_obj);
    const Handle obj(raw_obj);
    r.name = utf8(raw_obj, lib3mf_object_getnameutf8);
    r.part_number = utf8(raw_obj, lib3mf_object_getpartnumberutf8);
    DWORD nv = 0, nt = 0;
    lib3mf_meshobject_getvertexcount(raw_obj, &nv);
    lib3mf_meshobject_gettrianglecount(raw_obj, &nt);
    std::vector<MODELMESHVERTEX> v(nv);
    std::vector<MODELMESHTRIANGLE> t(nt);
    lib3mf_meshobject_getvertices(raw_obj, v.data(), nv, nullptr);
    lib3mf_meshobject_gettriangleindices(raw_obj, t.data(), nt, nullptr);
    r.vertex_count = nv;
    for (const auto& tri : t) {
      Triangle x;
      for (int a = 0; a < 3; ++a)
        for (int k = 0; k < 3; ++k) x[a][k] = v.at(tri.m_nIndices[a]).m_fPosition[k];
      r.triangles.push_back(x);
    }
    BOOL ok = false;
    lib3mf_meshobject_ismanifoldandoriented(raw_obj, &ok);
    r.manifold_and_oriented = ok;
    PLib3MFDefaultPropertyHandler* raw_ph = nullptr;
    if (lib3mf_object_createdefaultpropertyhandler(raw_obj, &raw_ph) == LIB3MF_OK) {
      const Handle ph(raw_ph);
      DWORD group = 0, index = 0;
      r.object_has_material = lib3mf_defaultpropertyhandler_getbasematerial(raw_ph, &group, &index) == LIB3MF_OK &&
                              group == material_group && index == 0;
    }
  }
  PLib3MFModelBuildItemIterator* raw_items = nullptr;
  lib3mf_model_getbuilditems(raw_model, &raw_items);
  const Handle items(raw_items);
  while (raw_items && lib3mf_builditemiterator_movenext(raw_items, &more) == LIB3MF_OK && more) ++r.build_items;
  return r;
}

inline std::string meta(const Read3mf& r, const std::string& key) {
  for (const auto& [k, v] : r.metadata)
    if (k == key) return v;
  return "<absent>";
}

}  // namespace cyclo::camgen::testing
