#include "render/render.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "core/seeds.hpp"
#include "render/shading.hpp"
#include "render/tessellate.hpp"

namespace graspcell {
namespace {

using render_detail::check_gl;
using render_detail::link_program;
using render_detail::salts;
using render_detail::ShadingProgram;
using render_detail::Vertex;

/// Lighting of every surface (dimensionless factors on the albedo). The key
/// light is directional, from above and slightly to +x, -y so that vertical
/// faces are not all left in ambient light.
struct Lighting {
  static constexpr double ambient = 0.35;
  static constexpr double diffuse = 0.65;
  static constexpr double specular = 0.06;  ///< white highlight strength
  static constexpr double shininess = 20.0; ///< Phong exponent
  static Eigen::Vector3d direction_W() { return Eigen::Vector3d(0.3, -0.2, 1.0).normalized(); }
};

/// How a plastic bag's film looks (docs/render.md, "Plastic bags"): the
/// item's colour washed out towards the film's milky white (a translucent
/// film over the item), its texture contrast reduced, and a strong, tight
/// specular sheen.
struct FilmLook {
  static constexpr double white = 0.85;          ///< the film's own albedo (grey level in [0, 1])
  static constexpr double whiteness = 0.45;      ///< weight of the film's white over the item's colour
  static constexpr double contrast_factor = 0.25; ///< film texture contrast = item contrast x this
  static constexpr double ambient = 0.6;         ///< light scattered in the translucent film: flatter shading
  static constexpr double diffuse = 0.4;
  static constexpr double specular = 0.25;       ///< white highlight strength
  static constexpr double shininess = 20.0;      ///< Phong exponent
};

/// The film's texture over an item of texture `item`; the pattern is the
/// bag's own (seed `bag_seed`).
TextureSpec film_texture(const TextureSpec& item, std::uint64_t bag_seed) {
  TextureSpec t = item;
  t.colour = (1.0 - FilmLook::whiteness) * item.colour + FilmLook::whiteness * Eigen::Vector3d::Constant(FilmLook::white);
  t.contrast = item.contrast * FilmLook::contrast_factor;
  t.seed = bag_seed;
  return t;
}

/// Background colour (dark uniform grey, RGB in [0, 1]) where no surface is drawn.
constexpr float kBackground = 0.04f;

/// Size of the OSMesa default framebuffer (px); all drawing goes to an FBO.
constexpr int kDummySize = 16;

struct ContextDeleter {
  void operator()(osmesa_context* ctx) const {
    if (OSMesaGetCurrentContext() == ctx) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(ctx);
  }
};

Eigen::Matrix4f to_float(const Eigen::Isometry3d& X) { return X.matrix().cast<float>(); }

/// A body to draw: its index range, pose, texture and instance id.
struct DrawItem {
  std::size_t first = 0;
  GLsizei count = 0;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  const TextureSpec* texture = nullptr;
  int id = InstanceId::background;
  double ambient = Lighting::ambient;     ///< ambient factor of this surface
  double diffuse = Lighting::diffuse;     ///< diffuse factor
  double specular = Lighting::specular;   ///< highlight strength of this surface
  double shininess = Lighting::shininess; ///< its Phong exponent
  bool cull_back = false;  ///< closed and wound counter-clockwise seen from outside: back faces are never seen
};

/// Back faces culled for a closed item, drawn for any other.
void set_culling(const DrawItem& item) {
  if (item.cull_back) glEnable(GL_CULL_FACE);
  else glDisable(GL_CULL_FACE);
}

/// Uploads `data` into `buffer`, reusing its storage when `capacity` (bytes)
/// suffices: reallocating every frame costs page faults on large meshes.
template <typename T>
void upload(GLenum target, GLuint buffer, const std::vector<T>& data, GLsizeiptr& capacity) {
  const GLsizeiptr bytes = static_cast<GLsizeiptr>(data.size() * sizeof(T));
  glBindBuffer(target, buffer);
  if (bytes > capacity) {
    capacity = std::max<GLsizeiptr>(bytes, capacity + capacity / 2);
    glBufferData(target, capacity, nullptr, GL_DYNAMIC_DRAW);
  }
  if (bytes > 0) glBufferSubData(target, 0, bytes, data.data());
}

}  // namespace

Eigen::Matrix4d gl_projection(const CameraRig& rig) {
  const double w = rig.width, h = rig.height, n = rig.near, f = rig.far;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * rig.fx / w;
  P(0, 2) = 2.0 * (rig.cx + 0.5) / w - 1.0;
  P(1, 1) = 2.0 * rig.fy / h;
  P(1, 2) = 2.0 * (rig.cy + 0.5) / h - 1.0;
  P(2, 2) = (f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = 1.0;
  return P;
}

struct Renderer::Impl {
  std::unique_ptr<osmesa_context, ContextDeleter> ctx;
  std::vector<unsigned char> dummy = std::vector<unsigned char>(4 * kDummySize * kDummySize);
  int max_width = 0;
  int max_height = 0;
  GLuint fbo = 0, rb_colour = 0, rb_depth_linear = 0, rb_id = 0, rb_z = 0;
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizeiptr vbo_capacity = 0, ibo_capacity = 0;  ///< bytes allocated in vbo, ibo
  render_detail::Geometry geometry;               ///< reused to keep its capacity
  std::unique_ptr<ShadingProgram> plain;  ///< without the projector
  std::unique_ptr<ShadingProgram> lit;    ///< with it
  /// The projector's shadow map: an FBO of one R32F texture (depth along
  /// the projector's z, m) and a depth buffer, drawn by shadow_program.
  GLuint shadow_fbo = 0, shadow_texture = 0, shadow_z = 0, shadow_program = 0;
  GLint s_P = -1, s_X_CO = -1;

  /// Draws every item's depth as the projector at X_WP (the rig's
  /// intrinsics) sees it into shadow_texture; leaves the main FBO bound.
  void draw_shadow(const std::vector<DrawItem>& items, const CameraRig& rig, const Eigen::Isometry3d& X_WP) {
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
    glUseProgram(shadow_program);
    const GLenum attachment = GL_COLOR_ATTACHMENT0;
    glDrawBuffers(1, &attachment);
    glViewport(0, 0, rig.width, rig.height);
    const GLfloat nothing[4] = {std::numeric_limits<float>::max(), 0.0f, 0.0f, 0.0f};
    glClearBufferfv(GL_COLOR, 0, nothing);
    const GLfloat one = 1.0f;
    glClearBufferfv(GL_DEPTH, 0, &one);
    const Eigen::Matrix4f P = gl_projection(rig).cast<float>();
    glUniformMatrix4fv(s_P, 1, GL_FALSE, P.data());
    const Eigen::Isometry3d X_PW = X_WP.inverse();
    for (const DrawItem& item : items) {
      const Eigen::Matrix4f M = to_float(X_PW * item.X_WO);
      glUniformMatrix4fv(s_X_CO, 1, GL_FALSE, M.data());
      set_culling(item);
      glDrawElements(GL_TRIANGLES, item.count, GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(item.first * sizeof(unsigned)));
    }
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    check_gl("projector shadow pass");
  }

  void make_current() {
    if (!OSMesaMakeCurrent(ctx.get(), dummy.data(), GL_UNSIGNED_BYTE, kDummySize, kDummySize)) {
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
  }

  /// Draws one camera view at X_WC; `X_WP`: the projector's pose when the
  /// scene has one (its shadow map already drawn), else null.
  void draw_view(const std::vector<DrawItem>& items, const CameraRig& rig, const Eigen::Isometry3d& X_WC,
                 bool ground_truth, const Eigen::Isometry3d* X_WP) {
    const GLenum all[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
    glDrawBuffers(ground_truth ? 3 : 1, all);
    glViewport(0, 0, rig.width, rig.height);
    const GLfloat bg[4] = {kBackground, kBackground, kBackground, 1.0f};
    glClearBufferfv(GL_COLOR, 0, bg);
    if (ground_truth) {
      const GLfloat zero_f[4] = {0.0f, 0.0f, 0.0f, 0.0f};
      const GLuint zero_u[4] = {0u, 0u, 0u, 0u};
      glClearBufferfv(GL_COLOR, 1, zero_f);
      glClearBufferuiv(GL_COLOR, 2, zero_u);
    }
    const GLfloat one = 1.0f;
    glClearBufferfv(GL_DEPTH, 0, &one);

    const ShadingProgram& p = X_WP ? *lit : *plain;
    glUseProgram(p.id);
    const Eigen::Isometry3d X_CW = X_WC.inverse();
    const Eigen::Matrix4f P = gl_projection(rig).cast<float>();
    const Eigen::Vector3f light_C = (X_CW.linear() * Lighting::direction_W()).normalized().cast<float>();
    glUniformMatrix4fv(p.u_P, 1, GL_FALSE, P.data());
    glUniform3fv(p.u_light_C, 1, light_C.data());
    if (X_WP) {
      const Eigen::Matrix4f X_PC = to_float(X_WP->inverse() * X_WC);
      glUniformMatrix4fv(p.u_X_PC, 1, GL_FALSE, X_PC.data());
    }
    for (const DrawItem& item : items) {
      const Eigen::Isometry3d X_CO = X_CW * item.X_WO;
      const Eigen::Matrix4f M = to_float(X_CO);
      const Eigen::Matrix3f R = X_CO.linear().cast<float>();
      const TextureSpec& tex = *item.texture;
      glUniformMatrix4fv(p.u_X_CO, 1, GL_FALSE, M.data());
      glUniformMatrix3fv(p.u_R_CO, 1, GL_FALSE, R.data());
      glUniform3f(p.u_colour, static_cast<float>(tex.colour.x()), static_cast<float>(tex.colour.y()),
                  static_cast<float>(tex.colour.z()));
      glUniform1f(p.u_contrast, static_cast<float>(tex.contrast));
      glUniform1f(p.u_inv_feature, static_cast<float>(1.0 / tex.feature_size));
      const std::array<std::uint32_t, 3> salt = salts(tex.seed);
      glUniform3ui(p.u_salt, salt[0], salt[1], salt[2]);
      glUniform1ui(p.u_id, static_cast<GLuint>(item.id));
      glUniform1f(p.u_ambient, static_cast<float>(item.ambient));
      glUniform1f(p.u_diffuse, static_cast<float>(item.diffuse));
      glUniform1f(p.u_specular, static_cast<float>(item.specular));
      glUniform1f(p.u_shininess, static_cast<float>(item.shininess));
      set_culling(item);
      glDrawElements(GL_TRIANGLES, item.count, GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(item.first * sizeof(unsigned)));
    }
    glFinish();
    check_gl("draw");
  }

  /// Creates the OSMesa core 3.3 context and makes it current; throws if
  /// the GL cannot hold width x height renderbuffers.
  void create_context(int width, int height) {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                           OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    ctx.reset(OSMesaCreateContextAttribs(attribs, nullptr));
    if (!ctx) throw std::runtime_error("OSMesaCreateContextAttribs failed to create a core 3.3 context");
    make_current();
    GLint max_rb = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
    if (width > max_rb || height > max_rb) {
      throw std::invalid_argument("Renderer size " + std::to_string(width) + "x" + std::to_string(height) +
                                  " exceeds GL_MAX_RENDERBUFFER_SIZE " + std::to_string(max_rb));
    }
  }

  /// The main FBO of width x height: colour, linear depth (m), instance id and z.
  void create_framebuffer(int width, int height) {
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    auto attach = [&](GLuint& rb, GLenum format, GLenum attachment) {
      glGenRenderbuffers(1, &rb);
      glBindRenderbuffer(GL_RENDERBUFFER, rb);
      glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, rb);
    };
    attach(rb_colour, GL_RGBA8, GL_COLOR_ATTACHMENT0);
    attach(rb_depth_linear, GL_R32F, GL_COLOR_ATTACHMENT1);
    attach(rb_id, GL_R16UI, GL_COLOR_ATTACHMENT2);
    attach(rb_z, GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("OSMesa framebuffer incomplete");
    }
  }

  /// The shading programs (without and with the projector) and the shadow program.
  void create_programs() {
    plain = std::make_unique<ShadingProgram>(false);
    lit = std::make_unique<ShadingProgram>(true);
    shadow_program = link_program(render_detail::kShadowVertexShader, render_detail::kShadowFragmentShader);
    s_P = glGetUniformLocation(shadow_program, "u_P");
    s_X_CO = glGetUniformLocation(shadow_program, "u_X_CO");
  }

  /// The projector's shadow-map FBO of width x height; leaves the main FBO bound.
  void create_shadow_map(int width, int height) {
    glGenTextures(1, &shadow_texture);
    glBindTexture(GL_TEXTURE_2D, shadow_texture);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, width, height, 0, GL_RED, GL_FLOAT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glGenFramebuffers(1, &shadow_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, shadow_texture, 0);
    glGenRenderbuffers(1, &shadow_z);
    glBindRenderbuffer(GL_RENDERBUFFER, shadow_z);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, shadow_z);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("OSMesa projector shadow framebuffer incomplete");
    }
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  }

  /// The vertex array with its vertex and index buffers (positions and normals).
  void create_vertex_array() {
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &vbo);
    glGenBuffers(1, &ibo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(offsetof(Vertex, p)));
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(offsetof(Vertex, n)));
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
  }

  /// The fixed GL state every draw relies on.
  static void set_fixed_state() {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    // The projection keeps OpenCV's rows as window rows, a mirror: a face wound
    // counter-clockwise seen from outside is clockwise in the window.
    glFrontFace(GL_CW);
    glCullFace(GL_BACK);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glDisable(GL_DITHER);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
  }

  /// Binds the shadow map (drawn already) and sets the lit program's
  /// projector uniforms: the rig's intrinsics, dot pattern and power.
  void set_projector(const Projector& p, const CameraRig& rig) {
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, shadow_texture);
    glUseProgram(lit->id);
    glUniform4f(lit->u_projector_K, static_cast<float>(rig.fx), static_cast<float>(rig.fy),
                static_cast<float>(rig.cx), static_cast<float>(rig.cy));
    glUniform2i(lit->u_projector_size, rig.width, rig.height);
    glUniform1f(lit->u_inv_pitch, static_cast<float>(1.0 / p.dot_pitch));
    glUniform1ui(lit->u_dot_salt, salts(p.seed)[0]);
    glUniform1ui(lit->u_dot_threshold, static_cast<GLuint>(std::lround(p.density * 16777216.0)));
    glUniform1f(lit->u_projector_power, static_cast<float>(p.power));
  }

  /// Reads the drawn view's colour into `image` (CV_8UC3, allocated); with
  /// `ground_truth` also its linear depth (m) and instance ids into `depth`
  /// and `mask`. The projection maps OpenCV pixel row v to GL window row v,
  /// so the bottom-up read-back already comes out in OpenCV's top-down order.
  static void read_view(const CameraRig& rig, cv::Mat& image, cv::Mat* depth, cv::Mat* mask) {
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, rig.width, rig.height, GL_BGR, GL_UNSIGNED_BYTE, image.data);
    if (depth != nullptr && mask != nullptr) {
      depth->create(rig.height, rig.width, CV_32F);
      mask->create(rig.height, rig.width, CV_16U);
      glReadBuffer(GL_COLOR_ATTACHMENT1);
      glReadPixels(0, 0, rig.width, rig.height, GL_RED, GL_FLOAT, depth->data);
      glReadBuffer(GL_COLOR_ATTACHMENT2);
      glReadPixels(0, 0, rig.width, rig.height, GL_RED_INTEGER, GL_UNSIGNED_SHORT, mask->data);
    }
  }
};

