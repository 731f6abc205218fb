// Internal to asekit_render: the GLSL sources, from the .glsl files in
// src/render/shaders, embedded at build time (cmake/EmbedShaders.cmake writes
// the definitions into the build tree). GLSL 3.30 core, NUL-terminated.
#pragma once

namespace asekit::render::shaders {

// The mesh program (mesh.vert.glsl): needs `#define PALETTE n` after the
// version line, and `#define INSTANCED` for the instanced variant.
extern const char* const kMeshVert;
extern const char* const kMeshFrag;  // Blinn-Phong, weight colours, flat colour
extern const char* const kLineVert;  // overlay lines
extern const char* const kLineFrag;

}  // namespace asekit::render::shaders
