// asekit/anim/vertex_anim.h — vertex animation (ASE MESH_ANIMATION) at a time.
//
// The importer stores each MESH_ANIMATION snapshot whose topology matches the
// mesh as Mesh::snapshots (positions and normals per render vertex, in the
// node's local space, in Scene::axes; times in seconds, ascending). This blends
// the two snapshots around t linearly (normals re-normalised); before the first
// / after the last snapshot it holds that snapshot. Without snapshots the rest
// positions / normals are copied.
// Output goes to caller buffers of mesh.positions.size() entries (normals may
// be empty to skip them). Returns false, writing nothing, when a buffer is too
// small or the snapshots around t do not have the mesh's vertex count.
// Never allocates. Thread safety: pure.
#pragma once

#include <span>

#include "asekit/core/math.h"
#include "asekit/scene/scene.h"

namespace asekit::anim {

bool blend_snapshots(const Mesh& mesh, double time_s, std::span<Vec3> positions, std::span<Vec3> normals);

}  // namespace asekit::anim
