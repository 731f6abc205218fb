#version 330 core
// Overlay lines (grid, skeleton, gizmos): world-space positions, sRGB colours.
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec4 a_col;
uniform mat4 u_view_proj;
out vec4 v_col;
void main() {
  v_col = a_col;
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
}
