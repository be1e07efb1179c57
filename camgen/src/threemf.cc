// 3MF writer (lib3mf 1.x C interface). lib3mf stays inside this file.
#include <Model/COM/NMR_DLLInterfaces.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cyclo/camgen/export.h"

namespace cyclo::camgen {
namespace {

struct Release {
  void operator()(NMR::PLib3MFBase* p) const {
    if (p) NMR::lib3mf_release(p);
  }
};
using Handle = std::unique_ptr<NMR::PLib3MFBase, Release>;

[[noreturn]] void fail(NMR::PLib3MFBase* on, const char* what, LIB3MFRESULT r) {
  std::string msg = std::string("3MF writer: ") + what + " failed (lib3mf error " + std::to_string(static_cast<unsigned>(r));
  DWORD code = 0;
  LPCSTR text = nullptr;
  if (on && NMR::lib3mf_getlasterror(on, &code, &text) == LIB3MF_OK && text && *text) msg += std::string(": ") + text;
  throw std::runtime_error(msg + ")");
}

void check(LIB3MFRESULT r, NMR::PLib3MFBase* on, const char* what) {
  if (r != LIB3MF_OK) fail(on, what, r);
}

std::string description(const ThreeMfInfo& info, std::size_t triangles) {
  std::string d = info.description;
  const auto line = [&d](const std::string& k, const std::string& v) {
    if (v.empty()) return;
    if (!d.empty()) d += '\n';
    d += k + "=" + v;
  };
  line("material", info.material);
  line("units", "millimetre");
  line("request_id", info.request_id);
  line("request_sha256", info.request_sha256);
  line("created_at", info.created_at);
  line("triangles", std::to_string(triangles));
  return d;
}

}  // namespace

std::string threemf(const TriangleMesh& mesh, const ThreeMfInfo& info) {
  if (mesh.triangles.empty()) throw std::invalid_argument("3MF writer: the mesh has no triangles");
  std::vector<NMR::MODELMESHVERTEX> vertices(mesh.vertices_mm.size());
  for (std::size_t i = 0; i < vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) vertices[i].m_fPosition[k] = static_cast<float>(mesh.vertices_mm[i][k]);
  std::vector<NMR::MODELMESHTRIANGLE> triangles(mesh.triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[i][k];
      if (v < 0 || static_cast<std::size_t>(v) >= vertices.size())
        throw std::invalid_argument("3MF writer: triangle " + std::to_string(i) + " names vertex " + std::to_string(v) +
                                    " of " + std::to_string(vertices.size()));
      triangles[i].m_nIndices[k] = static_cast<DWORD>(v);
    }

  NMR::PLib3MFModel* raw_model = nullptr;
  check(NMR::lib3mf_createmodel(&raw_model), nullptr, "creating the model");
  const Handle model(raw_model);
  check(NMR::lib3mf_model_setunit(raw_model, NMR::MODELUNIT_MILLIMETER), raw_model, "setting the unit");
  // Only the 3MF core specification's well-known metadata names: a name outside them must carry a declared
  // XML namespace, which lib3mf 1.x cannot declare. cyclo's own fields go into Description as key=value lines.
  const auto meta = [&](const char* key, const std::string& value) {
    if (!value.empty()) check(NMR::lib3mf_model_addmetadatautf8(raw_model, key, value.c_str()), raw_model, "adding metadata");
  };
  meta("Title", info.name);
  meta("Designer", info.designer);
  meta("Application", info.application);
  meta("CreationDate", info.created_at);
  meta("Description", description(info, mesh.triangles.size()));

  NMR::PLib3MFModelBaseMaterial* raw_material = nullptr;
  check(NMR::lib3mf_model_addbasematerialgroup(raw_model, &raw_material), raw_model, "adding the material group");
  const Handle material(raw_material);
  DWORD material_index = 0;
  check(NMR::lib3mf_basematerial_addmaterialutf8(raw_material, info.material.c_str(), 0xE8, 0xE4, 0xDA, &material_index),
        raw_material, "adding the material");
  // addmaterial leaves the alpha at 0 (fully transparent); sintered PA12 is opaque off-white.
  check(NMR::lib3mf_basematerial_setdisplaycolorrgba(raw_material, material_index, 0xE8, 0xE4, 0xDA, 0xFF), raw_material,
        "setting the material colour");
  DWORD material_group = 0;
  check(NMR::lib3mf_resource_getresourceid(raw_material, &material_group), raw_material, "reading the material id");

  NMR::PLib3MFModelMeshObject* raw_object = nullptr;
  check(NMR::lib3mf_model_addmeshobject(raw_model, &raw_object), raw_model, "adding the mesh object");
  const Handle object(raw_object);
  if (!info.name.empty()) check(NMR::lib3mf_object_setnameutf8(raw_object, info.name.c_str()), raw_object, "naming the object");
  if (!info.part_number.empty())
    check(NMR::lib3mf_object_setpartnumberutf8(raw_object, info.part_number.c_str()), raw_object, "setting the part number");
  check(NMR::lib3mf_meshobject_setgeometry(raw_object, vertices.data(), static_cast<DWORD>(vertices.size()),
                                            triangles.data(), static_cast<DWORD>(triangles.size())),
        raw_object, "setting the mesh");
  NMR::PLib3MFDefaultPropertyHandler* raw_properties = nullptr;
  check(NMR::lib3mf_object_createdefaultpropertyhandler(raw_object, &raw_properties), raw_object, "creating the property handler");
  const Handle properties(raw_properties);
  check(NMR::lib3mf_defaultpropertyhandler_setbasematerial(raw_properties, material_group, material_index), raw_properties,
        "assigning the material");

  NMR::PLib3MFModelBuildItem* raw_item = nullptr;
  check(NMR::lib3mf_model_addbuilditem(raw_model, raw_object, nullptr, &raw_item), raw_model, "adding the build item");
  const Handle item(raw_item);
  if (!info.part_number.empty())
    check(NMR::lib3mf_builditem_setpartnumberutf8(raw_item, info.part_number.c_str()), raw_item, "setting the build item's part number");

  NMR::PLib3MFModelWriter* raw_writer = nullptr;
  check(NMR::lib3mf_model_querywriter(raw_model, "3mf", &raw_writer), raw_model, "creating the writer");
  const Handle writer(raw_writer);
  ULONG64 size = 0;
  check(NMR::lib3mf_writer_getstreamsize(raw_writer, &size), raw_writer, "sizing the package");
  std::string out(static_cast<std::size_t>(size), '\0');
  check(NMR::lib3mf_writer_writetobuffer(raw_writer, reinterpret_cast<BYTE*>(out.data()), size), raw_writer,
        "writing the package");
  return out;
}

}  // namespace cyclo::camgen
