#pragma once
// GLSL 3.30 core sources of the renderer's programs.

namespace dubravka::render::shaders {

// Characters (and their shadow pass): GPU skinning with up to four influences, morph offsets from a
// per-instance buffer (zero where no weight is set).
inline constexpr const char* kCharacterVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 a_tangent;
layout(location = 4) in uvec4 a_joints;
layout(location = 5) in vec4 a_weights;
layout(location = 6) in vec3 a_morph;
layout(std140) uniform Joints { mat4 u_joints[256]; };
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view_proj;
uniform bool u_skinned;
out vec3 v_world;
out vec3 v_normal;
out vec2 v_uv;
out vec4 v_tangent;
void main() {
  vec4 p = vec4(a_position + a_morph, 1.0);
  mat4 m = u_model;
  mat3 nm = u_normal_matrix;
  if (u_skinned) {
    m = a_weights.x * u_joints[a_joints.x] + a_weights.y * u_joints[a_joints.y] +
        a_weights.z * u_joints[a_joints.z] + a_weights.w * u_joints[a_joints.w];
    nm = mat3(m);
  }
  vec4 w = m * p;
  v_world = w.xyz;
  v_normal = nm * a_normal;
  v_tangent = vec4(nm * a_tangent.xyz, a_tangent.w);
  v_uv = a_uv;
  gl_Position = u_view_proj * w;
}
)";

// Shared lighting: a key light with a soft (4-tap PCF, bilinear-filtered) shadow map, fill and rim lights, a
// sky/ground hemisphere, GGX specular; ACES-like tone mapping to sRGB.
inline constexpr const char* kLighting = R"(
const float PI = 3.14159265;
uniform vec3 u_camera_pos;
uniform vec3 u_key_dir;
uniform vec3 u_key_color;
uniform vec3 u_fill_dir;
uniform vec3 u_fill_color;
uniform vec3 u_rim_dir;
uniform vec3 u_rim_color;
uniform vec3 u_sky_color;
uniform vec3 u_bounce_color;
uniform float u_exposure;
uniform sampler2DShadow u_shadow_map;
uniform mat4 u_shadow_matrix;
uniform bool u_shadow_on;
uniform vec2 u_shadow_texel;

float shadow_at(vec3 p, vec3 n) {
  if (!u_shadow_on) return 1.0;
  vec4 s = u_shadow_matrix * vec4(p + n * 0.006, 1.0);
  vec3 c = s.xyz / s.w;
  if (c.x < 0.0 || c.y < 0.0 || c.x > 1.0 || c.y > 1.0 || c.z > 1.0) return 1.0;
  // Four bilinear comparisons (2x2 texels each) spread over 3.5 texels: a soft edge at a quarter of 3x3's cost.
  vec2 d = u_shadow_texel * 0.75;
  float z = c.z - 0.0008;
  float sum = texture(u_shadow_map, vec3(c.xy + vec2(-d.x, -d.y), z)) + texture(u_shadow_map, vec3(c.xy + vec2(d.x, -d.y), z)) +
              texture(u_shadow_map, vec3(c.xy + vec2(-d.x, d.y), z)) + texture(u_shadow_map, vec3(c.xy + vec2(d.x, d.y), z));
  return sum * 0.25;
}

vec3 shade(vec3 albedo, float rough, float metal, vec3 n, vec3 v, vec3 l, vec3 color, float wrap, float spec_scale) {
  float nl_raw = dot(n, l);
  float diffuse = max((nl_raw + wrap) / (1.0 + wrap), 0.0);
  float nl = max(nl_raw, 0.0);
  vec3 h = normalize(l + v);
  float nh = max(dot(n, h), 0.0);
  float nv = max(dot(n, v), 1e-3);
  float vh = max(dot(v, h), 0.0);
  float a = max(rough * rough, 0.02);
  float a2 = a * a;
  float d = nh * nh * (a2 - 1.0) + 1.0;
  float D = a2 / (PI * d * d);
  float k = a * 0.5;
  float V = 0.25 / ((nl * (1.0 - k) + k) * (nv * (1.0 - k) + k));
  vec3 f0 = mix(vec3(0.04), albedo, metal);
  // Schlick's (1 - v.h)^5 by multiplication: llvmpipe evaluates pow() as exp2(log2()) in every lane.
  float fr = 1.0 - vh, fr2 = fr * fr;
  vec3 F = f0 + (1.0 - f0) * (fr2 * fr2 * fr);
  vec3 kd = (1.0 - F) * (1.0 - metal);
  return (kd * albedo * diffuse + PI * D * V * F * nl * spec_scale) * color;
}

