#include "render/shading.hpp"

#include <stdexcept>
#include <string>

namespace graspcell::render_detail {
namespace {

const char* const kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_p_O;
layout(location = 1) in vec3 a_n_O;
uniform mat4 u_P;
uniform mat4 u_X_CO;
out vec3 v_p_O;
out vec3 v_n_O;
void main() {
  v_p_O = a_p_O;
  v_n_O = a_n_O;
  gl_Position = u_P * (u_X_CO * vec4(a_p_O, 1.0));
}
)";

// Solid texture: three octaves of hashed value noise on the integer lattice
// of p_O / feature_size (octave scales 1, 2, 4 feature sizes), each octave
// salted from the texture seed (u_salt, computed once per draw by salts()).
// Compiled twice: with PROJECTOR defined it adds the projector's dots (a
// branch on a uniform instead costs llvmpipe a quarter of the frame).
const char* const kFragmentShader = R"(
in vec3 v_p_O;
in vec3 v_n_O;
uniform mat4 u_X_CO;
uniform mat3 u_R_CO;
uniform vec3 u_light_C;
uniform vec3 u_colour;
uniform float u_contrast;
uniform float u_inv_feature;
uniform uvec3 u_salt;
uniform uint u_id;
uniform float u_ambient;
uniform float u_diffuse;
uniform float u_specular;
uniform float u_shininess;
#ifdef PROJECTOR
uniform mat4 u_X_PC;               // this view's camera frame -> projector frame
uniform vec4 u_projector_K;        // fx, fy, cx, cy of the projector's shadow map (px)
uniform ivec2 u_projector_size;    // its width, height (px)
uniform float u_inv_pitch;         // 1 / dot pitch (1/rad)
uniform uint u_dot_salt;
uniform uint u_dot_threshold;      // a cell is lit if its 24-bit hash is below this
uniform float u_projector_power;
uniform sampler2D u_shadow;        // projector-frame depth of the nearest surface (m)
#endif
layout(location = 0) out vec4 o_colour;
layout(location = 1) out float o_depth;
layout(location = 2) out uint o_id;

uint mix_bits(uint x) {
  x ^= x >> 16; x *= 0x7feb352du;
  x ^= x >> 15; x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}
// Lattice value in [-1, 1] from a partial hash h(x, y) and z.
float lattice(uint hxy, int z) {
  return float(mix_bits(hxy ^ uint(z)) >> 8) * (2.0 / 16777216.0) - 1.0;
}
float value_noise(vec3 x, uint salt) {
  vec3 i = floor(x);
  vec3 f = x - i;
  ivec3 c = ivec3(i);
  vec3 w = f * f * (3.0 - 2.0 * f);
  // Hash x, then (x, y), then (x, y, z): 14 mixes for the 8 corners.
  uint hx0 = mix_bits(uint(c.x) ^ salt), hx1 = mix_bits(uint(c.x + 1) ^ salt);
  uint h00 = mix_bits(hx0 ^ uint(c.y)), h10 = mix_bits(hx1 ^ uint(c.y));
  uint h01 = mix_bits(hx0 ^ uint(c.y + 1)), h11 = mix_bits(hx1 ^ uint(c.y + 1));
  float z0 = mix(mix(lattice(h00, c.z), lattice(h10, c.z), w.x),
                 mix(lattice(h01, c.z), lattice(h11, c.z), w.x), w.y);
  float z1 = mix(mix(lattice(h00, c.z + 1), lattice(h10, c.z + 1), w.x),
                 mix(lattice(h01, c.z + 1), lattice(h11, c.z + 1), w.x), w.y);
  return mix(z0, z1, w.z);
}
#ifdef PROJECTOR
// Projector dot grid at unit-depth coordinates a / pitch: lit cells 1,
// others 0, smoothstep-blended between cell centres (the optics' blur).
float lit_cell(uint h) { return (h >> 8) < u_dot_threshold ? 1.0 : 0.0; }
float dot_grid(vec2 a) {
  vec2 i = floor(a);
  vec2 f = a - i;
  ivec2 c = ivec2(i);
  vec2 w = f * f * (3.0 - 2.0 * f);
  uint hx0 = mix_bits(uint(c.x) ^ u_dot_salt), hx1 = mix_bits(uint(c.x + 1) ^ u_dot_salt);
  return mix(mix(lit_cell(mix_bits(hx0 ^ uint(c.y))), lit_cell(mix_bits(hx1 ^ uint(c.y))), w.x),
             mix(lit_cell(mix_bits(hx0 ^ uint(c.y + 1))), lit_cell(mix_bits(hx1 ^ uint(c.y + 1))), w.x), w.y);
}
// Diffuse factor the projector adds at camera-frame point p_C with unit
// normal n_C (facing the camera): 0 in its shadow or outside its frustum.
float projector_light(vec3 p_C, vec3 n_C) {
  vec3 q = (u_X_PC * vec4(p_C, 1.0)).xyz;
  if (q.z <= 0.0) return 0.0;
  vec2 a = q.xy / q.z;
  ivec2 t = ivec2(floor(vec2(u_projector_K.x * a.x + u_projector_K.z, u_projector_K.y * a.y + u_projector_K.w) + 0.5));
  if (t.x < 0 || t.y < 0 || t.x >= u_projector_size.x || t.y >= u_projector_size.y) return 0.0;
  float r2 = dot(q, q);
  float cos_i = dot(mat3(u_X_PC) * n_C, -q) * inversesqrt(r2);
  if (cos_i <= 0.0) return 0.0;
  // Depth bias: two shadow-map texels' worth of the surface's slope.
  float tan_i = sqrt(max(1.0 - cos_i * cos_i, 0.0)) / max(cos_i, 0.2);
  float bias = 0.002 + 2.0 * q.z / u_projector_K.x * tan_i;
  if (q.z - bias > texelFetch(u_shadow, t, 0).r) return 0.0;
  return u_projector_power * cos_i / r2 * dot_grid(a * u_inv_pitch);
}
#endif
void main() {
  vec3 x = v_p_O * u_inv_feature;
  float t = 0.6 * value_noise(x, u_salt.x) +
            0.25 * value_noise(0.5 * x, u_salt.y) +
            0.15 * value_noise(0.25 * x, u_salt.z);
  vec3 albedo = clamp(u_colour * (1.0 + u_contrast * t), 0.0, 1.0);
  // Camera-frame position from the body-frame one (affine, so interpolating
  // p_O is interpolating p_C); only two varyings keep llvmpipe's per-triangle
  // setup data small.
  vec3 p_C = (u_X_CO * vec4(v_p_O, 1.0)).xyz;
  // Zero vertex normals (meshes) ask for the drawn triangle's own plane.
  vec3 n_flat = cross(dFdx(v_p_O), dFdy(v_p_O));
  vec3 n_O = dot(v_n_O, v_n_O) > 0.25 ? v_n_O : n_flat;
  vec3 n = normalize(u_R_CO * n_O);
  vec3 view = normalize(-p_C);
  if (dot(n, view) < 0.0) n = -n;
  float diffuse = max(dot(n, u_light_C), 0.0);
  float specular = pow(max(dot(reflect(-u_light_C, n), view), 0.0), u_shininess);
  vec3 c = albedo * (u_ambient + u_diffuse * diffuse) + vec3(u_specular * specular);
#ifdef PROJECTOR
  c += albedo * projector_light(p_C, n);
#endif
  o_colour = vec4(clamp(c, 0.0, 1.0), 1.0);
  o_depth = p_C.z;
  o_id = u_id;
}
)";

}  // namespace

