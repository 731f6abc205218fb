// asekit/core/axes.h — the one place where coordinate conventions change.
//
//   kMax: the file's own (3ds Max): right-handed, Z up, row vectors.
//   kD3D: Direct3D's convention, reached from Max by swapping Y and Z:
//         left-handed, Y up, row vectors. Positions (x, z, y); triangles
//         (a, c, b); UV (u, 1 − v); TM rows 2↔3 then columns 2↔3 (i.e.
//         M' = C · M · C with C the y/z swap).
//   kGL:  right-handed, Y up (OpenGL, glTF): (x, y, z) → (x, z, −y), a proper
//         rotation, so winding is unchanged; M' = C⁻¹ · M · C (row-vector terms).
//         UV (u, 1 − v) as for D3D (image origin at the top).
// Every conversion of points, directions, matrices, UVs and winding in asekit
// goes through this header.
#pragma once

#include <optional>
#include <string_view>

#include "asekit/core/math.h"

namespace asekit {

enum class Axes : unsigned char { kMax, kD3D, kGL };

std::string_view to_string(Axes a);
std::optional<Axes> parse_axes(std::string_view s);  // "max" | "d3d" | "gl"

// The basis change as a Max-convention matrix C: a point p (Max) becomes p · C.
Mat4 axes_basis(Axes a);
// True when the conversion flips handedness (triangles must be rewound a,c,b).
bool axes_flip_winding(Axes a);

Vec3 convert_point(Axes a, const Vec3& p);   // also for directions and normals
Vec2 convert_uv(Axes a, const Vec2& uv);     // Max (u, v) → (u, v) or (u, 1 − v)
Mat4 convert_matrix(Axes a, const Mat4& m);  // C⁻¹ · M · C in row-vector terms

// The inverses: data in convention `a` back to Max (importers of files whose
// own convention is not Max, e.g. glTF's kGL). to_max_*(a, convert_*(a, x)) == x.
Vec3 to_max_point(Axes a, const Vec3& p);
Vec2 to_max_uv(Axes a, const Vec2& uv);
Mat4 to_max_matrix(Axes a, const Mat4& m);   // C · M · C⁻¹ in row-vector terms

}  // namespace asekit
