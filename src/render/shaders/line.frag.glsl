#version 330 core
// Overlay lines: colours are given as display (sRGB) values.
in vec4 v_col;
uniform int u_encode_srgb;
out vec4 o_color;
vec3 to_linear(vec3 c) { return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(0.04045, c)); }
void main() {
  o_color = vec4(u_encode_srgb != 0 ? v_col.rgb : to_linear(v_col.rgb), v_col.a);
}
