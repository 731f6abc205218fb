// asekit/render/testing.h — test seams of asekit_render, for the project's own
// tests and tools only: not part of the installed headers (the include folder
// src/render/testing is private to the build; tests/render adds it).
//
// Kept out of renderer.h so the public contract shows only what users call,
// while a test can still run exactly the code the draws use.
// Thread safety: as Renderer (the context's thread, the context current).
#pragma once

#include <cstddef>
#include <span>

#include "asekit/render/context.h"
#include "asekit/render/renderer.h"

namespace asekit::render {

struct RendererTesting {
  // Runs the mesh program's vertex shader (the same skinning code the draws
  // use) on skinned mesh `mesh` of `model` with transform feedback and reads
  // back the skinned positions and normals, world space before any placement,
  // one per render vertex of Scene::meshes[mesh] (a vertex copied into several
  // batches is written from each; all copies must agree: the largest distance
  // between copies goes to *copies_max_diff). `worlds`: one per Scene node.
  // out_normals may be empty. False when the mesh is not skinned or the spans
  // do not fit. `ctx`: current, the context `model` lives in. Allocates.
  static bool skin_on_gpu(Renderer& renderer, Context& ctx, const SceneGpu& model, std::size_t mesh,
                          std::span<const Mat4> worlds, std::span<Vec3> out_positions,
                          std::span<Vec3> out_normals = {}, float* copies_max_diff = nullptr);

  // Lowers the instance records' limit (texels; normally GL_MAX_TEXTURE_BUFFER_SIZE)
  // so a test can reach the fallback: a frame needing more draws separately.
  static void set_max_instance_texels(Renderer& renderer, std::size_t texels);
};

}  // namespace asekit::render
