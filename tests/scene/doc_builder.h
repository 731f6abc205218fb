// Helpers that build ase::Documents by hand for the scene import tests.
#pragma once

#include <cmath>
#include <initializer_list>
#include <string>
#include <vector>

#include "asekit/ase/document.h"
#include "asekit/core/diagnostics.h"
#include "asekit/scene/scene.h"
#include "test_paths.h"

namespace asekit::test {

// Tolerances, named so each check says what it allows.
inline constexpr float kTmRounding = 1e-4f;      // 4-decimal rounding of the files
inline constexpr float kExact = 1e-5f;           // float round trips of exact data
inline constexpr double kRelPosition = 1e-3;     // world vs file vertex, relative to magnitude

inline ase::NodeTm tm_rows(const std::string& name, Vec3 r0, Vec3 r1, Vec3 r2, Vec3 r3) {
  ase::NodeTm tm;
  tm.node_name = name;
  tm.row[0] = r0;
  tm.row[1] = r1;
  tm.row[2] = r2;
  tm.row[3] = r3;
  for (bool& h : tm.has_row) h = true;
  return tm;
}
inline ase::NodeTm tm_translate(const std::string& name, Vec3 t) {
  return tm_rows(name, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, t);
}

inline ase::Object& add_object(ase::Document& doc, ase::ObjectKind kind, const std::string& name,
                               const std::string& parent = {}) {
  ase::Object o;
  o.kind = kind;
  o.name = name;
  o.parent = parent;
  o.has_parent = !parent.empty();
  o.loc = SourceLoc{static_cast<std::uint32_t>(10 * (doc.objects.size() + 1)), 1};
  o.tms.push_back(tm_translate(name, Vec3(0.f)));
  doc.objects.push_back(std::move(o));
  return doc.objects.back();
}

inline ase::Face face(std::uint32_t index, std::uint32_t a, std::uint32_t b, std::uint32_t c,
                      std::uint32_t smoothing = 0, std::int32_t mtlid = 0) {
  ase::Face f;
  f.index = index;
  f.v[0] = a;
  f.v[1] = b;
  f.v[2] = c;
  f.smoothing = smoothing;
  f.mtlid = mtlid;
  f.loc = SourceLoc{100 + index, 7};
  return f;
}

inline ase::IndexFace iface(std::uint32_t index, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  ase::IndexFace f;
  f.index = index;
  f.v[0] = a;
  f.v[1] = b;
  f.v[2] = c;
  f.loc = SourceLoc{200 + index, 9};
  return f;
}

inline ase::Mesh mesh(std::vector<Vec3> verts, std::vector<ase::Face> faces) {
  ase::Mesh m;
  m.vertices = std::move(verts);
  for (std::size_t i = 0; i < m.vertices.size(); ++i) m.vertex_index.push_back(static_cast<std::uint32_t>(i));
  m.faces = std::move(faces);
  m.declared_vertices = static_cast<int>(m.vertices.size());
  m.declared_faces = static_cast<int>(m.faces.size());
  m.loc = SourceLoc{50, 3};
  return m;
}

inline std::size_t count_code(const Diagnostics& d, const std::string& code) {
  std::size_t n = 0;
  for (const Diagnostic& e : d.entries()) n += e.code == code;
  return n;
}

inline bool near(const Vec3& a, const Vec3& b, float tol) { return glm::length(a - b) <= tol; }

inline bool near(const Mat4& a, const Mat4& b, float tol) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (std::abs(a[c][r] - b[c][r]) > tol) return false;
  return true;
}

// World-space geometric normal of triangle t of a mesh drawn with `world`.
inline Vec3 world_face_normal(const Mesh& m, const Mat4& world, std::size_t t) {
  const Vec3 a = transform_point(world, m.positions[m.indices[t * 3]]);
  const Vec3 b = transform_point(world, m.positions[m.indices[t * 3 + 1]]);
  const Vec3 c = transform_point(world, m.positions[m.indices[t * 3 + 2]]);
  return glm::cross(b - a, c - a);
}

// A local normal taken to world space with the normal matrix.
inline Vec3 world_normal(const Mat4& world, const Vec3& n) {
  const glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(world)));
  return nm * n;
}

}  // namespace asekit::test
