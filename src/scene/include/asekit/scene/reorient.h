// asekit/scene/reorient.h — turning a Scene whose content is stored with
// another axis up (e.g. an .X file exported Z-up, which lies on its back in a
// Y-up viewer) so that it stands in its own convention.
//
// The whole content is rotated by one rotation R (a proper rotation, so no
// winding changes) as if a root transform were put above every root node:
// every Node::world becomes R · world; root nodes' Node::local and their
// animation tracks (position, rotation and Bezier position tangents, in the
// Max convention of asekit/scene/animation.h, R converted with
// asekit/core/axes.h) get R on the parent side; skinned meshes, whose data is
// in bind (world) space, get their positions and normals rotated and their
// offsets (inverse bind matrices) multiplied by R⁻¹, so the skinned result is
// R · before. Rigid mesh data is node-local and unchanged. Matrices are glm
// column-vector products (world' = R * world), as asekit/core/math.h stores them.
// Thread safety: mutates only the Scene passed in.
#pragma once

#include <optional>
#include <string_view>

#include "asekit/scene/scene.h"

namespace asekit {

// Which axis of the FILE's own coordinates points up in its content.
enum class UpAxis : unsigned char { kY, kZ };
std::optional<UpAxis> parse_up_axis(std::string_view s);  // "y" | "z" (lower or upper case)
const char* to_string(UpAxis u);                          // "y", "z"

// The smallest rotation (in Scene::axes) that turns direction `from` into
// `to` (both in Scene::axes, any length > 0; a half turn about an axis
// perpendicular to them when they are opposite). Identity for zero vectors.
Mat4 rotation_between(const Vec3& from, const Vec3& to);

// Applies world' = rotation · world to the whole scene (see above). A
// rotation that is not proper (det ≠ 1 within 1e-3) is refused: returns false
// and leaves the scene unchanged.
bool rotate_scene(Scene& scene, const Mat4& rotation);

// Rotates the scene so that the content's `up` axis of the file's own
// coordinates (`file_axes`: Max for ASE, D3D for X, GL for glTF) becomes the
// up of that convention (Max +Z, D3D and GL +Y). A no-op when they agree.
// Returns the rotation applied (in Scene::axes).
Mat4 reorient_up(Scene& scene, Axes file_axes, UpAxis up);

}  // namespace asekit
