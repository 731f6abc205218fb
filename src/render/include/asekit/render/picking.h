// asekit/render/picking.h — what is under a pixel: the bone or node a click
// on the mesh or the skeleton means, and the box "frame selected" frames.
//
// Inputs are a Scene, its pose (one world matrix per node, as PoseJob writes
// them, Scene::axes) and the ViewCamera of a width x height image; pixels are
// counted as asekit/render/camera.h's ScreenRect (y down). Skinned meshes are
// posed as the renderer draws them (Σ w · world[joint] · offset · v, no node
// matrix). Pure functions; they allocate the posed copy of a mesh. Spans that
// are too short, out-of-range indices and non-finite values give "nothing
// picked", never a crash. Thread safety: reentrant.
#pragma once

#include <cstdint>
#include <span>

#include "asekit/render/camera.h"
#include "asekit/scene/scene.h"

namespace asekit::render {

// The distance from p to the segment a–b (2D, pixels).
float point_segment_distance(Vec2 p, Vec2 a, Vec2 b);

// Möller–Trumbore: the ray parameter t (> 0) where `ray` meets triangle
// (a, b, c), with barycentrics (u, v) of b and c; false when it misses.
bool ray_triangle(const Ray& ray, const Vec3& a, const Vec3& b, const Vec3& c, float& t, float& u, float& v);

enum class PickSource : std::uint8_t { kNone, kJoint, kBone, kMesh };
struct Pick {
  std::int32_t node = kNone;  // Scene::nodes index
  PickSource source = PickSource::kNone;
  float distance = 0.f;       // kMesh: along the ray (scene units); kJoint / kBone: pixels
};

// The node at pixel (x, y). With `skeleton` (the overlay is drawn), a joint
// marker within `tolerance_px` picks that node, else a bone segment (parent
// joint → child joint) within it picks the parent (the bone it draws); then,
// or without the skeleton, the nearest mesh triangle under the ray picks, for
// a skinned mesh, the joint with the largest weight over the triangle's
// corners (weighted by the hit's barycentrics), else the mesh's node.
Pick pick_node(const Scene& scene, std::span<const Mat4> worlds, const ViewCamera& camera, float width,
               float height, float x, float y, bool skeleton, float tolerance_px = 6.f);

// The world box "frame selected" frames for `node`: its posed mesh, or for a
// skin joint the posed vertices it moves with weight ≥ 0.25, plus the node's
// origin and its children's origins. Empty for an invalid node.
Bounds node_bounds(const Scene& scene, std::span<const Mat4> worlds, std::int32_t node);

}  // namespace asekit::render