vec3 ambient(vec3 albedo, vec3 n, float occlusion) {
  float up = n.y * 0.5 + 0.5;
  return albedo * mix(u_bounce_color, u_sky_color, up) * occlusion;
}

vec4 finish(vec3 c, float alpha) {
  c *= u_exposure;
  c = (c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14);
  return vec4(pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)), alpha);
}
)";

// NORMAL_MAP defined: the variant for primitives with a normal map and tangents. A separate program rather
// than a uniform switch: on llvmpipe the switched-off code still cost ~1% of a frame (bench/README.md).
inline constexpr const char* kCharacterFragment = R"(
in vec3 v_world;
in vec3 v_normal;
in vec2 v_uv;
in vec4 v_tangent;
uniform sampler2D u_base_tex;
#ifdef NORMAL_MAP
uniform sampler2D u_normal_tex;
uniform float u_normal_scale;
#endif
uniform vec4 u_base_color;
uniform float u_roughness;
uniform float u_metallic;
uniform vec3 u_emissive;
uniform int u_alpha_mode;
uniform float u_alpha_cutoff;
uniform float u_wrap;
out vec4 o_color;
void main() {
  vec4 base = texture(u_base_tex, v_uv) * u_base_color;
  if (u_alpha_mode == 1 && base.a < u_alpha_cutoff) discard;
  vec3 geo = normalize(v_normal);
  if (!gl_FrontFacing) geo = -geo;
  vec3 n = geo;
#ifdef NORMAL_MAP
  {
    vec3 t = v_tangent.xyz - n * dot(n, v_tangent.xyz);
    if (dot(t, t) > 1e-12) {
      t = normalize(t);
      vec3 b = cross(n, t) * (v_tangent.w < 0.0 ? -1.0 : 1.0);
      vec3 tn = texture(u_normal_tex, v_uv).xyz * 2.0 - 1.0;
      tn.xy *= u_normal_scale;
      n = normalize(mat3(t, b, n) * tn);
    }
  }
#endif
  vec3 v = normalize(u_camera_pos - v_world);
  vec3 albedo = base.rgb;
  float sh = shadow_at(v_world, geo);
  // Surfaces facing down or away from the sky are a little occluded (cheap ambient occlusion).
  float occlusion = 0.55 + 0.45 * clamp(geo.y * 0.6 + 0.6, 0.0, 1.0);
  // Cloth and skin scatter more than their glTF roughness says under a single sharp light: widen the lobe.
  float rough = mix(u_roughness, 1.0, 0.3);
  vec3 c = shade(albedo, rough, u_metallic, n, v, u_key_dir, u_key_color, u_wrap, 0.6) * sh;
  c += shade(albedo, rough, u_metallic, n, v, u_fill_dir, u_fill_color, u_wrap, 0.2);
  c += shade(albedo, rough, u_metallic, n, v, u_rim_dir, u_rim_color, 0.0, 0.6);
  c += ambient(albedo, n, occlusion);
  c += u_emissive;
  o_color = finish(c, u_alpha_mode == 2 ? base.a : 1.0);
}
)";

inline constexpr const char* kShadowFragment = R"(#version 330 core
void main() {}
)";

// The terrace: polished limestone slabs like the Stradun's, with the characters' contact shadows; fades out
// into the backdrop at its rim.
inline constexpr const char* kGroundVertex = R"(#version 330 core
uniform mat4 u_view_proj;
uniform vec3 u_ground_center;
uniform float u_ground_radius;
out vec3 v_world;
void main() {
  vec2 corners[6] = vec2[6](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(-1, 1));
  vec2 c = corners[gl_VertexID] * u_ground_radius;
  v_world = vec3(u_ground_center.x + c.x, 0.0, u_ground_center.z + c.y);
  gl_Position = u_view_proj * vec4(v_world, 1.0);
}
)";

