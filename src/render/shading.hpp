#pragma once
/// The renderer's GLSL programs (internal to graspcell_render): the shading
/// program with its solid texture and projector dots, the projector's shadow
/// pass, and the GL helpers that compile and check them. Needs a current
/// OSMesa context.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <array>
#include <cstdint>

namespace graspcell::render_detail {

/// The shadow pass's shaders: each surface's depth along the projector's z.
extern const char* const kShadowVertexShader;
extern const char* const kShadowFragmentShader;

/// The shader's three octave salts of a texture seed (u_salt).
std::array<std::uint32_t, 3> salts(std::uint64_t seed);

/// Throws std::runtime_error("OpenGL error in <where>: ...") if GL has an error pending.
void check_gl(const char* where);

/// A linked program of the two shader sources; throws std::runtime_error
/// with the compiler's or linker's log.
GLuint link_program(const char* vertex_source, const char* fragment_source);

/// The shading program (kVertexShader + kFragmentShader, with or without
/// the projector) and its uniform locations (-1: not in this variant).
struct ShadingProgram {
  GLuint id = 0;
  GLint u_P = -1, u_X_CO = -1, u_R_CO = -1, u_light_C = -1, u_colour = -1, u_contrast = -1,
        u_inv_feature = -1, u_salt = -1, u_id = -1, u_ambient = -1, u_diffuse = -1, u_specular = -1,
        u_shininess = -1, u_X_PC = -1, u_projector_K = -1, u_projector_size = -1, u_inv_pitch = -1,
        u_dot_salt = -1, u_dot_threshold = -1, u_projector_power = -1;

  /// Links the variant; with `projector` its shadow sampler reads unit 0.
  explicit ShadingProgram(bool projector);
};

}  // namespace graspcell::render_detail