namespace {

/// Throws unless the scene can be rendered at its rig's size by a renderer
/// of at most max_width x max_height pixels.
void validate_render_input(const Scene& scene, const std::vector<Eigen::Isometry3d>& X_WO_objects, int max_width,
                           int max_height) {
  const CameraRig& rig = scene.rig;
  if (X_WO_objects.size() != scene.objects.size()) {
    throw std::invalid_argument("render: " + std::to_string(X_WO_objects.size()) + " poses for " +
                                std::to_string(scene.objects.size()) + " objects");
  }
  if (rig.width <= 0 || rig.height <= 0 || rig.width > max_width || rig.height > max_height) {
    throw std::invalid_argument("render: image " + std::to_string(rig.width) + "x" + std::to_string(rig.height) +
                                " outside the renderer's 1.." + std::to_string(max_width) + "x" +
                                std::to_string(max_height));
  }
  if (!(rig.near > 0.0 && rig.far > rig.near)) {
    throw std::invalid_argument("render: need 0 < near < far, got near " + std::to_string(rig.near) + ", far " +
                                std::to_string(rig.far));
  }
  if (InstanceId::first_obstacle + scene.obstacles.size() > std::numeric_limits<std::uint16_t>::max()) {
    throw std::invalid_argument("render: too many obstacles for 16-bit instance ids");
  }
  if (scene.objects.size() > static_cast<std::size_t>(InstanceId::first_obstacle - InstanceId::first_object)) {
    throw std::invalid_argument("render: " + std::to_string(scene.objects.size()) +
                                " objects overflow the object id range below first_obstacle");
  }
}

void check_texture(const TextureSpec& texture) {
  if (!(texture.feature_size > 0.0)) {
    throw std::invalid_argument("render: texture feature_size must be > 0, got " +
                                std::to_string(texture.feature_size));
  }
}

/// Appends `shape` to `geometry` and gives its item at X_WO.
DrawItem shape_item(const ShapeSpec& shape, const Eigen::Isometry3d& X_WO, const TextureSpec& texture, int id,
                    render_detail::Geometry& geometry) {
  check_texture(texture);
  DrawItem item;
  item.first = geometry.indices.size();
  render_detail::append_shape(shape, kCylinderSegments, geometry);
  item.count = static_cast<GLsizei>(geometry.indices.size() - item.first);
  item.X_WO = X_WO;
  item.texture = &texture;
  item.id = id;
  // A compound's render mesh is its pieces' hulls (pieces_mesh); a mesh
  // file's winding is not known.
  item.cull_back = shape.kind != ShapeKind::Mesh;
  return item;
}

/// Appends the platform (its own frame is W: its texture is fixed in the
/// world) to the empty `geometry` and gives its item.
DrawItem platform_item(const Platform& p, render_detail::Geometry& geometry) {
  DrawItem item;
  item.first = 0;
  check_texture(p.texture);
  render_detail::append_box(Eigen::Vector3d(p.size.x(), p.size.y(), p.thickness),
                            Eigen::Vector3d(0.0, 0.0, -0.5 * p.thickness), geometry);
  item.count = static_cast<GLsizei>(geometry.indices.size());
  item.texture = &p.texture;
  item.id = InstanceId::platform;
  item.cull_back = true;
  return item;
}

/// Appends bagged object `ob`'s shell to `geometry` and gives its item at
/// X_WO, drawn with `film` (which the item points to) and the film's look.
DrawItem bag_item(const ObjectSpec& ob, const Eigen::Isometry3d& X_WO, const TextureSpec& film, int id,
                  render_detail::Geometry& geometry) {
  DrawItem item;
  item.first = geometry.indices.size();
  render_detail::append_smooth_mesh(ob.bag->shell, geometry);
  item.count = static_cast<GLsizei>(geometry.indices.size() - item.first);
  item.X_WO = X_WO;
  item.texture = &film;
  item.id = id;
  item.ambient = FilmLook::ambient;
  item.diffuse = FilmLook::diffuse;
  item.specular = FilmLook::specular;
  item.shininess = FilmLook::shininess;
  return item;
}

/// Fills the empty `geometry` with the scene's platform, objects (at
/// X_WO_objects) and obstacles and gives their items, the platform last: the
/// depth test then drops its fragments behind objects before they are
/// shaded. A bagged object is drawn as its bag: the camera, the depth and
/// the mask see the film (the item inside is hidden by it); `films`, sized
/// one per object, holds the film textures the items point to.
std::vector<DrawItem> draw_items(const Scene& scene, const std::vector<Eigen::Isometry3d>& X_WO_objects,
                                 render_detail::Geometry& geometry, std::vector<TextureSpec>& films) {
  std::vector<DrawItem> items;
  items.push_back(platform_item(scene.platform, geometry));
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectSpec& ob = scene.objects[i];
    const int id = InstanceId::first_object + static_cast<int>(i);
    if (!ob.bag) {
      items.push_back(shape_item(ob.shape, X_WO_objects[i], ob.texture, id, geometry));
      continue;
    }
    check_texture(ob.texture);
    films[i] = film_texture(ob.texture, ob.bag->seed);
    items.push_back(bag_item(ob, X_WO_objects[i], films[i], id, geometry));
  }
  for (std::size_t j = 0; j < scene.obstacles.size(); ++j) {
    items.push_back(shape_item(scene.obstacles[j].shape, scene.obstacles[j].X_WO, scene.obstacles[j].texture,
                               InstanceId::first_obstacle + static_cast<int>(j), geometry));
  }
  std::rotate(items.begin(), items.begin() + 1, items.end());
  return items;
}