inline constexpr const char* kGroundFragment = R"(
in vec3 v_world;
uniform vec3 u_ground_center;
uniform float u_ground_radius;
uniform int u_contact_count;
uniform vec4 u_contacts[4];  // xz centre, xz radii of each character's footprint
out vec4 o_color;
float hash(vec2 p) { return fract(sin(dot(p, vec2(127.1, 311.7))) * 43758.5453); }
float noise(vec2 p) {
  vec2 i = floor(p), f = fract(p);
  f = f * f * (3.0 - 2.0 * f);
  return mix(mix(hash(i), hash(i + vec2(1, 0)), f.x), mix(hash(i + vec2(0, 1)), hash(i + vec2(1, 1)), f.x), f.y);
}
void main() {
  vec2 p = v_world.xz;
  float row_h = 0.55;
  float row = floor(p.y / row_h);
  float len = 0.62 + 0.25 * hash(vec2(row, 7.0));
  float off = hash(vec2(row, 3.0)) * len;
  float col = floor((p.x + off) / len);
  vec2 local = vec2(fract((p.x + off) / len) * len, fract(p.y / row_h) * row_h);
  float edge = min(min(local.x, len - local.x), min(local.y, row_h - local.y));
  float fw = max(length(fwidth(p)), 1e-4);
  float joint = 1.0 - smoothstep(0.003, 0.008 + fw, edge);
  joint *= clamp(0.02 / fw, 0.0, 1.0);  // fade the joints where they would alias
  float tint = hash(vec2(row, col));
  float polish = noise(p * 3.1) * 0.6 + noise(p * 11.0) * 0.4;
  vec3 stone = mix(vec3(0.30, 0.27, 0.22), vec3(0.38, 0.35, 0.29), tint) * (0.9 + 0.18 * polish);
  vec3 albedo = mix(stone, vec3(0.26, 0.23, 0.19), joint * 0.8);
  float occlusion = 1.0;
  for (int i = 0; i < u_contact_count; ++i) {
    vec2 d = (p - u_contacts[i].xy) / u_contacts[i].zw;
    occlusion *= mix(0.35, 1.0, smoothstep(0.0, 1.0, length(d)));
  }
  vec3 n = vec3(0.0, 1.0, 0.0);
  vec3 v = normalize(u_camera_pos - v_world);
  float sh = shadow_at(v_world, n);
  float rough = mix(0.28, 0.5, polish);
  vec3 c = shade(albedo, rough, 0.0, n, v, u_key_dir, u_key_color, 0.0, 0.6) * sh * mix(0.6, 1.0, occlusion);
  c += shade(albedo, rough, 0.0, n, v, u_fill_dir, u_fill_color, 0.0, 0.2);
  c += ambient(albedo, n, occlusion);
  float r = length(p - u_ground_center.xz) / u_ground_radius;
  float alpha = 1.0 - smoothstep(0.55, 1.0, r);
  o_color = finish(c, alpha);
}
)";

// The backdrop: a panorama mapped by view direction, a plate filling the frame, or a procedural sky and sea.
inline constexpr const char* kBackgroundVertex = R"(#version 330 core
out vec2 v_ndc;
void main() {
  vec2 p = vec2((gl_VertexID == 1) ? 3.0 : -1.0, (gl_VertexID == 2) ? 3.0 : -1.0);
  v_ndc = p;
  gl_Position = vec4(p, 1.0, 1.0);
}
)";

