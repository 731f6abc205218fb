#version 330 core
// The mesh program's vertex shader. Prepended by the renderer after the
// version line: `#define PALETTE n` (joints per palette block) and, for the
// instanced program, `#define INSTANCED`.
//
// Skinned meshes: sum of w_k * bones[j_k] * (v, 1) and w_k * bone_normals[j_k] * n
// (asekit/anim/skinning.h), the palette holding the batch's joints; the model
// matrix is then the instance placement only. The same shader feeds transform
// feedback (the skinning test seam), so the tests compare exactly what is drawn.
//
// Separate draws read the model matrix from uniforms and the palette from the
// Palette uniform block. Instanced draws read both per gl_InstanceID from
// u_instances (RGBA32F texels): instance i's record starts at texel
// u_instance_base + i * u_instance_stride and holds the model matrix (4 texels,
// columns), the normal matrix (3 texels, columns in xyz), then per batch joint
// its bone matrix (4) and bone normal matrix (3).
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 a_col;
layout(location = 4) in uvec4 a_joints;
layout(location = 5) in vec4 a_weights;
#ifdef INSTANCED
uniform samplerBuffer u_instances;
uniform int u_instance_base;
uniform int u_instance_stride;
mat4 fetch_mat4(int t) {
  return mat4(texelFetch(u_instances, t), texelFetch(u_instances, t + 1), texelFetch(u_instances, t + 2),
              texelFetch(u_instances, t + 3));
}
mat3 fetch_mat3(int t) {
  return mat3(texelFetch(u_instances, t).xyz, texelFetch(u_instances, t + 1).xyz, texelFetch(u_instances, t + 2).xyz);
}
#define BONE(j) fetch_mat4(record + 7 + 7 * int(j))
#define BONE_NORMAL(j) fetch_mat3(record + 11 + 7 * int(j))
#else
layout(std140) uniform Palette {
  mat4 u_bones[PALETTE];
  mat3 u_bone_normals[PALETTE];
};
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
#define BONE(j) u_bones[j]
#define BONE_NORMAL(j) u_bone_normals[j]
#endif
uniform int u_skinned;
uniform int u_weight_slot;  // batch-local joint whose weight is shown, or -1
uniform mat4 u_view_proj;
out vec3 v_pos;
out vec3 v_nrm;
out vec2 v_uv;
out vec4 v_col;
out float v_weight;
void main() {
#ifdef INSTANCED
  int record = u_instance_base + gl_InstanceID * u_instance_stride;
  mat4 model = fetch_mat4(record);
  mat3 normal_matrix = fetch_mat3(record + 4);
#else
  mat4 model = u_model;
  mat3 normal_matrix = u_normal_matrix;
#endif
  vec4 p = vec4(a_pos, 1.0);
  vec3 n = a_nrm;
  float ws = 0.0;
  if (u_skinned != 0) {
    vec3 sp = vec3(0.0), sn = vec3(0.0);
    for (int k = 0; k < 4; ++k) {
      uint j = min(a_joints[k], uint(PALETTE - 1));
      float wk = a_weights[k];
      sp += wk * (BONE(j) * p).xyz;
      sn += wk * (BONE_NORMAL(j) * a_nrm);
      if (int(j) == u_weight_slot) ws += wk;
    }
    p = vec4(sp, 1.0);
    n = sn;
  }
  vec4 w = model * p;
  v_pos = w.xyz;
  v_nrm = normal_matrix * n;
  v_uv = a_uv;
  v_col = a_col;
  v_weight = ws;
  gl_Position = u_view_proj * w;
}