/// Sets the depth of background pixels (instance id background) to +inf.
void mark_background_depth(StereoFrame& frame) {
  const float inf = std::numeric_limits<float>::infinity();
  for (int r = 0; r < frame.mask.rows; ++r) {
    const std::uint16_t* id = frame.mask.ptr<std::uint16_t>(r);
    float* z = frame.depth.ptr<float>(r);
    for (int c = 0; c < frame.mask.cols; ++c) {
      if (id[c] == InstanceId::background) z[c] = inf;
    }
  }
}

/// The scene's sensor noise on both images, each from its own generator,
/// the two side by side.
void add_frame_noise(StereoFrame& frame, const Scene& scene) {
  cv::parallel_for_(cv::Range(0, 2), [&](const cv::Range& r) {
    for (int i = r.start; i < r.end; ++i) {
      if (i == 0) add_sensor_noise(frame.left, scene.sensor.noise_stddev, splitmix64(scene.seed ^ 0x4c454654ULL));
      else add_sensor_noise(frame.right, scene.sensor.noise_stddev, splitmix64(scene.seed ^ 0x52494748ULL));
    }
  });
}

}  // namespace

Renderer::Renderer(int width, int height) : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("Renderer size must be positive, got " + std::to_string(width) + "x" +
                                std::to_string(height));
  }
  Impl& m = *impl_;
  m.max_width = width;
  m.max_height = height;
  m.create_context(width, height);
  m.create_framebuffer(width, height);
  m.create_programs();
  m.create_shadow_map(width, height);
  m.create_vertex_array();
  Impl::set_fixed_state();
  check_gl("Renderer setup");
}