inline constexpr const char* kBackgroundFragment = R"(#version 330 core
in vec2 v_ndc;
uniform mat4 u_inv_view_proj;
uniform vec3 u_camera_pos;
uniform sampler2D u_backdrop;
uniform int u_mode;  // 0 procedural, 1 panorama, 2 screen
uniform float u_hfov;
uniform float u_vfov;
uniform float u_horizon;
uniform float u_blur;
uniform vec3 u_sun_dir;
out vec4 o_color;
// Exact sRGB encoding: an sRGB texture shown through it comes back byte for byte.
vec3 encode(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
void main() {
  if (u_mode == 2) {
    vec2 uv = vec2(v_ndc.x * 0.5 + 0.5, 0.5 - v_ndc.y * 0.5);
    o_color = vec4(encode(texture(u_backdrop, uv).rgb), 1.0);
    return;
  }
  vec4 w = u_inv_view_proj * vec4(v_ndc, 1.0, 1.0);
  vec3 d = normalize(w.xyz / w.w - u_camera_pos);
  float az = atan(d.x, -d.z);
  float el = asin(clamp(d.y, -1.0, 1.0));
  vec3 c;
  if (u_mode == 1) {
    vec2 uv = vec2(0.5 + az / u_hfov, u_horizon - el / u_vfov);
    c = texture(u_backdrop, uv, u_blur).rgb;
  } else {
    float e = max(el, 0.0);
    vec3 zenith = vec3(0.16, 0.36, 0.72), haze = vec3(0.70, 0.80, 0.90);
    c = mix(haze, zenith, pow(clamp(e / 1.2, 0.0, 1.0), 0.55));
    float sun = max(dot(d, normalize(u_sun_dir)), 0.0);
    c += vec3(1.0, 0.9, 0.7) * (pow(sun, 300.0) * 4.0 + pow(sun, 8.0) * 0.15);
    if (el < 0.0) {
      float depth = clamp(-el / 0.35, 0.0, 1.0);
      vec3 sea = mix(vec3(0.18, 0.42, 0.55), vec3(0.03, 0.17, 0.30), pow(depth, 0.5));
      c = mix(haze * 0.9, sea, smoothstep(0.0, 0.015, -el));
    }
  }
  o_color = vec4(encode(c), 1.0);
}
)";

// Fast approximate anti-aliasing over the characters (the background is smooth already): find the local edge
// direction from the luma of the four diagonal neighbours, average along it, and fall back to the shorter
// average where the longer one overshoots the neighbourhood's luma range. Uses the backdrop's vertex shader.
inline constexpr const char* kFxaaFragment = R"(#version 330 core
in vec2 v_ndc;
uniform sampler2D u_scene;
uniform vec2 u_texel;
out vec4 o_color;
float luma(vec3 c) { return dot(c, vec3(0.299, 0.587, 0.114)); }
vec3 at(vec2 uv) { return texture(u_scene, uv).rgb; }
void main() {
  vec2 uv = v_ndc * 0.5 + 0.5;
  vec3 m = at(uv);
  float lm = luma(m);
  float nw = luma(at(uv + vec2(-1.0, 1.0) * u_texel)), ne = luma(at(uv + vec2(1.0, 1.0) * u_texel));
  float sw = luma(at(uv + vec2(-1.0, -1.0) * u_texel)), se = luma(at(uv + vec2(1.0, -1.0) * u_texel));
  float lo = min(lm, min(min(nw, ne), min(sw, se))), hi = max(lm, max(max(nw, ne), max(sw, se)));
  if (hi - lo < max(0.0625, hi * 0.166)) { o_color = vec4(m, 1.0); return; }  // texture detail, not an edge
  vec2 dir = vec2(-((nw + ne) - (sw + se)), (nw + sw) - (ne + se));
  float bias = max((nw + ne + sw + se) * 0.03125, 1.0 / 128.0);
  dir = clamp(dir / (min(abs(dir.x), abs(dir.y)) + bias), vec2(-8.0), vec2(8.0)) * u_texel;
  vec3 near = 0.5 * (at(uv - dir / 6.0) + at(uv + dir / 6.0));
  vec3 far = 0.5 * near + 0.25 * (at(uv - dir * 0.5) + at(uv + dir * 0.5));
  float lf = luma(far);
  o_color = vec4((lf < lo || lf > hi) ? near : far, 1.0);
}
)";

}  // namespace dubravka::render::shaders
