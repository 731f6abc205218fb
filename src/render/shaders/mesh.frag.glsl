#version 330 core
// The mesh program's fragment shader: Blinn-Phong in linear light. Material
// colours are display (sRGB) values as 3ds Max shows them, so they are decoded
// first; the result is sRGB-encoded here when the framebuffer does not encode.
in vec3 v_pos;
in vec3 v_nrm;
in vec2 v_uv;
in vec4 v_col;
in float v_weight;
uniform int u_weight_mode;        // != 0: colour by v_weight (bone weight view)
uniform vec3 u_ambient, u_diffuse, u_specular;
uniform vec3 u_emissive;          // D3D emissive (X emissiveColor), scaled by the texture as fixed-function MODULATE does
uniform float u_shine_exp, u_shine_strength, u_self_illum, u_opacity;
uniform int u_use_vertex_color;
uniform int u_has_tex;
uniform sampler2D u_tex;
uniform float u_tex_amount;
uniform vec2 u_uv_tiling, u_uv_offset;
uniform vec3 u_eye;
uniform vec3 u_ambient_light;
uniform int u_light_count;
uniform vec4 u_light_pos[8];      // w = 0: xyz is the direction light travels
uniform vec3 u_light_color[8];
uniform vec4 u_light_spot[8];     // xyz: spot direction, w: cos(falloff / 2), or -2 when not a spot
uniform float u_light_hot[8];     // cos(hotspot / 2)
uniform vec4 u_flat_color;        // a > 0: unlit colour (wireframe, highlight)
uniform int u_encode_srgb;
out vec4 o_color;
vec3 to_linear(vec3 c) { return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(0.04045, c)); }
vec3 to_srgb(vec3 c) { return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c)); }
void main() {
  if (u_flat_color.a > 0.0) {
    vec3 f = to_linear(u_flat_color.rgb);
    o_color = vec4(u_encode_srgb != 0 ? to_srgb(f) : f, 1.0);
    return;
  }
  vec3 n = normalize(v_nrm);
  if (!gl_FrontFacing) n = -n;
  vec3 kd = to_linear(u_diffuse);
  vec3 ka = to_linear(u_ambient);
  vec3 ke = to_linear(u_emissive);
  if (u_has_tex != 0) {
    vec3 t = texture(u_tex, v_uv * u_uv_tiling + u_uv_offset).rgb;
    kd = mix(kd, t, u_tex_amount);
    ka = mix(ka, t, u_tex_amount);
    ke *= mix(vec3(1.0), t, u_tex_amount);
  }
  if (u_use_vertex_color != 0) {
    kd *= to_linear(v_col.rgb);
    ka *= to_linear(v_col.rgb);
    ke *= to_linear(v_col.rgb);
  }
  vec3 ks = to_linear(u_specular) * u_shine_strength;
  if (u_weight_mode != 0) {
    float x = clamp(v_weight, 0.0, 1.0);
    vec3 heat = vec3(clamp(2.0 * x - 1.0, 0.0, 1.0), 1.0 - abs(2.0 * x - 1.0), clamp(1.0 - 2.0 * x, 0.0, 1.0));
    kd = to_linear(heat);
    ka = kd * 2.0;
    ks = vec3(0.0);
  }
  vec3 v = normalize(u_eye - v_pos);
  vec3 c = ka * u_ambient_light;
  for (int i = 0; i < u_light_count; ++i) {
    vec3 l;
    float atten = 1.0;
    if (u_light_pos[i].w == 0.0) {
      l = -normalize(u_light_pos[i].xyz);
    } else {
      l = normalize(u_light_pos[i].xyz - v_pos);
      if (u_light_spot[i].w > -1.5) {
        float cd = dot(-l, normalize(u_light_spot[i].xyz));
        atten = smoothstep(u_light_spot[i].w, max(u_light_hot[i], u_light_spot[i].w + 1e-4), cd);
      }
    }
    float ndl = max(dot(n, l), 0.0);
    vec3 h = normalize(l + v);
    float spec = ndl > 0.0 ? pow(max(dot(n, h), 0.0), u_shine_exp) : 0.0;
    c += atten * u_light_color[i] * (kd * ndl + ks * spec);
  }
  if (u_weight_mode == 0) c += kd * u_self_illum + ke;
  o_color = vec4(u_encode_srgb != 0 ? to_srgb(c) : c, u_opacity);
}