Renderer::~Renderer() {
  Impl& m = *impl_;
  if (m.ctx && OSMesaMakeCurrent(m.ctx.get(), m.dummy.data(), GL_UNSIGNED_BYTE, kDummySize, kDummySize)) {
    glDeleteBuffers(1, &m.vbo);
    glDeleteBuffers(1, &m.ibo);
    glDeleteVertexArrays(1, &m.vao);
    glDeleteProgram(m.plain->id);
    glDeleteProgram(m.lit->id);
    glDeleteProgram(m.shadow_program);
    glDeleteTextures(1, &m.shadow_texture);
    const GLuint rbs[5] = {m.rb_colour, m.rb_depth_linear, m.rb_id, m.rb_z, m.shadow_z};
    glDeleteRenderbuffers(5, rbs);
    const GLuint fbos[2] = {m.fbo, m.shadow_fbo};
    glDeleteFramebuffers(2, fbos);
  }
}

StereoFrame Renderer::render(const Scene& scene, const std::vector<Eigen::Isometry3d>& X_WO_objects,
                             bool ground_truth) {
  const CameraRig& rig = scene.rig;
  Impl& m = *impl_;
  validate_render_input(scene, X_WO_objects, m.max_width, m.max_height);
  m.make_current();

  m.geometry.clear();
  std::vector<TextureSpec> films(scene.objects.size());  // sized once: items point into it
  const std::vector<DrawItem> items = draw_items(scene, X_WO_objects, m.geometry, films);
  upload(GL_ARRAY_BUFFER, m.vbo, m.geometry.vertices, m.vbo_capacity);
  upload(GL_ELEMENT_ARRAY_BUFFER, m.ibo, m.geometry.indices, m.ibo_capacity);
  check_gl("vertex upload");

  StereoFrame frame;
  frame.left.create(rig.height, rig.width, CV_8UC3);
  frame.right.create(rig.height, rig.width, CV_8UC3);

  Eigen::Isometry3d X_WP = rig.X_WL;
  const Eigen::Isometry3d* projector_pose = nullptr;
  if (scene.projector) {
    X_WP.translate(scene.projector->offset_in(rig));
    projector_pose = &X_WP;
    m.draw_shadow(items, rig, X_WP);
    m.set_projector(*scene.projector, rig);
  }

  m.draw_view(items, rig, rig.X_WL, ground_truth, projector_pose);
  Impl::read_view(rig, frame.left, ground_truth ? &frame.depth : nullptr, ground_truth ? &frame.mask : nullptr);
  check_gl("left read-back");
  m.draw_view(items, rig, rig.X_WR(), false, projector_pose);
  Impl::read_view(rig, frame.right, nullptr, nullptr);
  check_gl("right read-back");

  mark_background_depth(frame);
  add_frame_noise(frame, scene);
  return frame;
}

void add_sensor_noise(cv::Mat& image, double stddev, std::uint64_t seed) {
  if (image.type() != CV_8UC3) throw std::invalid_argument("add_sensor_noise: image must be CV_8UC3");
  if (!(stddev >= 0.0)) throw std::invalid_argument("add_sensor_noise: stddev must be >= 0");
  if (stddev == 0.0) return;
  cv::RNG rng(seed);
  cv::Mat noise(image.rows, image.cols, CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, stddev);
  // Rounded once to an integer (pixel + rounded noise = rounded sum), added
  // with saturation to all three channels.
  for (int r = 0; r < image.rows; ++r) {
    const float* n = noise.ptr<float>(r);
    std::uint8_t* p = image.ptr<std::uint8_t>(r);
    for (int c = 0; c < image.cols; ++c, p += 3) {
      const int k = cv::saturate_cast<short>(n[c]);
      p[0] = cv::saturate_cast<std::uint8_t>(p[0] + k);
      p[1] = cv::saturate_cast<std::uint8_t>(p[1] + k);
      p[2] = cv::saturate_cast<std::uint8_t>(p[2] + k);
    }
  }
}

}  // namespace graspcell