const char* const kShadowVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_p_O;
uniform mat4 u_P;
uniform mat4 u_X_CO;
out float v_z;
void main() {
  vec4 p_C = u_X_CO * vec4(a_p_O, 1.0);
  v_z = p_C.z;
  gl_Position = u_P * p_C;
}
)";
const char* const kShadowFragmentShader = R"(#version 330 core
in float v_z;
layout(location = 0) out float o_z;
void main() { o_z = v_z; }
)";

namespace {

/// kFragmentShader's mix_bits.
std::uint32_t mix_bits(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

}  // namespace

std::array<std::uint32_t, 3> salts(std::uint64_t seed) {
  const std::uint32_t lo = static_cast<std::uint32_t>(seed & 0xffffffffu), hi = static_cast<std::uint32_t>(seed >> 32);
  const std::uint32_t s = mix_bits(lo ^ mix_bits(hi ^ 0x9e3779b9u));
  return {mix_bits(s ^ 1u), mix_bits(s ^ 2u), mix_bits(s ^ 3u)};
}


namespace {

std::string gl_error_string(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    default: return std::to_string(e);
  }
}

}  // namespace

void check_gl(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) throw std::runtime_error(std::string("OpenGL error in ") + where + ": " + gl_error_string(e));
}

namespace {

/// Throws std::runtime_error("shader <what> failed: <log>") after `destroy`
/// if `status` of GL object `id` (read by `get`, log by `get_log`) is not GL_TRUE.
template <typename Get, typename GetLog, typename Destroy>
void require_status(GLuint id, GLenum status, Get get, GetLog get_log, Destroy destroy, const char* what) {
  GLint ok = GL_FALSE;
  get(id, status, &ok);
  if (ok == GL_TRUE) return;
  char log[2048] = {};
  get_log(id, sizeof(log), nullptr, log);
  destroy(id);
  throw std::runtime_error(std::string("shader ") + what + " failed: " + log);
}

/// A compiled shader of `type` from `source`; throws std::runtime_error with
/// the compiler's log.
GLuint compile_shader(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  require_status(shader, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, glDeleteShader, "compile");
  return shader;
}

}  // namespace

GLuint link_program(const char* vertex_source, const char* fragment_source) {
  const GLuint vs = compile_shader(GL_VERTEX_SHADER, vertex_source);
  GLuint fs = 0;
  try {
    fs = compile_shader(GL_FRAGMENT_SHADER, fragment_source);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  require_status(program, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, glDeleteProgram, "link");
  return program;
}


ShadingProgram::ShadingProgram(bool projector) {
  const std::string fragment = std::string("#version 330 core\n") + (projector ? "#define PROJECTOR\n" : "") +
                               kFragmentShader;
  id = link_program(kVertexShader, fragment.c_str());
  auto loc = [&](const char* name) { return glGetUniformLocation(id, name); };
  u_P = loc("u_P");
  u_X_CO = loc("u_X_CO");
  u_R_CO = loc("u_R_CO");
  u_light_C = loc("u_light_C");
  u_colour = loc("u_colour");
  u_contrast = loc("u_contrast");
  u_inv_feature = loc("u_inv_feature");
  u_salt = loc("u_salt");
  u_id = loc("u_id");
  u_ambient = loc("u_ambient");
  u_diffuse = loc("u_diffuse");
  u_specular = loc("u_specular");
  u_shininess = loc("u_shininess");
  u_X_PC = loc("u_X_PC");
  u_projector_K = loc("u_projector_K");
  u_projector_size = loc("u_projector_size");
  u_inv_pitch = loc("u_inv_pitch");
  u_dot_salt = loc("u_dot_salt");
  u_dot_threshold = loc("u_dot_threshold");
  u_projector_power = loc("u_projector_power");
  if (projector) {
    glUseProgram(id);
    glUniform1i(loc("u_shadow"), 0);
  }
}

}  // namespace graspcell::render_detail
