// Line overlays: grid, axes, skeleton, boxes, normals, gizmos (all CPU-built
// line lists, uploaded once per frame into one growing buffer).
#include <algorithm>
#include <cmath>

#include "asekit/anim/pose.h"
#include "gl_internal.h"

namespace asekit::render {

namespace {

void line(std::vector<LineVertex>& out, const Vec3& a, const Vec3& b, const Vec4& c) {
  out.push_back({a, c});
  out.push_back({b, c});
}

void box_lines(std::vector<LineVertex>& out, const Bounds& b, const Mat4& m, const Vec4& c) {
  Vec3 p[8];
  for (int i = 0; i < 8; ++i) {
    p[i] = transform_point(m, Vec3((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y,
                                   (i & 4) ? b.max.z : b.min.z));
  }
  static const int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                    {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (const auto& e : kEdges) line(out, p[e[0]], p[e[1]], c);
}

void cross(std::vector<LineVertex>& out, const Vec3& p, float r, const Vec4& c) {
  line(out, p - Vec3(r, 0, 0), p + Vec3(r, 0, 0), c);
  line(out, p - Vec3(0, r, 0), p + Vec3(0, r, 0), c);
  line(out, p - Vec3(0, 0, r), p + Vec3(0, 0, r), c);
}

// 1, 2 or 5 times a power of ten, at least `x`.
float nice_step(float x) {
  const float p = std::pow(10.f, std::floor(std::log10(std::max(x, 1e-6f))));
  for (float m : {1.f, 2.f, 5.f, 10.f}) {
    if (m * p >= x) return m * p;
  }
  return 10.f * p;
}

// About 10 cells across the model's larger horizontal extent, 3x as wide as it,
// on the floor of `box`; every fifth line brighter.
void grid_lines(std::vector<LineVertex>& out, const Bounds& box, const Vec3& size) {
  const float extent = std::max({size.x, size.z, size.y * 0.5f, 1e-3f});
  const float step = nice_step(extent / 8.f);
  const int half = std::max(5, static_cast<int>(std::ceil(extent * 1.5f / step)));
  const Vec3 c = box.empty() ? Vec3(0.f) : (box.min + box.max) * 0.5f;
  const float y = box.empty() ? 0.f : box.min.y;
  const float cx = std::round(c.x / step) * step, cz = std::round(c.z / step) * step;
  const float e = static_cast<float>(half) * step;
  for (int i = -half; i <= half; ++i) {
    const float t = static_cast<float>(i) * step;
    const bool major = (static_cast<int>(std::lround((cx + t) / step)) % 5) == 0;
    const Vec4 col = major ? Vec4(0.55f, 0.57f, 0.6f, 0.9f) : Vec4(0.42f, 0.44f, 0.47f, 0.7f);
    line(out, Vec3(cx + t, y, cz - e), Vec3(cx + t, y, cz + e), col);
    const bool major_z = (static_cast<int>(std::lround((cz + t) / step)) % 5) == 0;
    const Vec4 colz = major_z ? Vec4(0.55f, 0.57f, 0.6f, 0.9f) : Vec4(0.42f, 0.44f, 0.47f, 0.7f);
    line(out, Vec3(cx - e, y, cz + t), Vec3(cx + e, y, cz + t), colz);
  }
}

void axes_lines(std::vector<LineVertex>& out, float radius) {
  const float l = radius * 0.3f;
  line(out, Vec3(0.f), Vec3(l, 0, 0), Vec4(0.95f, 0.2f, 0.2f, 1));
  line(out, Vec3(0.f), Vec3(0, l, 0), Vec4(0.2f, 0.9f, 0.2f, 1));
  line(out, Vec3(0.f), Vec3(0, 0, l), Vec4(0.25f, 0.4f, 1.f, 1));
}

// One instance's nodes, each at placement · world.
class InstanceLines {
 public:
  InstanceLines(const DrawInstance& di, const Overlays& o, float radius, LineBatch& out)
      : di_(di), sc_(di.model->scene()), o_(o), radius_(radius), out_(out) {}

  void node(std::size_t i) {
    const Node& n = sc_.nodes[i];
    const Mat4 wm = world(i);
    const bool selected = static_cast<std::int32_t>(i) == o_.selected;
    if (o_.skeleton && n.kind != NodeKind::kTarget) bone(n, Vec3(wm[3]), selected);
    if (n.mesh != kNone) {
      mesh(sc_.meshes[static_cast<std::size_t>(n.mesh)], wm, selected);
      return;
    }
    if (!o_.gizmos) return;
    if (n.helper != kNone) {
      helper(sc_.helpers[static_cast<std::size_t>(n.helper)], wm);
    } else if (n.shape != kNone) {
      shape(sc_.shapes[static_cast<std::size_t>(n.shape)], n, wm);
    } else if (n.camera != kNone) {
      camera(sc_.cameras[static_cast<std::size_t>(n.camera)], wm);
    } else if (n.light != kNone) {
      light(sc_.lights[static_cast<std::size_t>(n.light)], wm);
    }
  }

 private:
  Mat4 world(std::size_t i) const { return di_.placement * di_.worlds[i]; }
  float gizmo_size() const { return radius_ * 0.06f; }

  // The selected node's bones (its segments to its children) and joint in cyan.
  void bone(const Node& n, const Vec3& origin, bool selected) {
    const Vec4 cyan(0.2f, 0.95f, 1.f, 1.f);
    if (n.parent != kNone) {
      line(out_.on_top, Vec3(world(static_cast<std::size_t>(n.parent))[3]), origin,
           n.parent == o_.selected ? cyan : Vec4(1.f, 0.85f, 0.2f, 1.f));
    }
    cross(out_.on_top, origin, radius_ * (selected ? 0.04f : 0.015f), selected ? cyan : Vec4(1.f, 0.45f, 0.1f, 1.f));
  }

  void mesh(const Mesh& mesh, const Mat4& wm, bool selected) {
    if ((o_.bounds || selected) && !mesh.bounds.empty()) {
      box_lines(selected ? out_.on_top : out_.depth_tested, mesh.bounds, wm,
                selected ? Vec4(1.f, 0.55f, 0.1f, 1.f) : Vec4(0.3f, 0.8f, 0.9f, 1.f));
    }
    if (!o_.normals || out_.depth_tested.size() >= 400000) return;
    const glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(wm)));
    const float l = radius_ * 0.03f;
    for (std::size_t v = 0; v < mesh.positions.size() && v < mesh.normals.size(); ++v) {
      const Vec3 p = transform_point(wm, mesh.positions[v]);
      const Vec3 d = nm * mesh.normals[v];
      if (glm::length(d) > 1e-12f) line(out_.depth_tested, p, p + glm::normalize(d) * l, Vec4(0.3f, 0.6f, 1.f, 1.f));
    }
  }

  void helper(const Helper& hp, const Mat4& wm) {
    if (!hp.bounds.empty()) {
      box_lines(out_.depth_tested, hp.bounds, wm, Vec4(0.4f, 0.9f, 0.4f, 1.f));
    } else {
      cross(out_.depth_tested, Vec3(wm[3]), gizmo_size() * 0.5f, Vec4(0.4f, 0.9f, 0.4f, 1.f));
    }
  }

  void shape(const Shape& sh, const Node& n, const Mat4& wm) {
    const Vec3 wc = n.wireframe_color.value_or(Vec3(0.6f, 0.8f, 1.f));
    for (const Shape::Line& ln : sh.lines) {
      for (std::size_t k = 1; k < ln.points.size(); ++k) {
        line(out_.depth_tested, transform_point(wm, ln.points[k - 1]), transform_point(wm, ln.points[k]), Vec4(wc, 1.f));
      }
      if (ln.closed && ln.points.size() > 2) {
        line(out_.depth_tested, transform_point(wm, ln.points.back()), transform_point(wm, ln.points.front()),
             Vec4(wc, 1.f));
      }
    }
  }

  // A frustum of the camera's field of view with a tick on its up side.
  void camera(const Camera& cam, const Mat4& wm) {
    Mat4 cw = wm;
    if (cam.has_target && cam.target_node != kNone && static_cast<std::size_t>(cam.target_node) < di_.worlds.size()) {
      cw = anim::look_at_target(wm, world(static_cast<std::size_t>(cam.target_node)), sc_.axes);
    }
    const Vec3 origin(wm[3]);
    const Vec3 f = anim::view_direction(cw, sc_.axes);
    Vec3 up = transform_dir(cw, convert_point(sc_.axes, Vec3(0, 1, 0)));
    up = glm::length(up) > 1e-8f ? glm::normalize(up) : Vec3(0, 1, 0);
    const Vec3 right = glm::normalize(glm::cross(f, up));
    const float len = gizmo_size() * 2.f;
    const float hx = std::tan(cam.fov_x * 0.5f) * len, hy = std::tan(cam.fov_y * 0.5f) * len;
    const Vec4 col(0.8f, 0.8f, 0.85f, 1.f);
    std::vector<LineVertex>& out = out_.depth_tested;
    Vec3 c[4];
    for (int k = 0; k < 4; ++k) {
      c[k] = origin + f * len + right * ((k & 1) ? hx : -hx) + up * ((k & 2) ? hy : -hy);
      line(out, origin, c[k], col);
    }
    line(out, c[0], c[1], col);
    line(out, c[1], c[3], col);
    line(out, c[3], c[2], col);
    line(out, c[2], c[0], col);
    line(out, origin + f * len + up * hy, origin + f * len + up * (hy * 1.5f), col);
  }

  // A cross, and for spot / directional lights a segment along the light.
  void light(const Light& l, const Mat4& wm) {
    const Vec3 origin(wm[3]);
    const float g = gizmo_size();
    const Vec4 col(1.f, 0.9f, 0.4f, 1.f);
    cross(out_.depth_tested, origin, g * 0.5f, col);
    if (l.type == LightType::kOmni) return;
    Mat4 lw = wm;
    if (l.has_target && l.target_node != kNone && static_cast<std::size_t>(l.target_node) < di_.worlds.size()) {
      lw = anim::look_at_target(wm, world(static_cast<std::size_t>(l.target_node)), sc_.axes);
    }
    line(out_.depth_tested, origin, origin + anim::view_direction(lw, sc_.axes) * g * 2.f, col);
  }

  const DrawInstance& di_;
  const Scene& sc_;
  const Overlays& o_;
  float radius_;
  LineBatch& out_;
};

}  // namespace

void build_overlays(const FrameSettings& s, std::span<const DrawInstance> instances, const Bounds& box,
                    LineBatch& out) {
  out.clear();
  for (const auto& [a, b] : s.lines) line(out.depth_tested, a, b, s.lines_color);
  const Overlays& o = s.overlays;
  const Vec3 size = box.empty() ? Vec3(2.f) : box.max - box.min;
  const float radius = std::max(1e-3f, glm::length(size) * 0.5f);
  if (o.grid) grid_lines(out.depth_tested, box, size);
  if (o.axes) axes_lines(out.on_top, radius);
  for (const DrawInstance& di : instances) {
    if (!di.model || di.worlds.size() < di.model->scene().nodes.size()) continue;
    InstanceLines lines(di, o, radius, out);
    for (std::size_t i = 0; i < di.model->scene().nodes.size(); ++i) lines.node(i);
  }
}

}  // namespace asekit::render
