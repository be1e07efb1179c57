#include <cmath>
#include <cstdint>
#include <cstring>

#include "cyclo/camgen/export.h"

namespace cyclo::camgen {
namespace {

void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_f32(std::string& s, double v) {
  const float f = static_cast<float>(v);
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  put_u32(s, u);  // STL is little-endian; so is the byte order written here
}

}  // namespace

std::string stl_binary(const TriangleMesh& mesh, std::string_view header) {
  std::string s;
  s.reserve(84 + 50 * mesh.triangles.size());
  std::string h(header.substr(0, 80));
  if (h.rfind("solid", 0) == 0) h = "cam " + h;  // a binary STL must not start with "solid"
  h.resize(80, ' ');
  s += h.substr(0, 80);
  put_u32(s, static_cast<std::uint32_t>(mesh.triangles.size()));
  for (const auto& t : mesh.triangles) {
    const auto& a = mesh.vertices_mm[t[0]];
    const auto& b = mesh.vertices_mm[t[1]];
    const auto& c = mesh.vertices_mm[t[2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (double& x : n) x = l > 0 ? x / l : 0.0;
    for (double x : n) put_f32(s, x);
    for (const auto* p : {&a, &b, &c})
      for (int k = 0; k < 3; ++k) put_f32(s, (*p)[k]);
    s.push_back('\0');
    s.push_back('\0');
  }
  return s;
}

}  // namespace cyclo::camgen
