// The renderer: one draw() for the window and the off-screen path.
//
// A frame: (1) the wire's tube mesh is rebuilt from the centreline (indexed); (2) the wire, the
// ring and the end markers are projected along the light onto the floor plane into a small
// shadow mask, which the floor shader samples with a blur: soft shadows that tell a flat screen
// where the ring is over the wire; (3) background, floor, opaque meshes, then the translucent
// ghost ring at the target pose, into a multisampled framebuffer; (4) resolve into the default
// framebuffer; (5) the HUD (SDL_ttf text as textures, panels and gauges) on top.
#include "steadyhand/render/renderer.hpp"

#include "meshes.hpp"
#include "steadyhand/render/hud_layout.hpp"
#include "text_cache.hpp"

#include <glad/gl.h>

#include <malloc.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sh::render {

namespace {

using Mat4 = Eigen::Matrix4f;
using V3f = Eigen::Vector3f;

// The background gradient, shared by the background pass and the floor's fade.
#define BACKGROUND_FN \
  "vec3 background(float y) { return mix(vec3(0.60, 0.63, 0.66), vec3(0.20, 0.25, 0.33), clamp(y, 0.0, 1.0)); }\n"

// ---- shaders ----------------------------------------------------------------------------------

const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
uniform mat4 u_model;
uniform mat4 u_viewproj;
out vec3 v_pos;
out vec3 v_nrm;
void main() {
  vec4 w = u_model * vec4(a_pos, 1.0);
  v_pos = w.xyz;
  v_nrm = mat3(u_model) * a_nrm;  // rigid or uniformly scaled models only
  gl_Position = u_viewproj * w;
})";

const char* kMeshFs = R"(#version 330 core
in vec3 v_pos;
in vec3 v_nrm;
uniform vec3 u_color;
uniform float u_alpha;
uniform vec3 u_light;   // unit, towards the light
uniform vec3 u_eye;
uniform float u_shine;
uniform float u_spec;
uniform vec3 u_fill;    // unit, the fill light: (-light.x, -light.y, 0.3) normalised
out vec4 o_color;
void main() {
  vec3 n = normalize(v_nrm);
  vec3 v = normalize(u_eye - v_pos);
  vec3 h = normalize(u_light + v);
  float diff = max(dot(n, u_light), 0.0);
  // Sky above, warm bounce from the floor below.
  vec3 amb = mix(vec3(0.20, 0.18, 0.16), vec3(0.36, 0.40, 0.46), 0.5 + 0.5 * n.z);
  float spec = u_spec * pow(max(dot(n, h), 0.0), u_shine);
  float r1 = 1.0 - max(dot(n, v), 0.0);
  float rim = r1 * r1 * r1 * 0.25;
  // A fill light from the camera side keeps the shaded side readable.
  float fill = 0.25 * max(dot(n, u_fill), 0.0);
  vec3 c = u_color * (amb + 0.8 * diff + fill) + vec3(spec) + rim * vec3(0.7, 0.8, 1.0);
  o_color = vec4(c, u_alpha);
})";

// Projects a caster along the light onto the floor plane, into the shadow mask's floor rectangle.
const char* kShadowVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_model;
uniform vec3 u_light;
uniform float u_floor;
uniform vec4 u_rect;
out float v_height;
void main() {
  vec3 p = (u_model * vec4(a_pos, 1.0)).xyz;
  float h = max(p.z - u_floor, 0.0);
  vec2 q = p.xy - u_light.xy * (h / u_light.z);
  v_height = h;
  gl_Position = vec4((q - u_rect.xy) / (u_rect.zw - u_rect.xy) * 2.0 - 1.0, 0.0, 1.0);
})";

const char* kShadowFs = R"(#version 330 core
in float v_height;
out vec4 o_color;
void main() {
  // Higher casters throw lighter shadows.
  o_color = vec4(mix(1.0, 0.55, clamp(v_height / 160.0, 0.0, 1.0)));
})";

const char* kFloorVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_viewproj;
out vec3 v_pos;
void main() {
  v_pos = a_pos;
  gl_Position = u_viewproj * vec4(a_pos, 1.0);
})";

const char* kFloorFs = R"(#version 330 core
)" BACKGROUND_FN R"(
in vec3 v_pos;
uniform float u_viewport_h;
uniform sampler2D u_shadow;
uniform vec4 u_rect;
uniform vec2 u_texel;     // one shadow texel in uv
uniform vec3 u_base;
out vec4 o_color;
float grid(vec2 p, vec2 fw, float step, float width) {
  vec2 g = abs(fract(p / step - 0.5) - 0.5) * step;
  vec2 w = fw * width;
  vec2 l = 1.0 - smoothstep(vec2(0.0), w, g);
  return max(l.x, l.y);
}
void main() {
  vec2 uv = (v_pos.xy - u_rect.xy) / (u_rect.zw - u_rect.xy);
  // The mask (≈0.8 mm a texel) is mipmapped: one bilinear look-up in level 2 (4×4 texels
  // averaged, ≈3 mm) is a soft penumbra for the price of one texture read. The floor covers most
  // of the screen and on llvmpipe its per-pixel cost dominates the frame: a trilinear look-up
  // between levels 1 and 2 cost ~10 % of the frame more for a barely sharper edge.
  float s = textureLod(u_shadow, uv, 2.0).r;
  vec3 c = u_base;
  vec2 fw = fwidth(v_pos.xy);
  c = mix(c, c * 0.80, grid(v_pos.xy, fw, 10.0, 1.0) * 0.6);
  c = mix(c, c * 0.66, grid(v_pos.xy, fw, 50.0, 1.5));
  c *= 1.0 - 0.55 * clamp(s, 0.0, 1.0);
  // Fade the floor's edge into the background, computed here so that the floor is opaque (no
  // blending, and drawn before the background so that hidden pixels are never shaded twice).
  vec2 e = min(uv, 1.0 - uv);
  float a = smoothstep(0.0, 0.12, min(e.x, e.y));
  o_color = vec4(mix(background(gl_FragCoord.y / u_viewport_h), c, a), 1.0);
})";

const char* kBackgroundVs = R"(#version 330 core
out float v_y;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;
  v_y = p.y * 0.5 + 0.5;
  gl_Position = vec4(p, 1.0, 1.0);
})";

const char* kBackgroundFs = R"(#version 330 core
in float v_y;
out vec4 o_color;
)" BACKGROUND_FN R"(
void main() { o_color = vec4(background(v_y), 1.0); })";

// HUD quads in pixels (origin top-left): plain or textured (glyph alpha), with rounded corners.
const char* kHudVs = R"(#version 330 core
layout(location = 0) in vec2 a_uv;
uniform vec4 u_rect;      // x, y, w, h in pixels
uniform vec2 u_viewport;
out vec2 v_uv;
out vec2 v_px;
void main() {
  v_uv = a_uv;
  v_px = a_uv * u_rect.zw;
  vec2 p = u_rect.xy + v_px;
  gl_Position = vec4(p.x / u_viewport.x * 2.0 - 1.0, 1.0 - p.y / u_viewport.y * 2.0, 0.0, 1.0);
})";

const char* kHudFs = R"(#version 330 core
in vec2 v_uv;
in vec2 v_px;
uniform vec4 u_rect;
uniform vec4 u_color;
uniform int u_textured;
uniform float u_radius;
uniform sampler2D u_tex;
out vec4 o_color;
void main() {
  float a = u_color.a;
  if (u_textured == 1) {
    a *= texture(u_tex, v_uv).a;
  } else if (u_radius > 0.0) {
    vec2 half_size = u_rect.zw * 0.5;
    vec2 d = abs(v_px - half_size) - (half_size - vec2(u_radius));
    float dist = length(max(d, 0.0)) - u_radius;
    a *= 1.0 - smoothstep(-0.75, 0.75, dist);
  }
  o_color = vec4(u_color.rgb, a);
})";

// ---- GL helpers -------------------------------------------------------------------------------

// Throws with GL's info log when a shader did not compile or a program did not link: `get` and
// `get_log` are glGetShaderiv and glGetShaderInfoLog, or glGetProgramiv and glGetProgramInfoLog.
template <class Get, class GetLog>
void check_status(GLuint id, GLenum status, Get get, GetLog get_log, const std::string& what) {
  GLint ok = 0;
  get(id, status, &ok);
  if (!ok) {
    char log[2048];
    get_log(id, sizeof log, nullptr, log);
    throw std::runtime_error(what + ": " + log);
  }
}

GLuint compile(GLenum type, const char* src, const char* name) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  check_status(s, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, std::string("shader ") + name);
  return s;
}

struct Program {
  GLuint id = 0;
  void build(const char* vs, const char* fs, const char* name) {
    const GLuint v = compile(GL_VERTEX_SHADER, vs, name), f = compile(GL_FRAGMENT_SHADER, fs, name);
    id = glCreateProgram();
    glAttachShader(id, v);
    glAttachShader(id, f);
    glLinkProgram(id);
    glDeleteShader(v);
    glDeleteShader(f);
    check_status(id, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, std::string("program ") + name);
  }
  GLint loc(const char* n) const { return glGetUniformLocation(id, n); }
  void set(const char* n, const Mat4& m) const { glUniformMatrix4fv(loc(n), 1, GL_FALSE, m.data()); }
  void set(const char* n, const V3f& v) const { glUniform3f(loc(n), v.x(), v.y(), v.z()); }
  void set(const char* n, float a) const { glUniform1f(loc(n), a); }
  void set(const char* n, float a, float b) const { glUniform2f(loc(n), a, b); }
  void set(const char* n, float a, float b, float c, float d) const { glUniform4f(loc(n), a, b, c, d); }
  void seti(const char* n, int a) const { glUniform1i(loc(n), a); }
};

/// An indexed mesh on the GPU.
struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei count = 0;
  void create() {
    glGenVertexArrays(1, &vao);
    glGenBuffers(1, &vbo);
    glGenBuffers(1, &ebo);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex),
                          reinterpret_cast<const void*>(offsetof(MeshVertex, n)));
    glBindVertexArray(0);
  }
  std::size_t vbo_bytes = 0;
  void upload(const MeshData& m, GLenum usage, bool indices = true) {
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    const std::size_t bytes = m.vertices.size() * sizeof(MeshVertex);
    // Same size: rewrite the storage in place. A new glBufferData every frame made llvmpipe free
    // and allocate the buffer each time (heap growth, page faults); the previous frame's draws
    // are finished by then (read-back or swap), so the rewrite does not stall.
    if (bytes == vbo_bytes && usage == GL_STREAM_DRAW) {
      glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(bytes), m.vertices.data());
    } else {
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(bytes), m.vertices.data(), usage);
      vbo_bytes = bytes;
    }
    if (indices)
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(m.indices.size() * sizeof(std::uint32_t)), m.indices.data(),
                   usage);
    count = GLsizei(m.indices.size());
    glBindVertexArray(0);
  }
  void draw() const {
    glBindVertexArray(vao);
    glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, nullptr);
  }
  void destroy() {
    glDeleteBuffers(1, &vbo);
    glDeleteBuffers(1, &ebo);
    glDeleteVertexArrays(1, &vao);
  }
};

Mat4 look_at(const Vec3& eye, const Vec3& centre, const Vec3& up) {
  const V3f f = (centre - eye).normalized().cast<float>();
  const V3f s = f.cross(up.cast<float>()).normalized();
  const V3f u = s.cross(f);
  Mat4 m = Mat4::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  const V3f e = eye.cast<float>();
  m(0, 3) = -s.dot(e);
  m(1, 3) = -u.dot(e);
  m(2, 3) = f.dot(e);
  return m;
}

Mat4 perspective(double fovy, double aspect, double n, double f) {
  const float t = float(1.0 / std::tan(fovy / 2.0));
  Mat4 m = Mat4::Zero();
  m(0, 0) = t / float(aspect);
  m(1, 1) = t;
  m(2, 2) = float((f + n) / (n - f));
  m(2, 3) = float(2.0 * f * n / (n - f));
  m(3, 2) = -1.0f;
  return m;
}

Mat4 pose_matrix(const Pose& p, double scale = 1.0) {
  Mat4 m = Mat4::Identity();
  m.block<3, 3>(0, 0) = (p.q.normalized().toRotationMatrix() * scale).cast<float>();
  m.block<3, 1>(0, 3) = p.p.cast<float>();
  return m;
}

Mat4 translate_scale(const Vec3& t, double s) {
  Mat4 m = Mat4::Identity() * float(s);
  m(3, 3) = 1.0f;
  m.block<3, 1>(0, 3) = t.cast<float>();
  return m;
}

// A vertical post of the given radius (mm) from the floor at height fz up to p.
Mat4 post_matrix(const Vec3& p, double fz, float radius) {
  Mat4 post = Mat4::Identity();
  post(0, 0) = post(1, 1) = radius;
  post(2, 2) = float(std::max(p.z() - fz, 0.0));
  post.block<3, 1>(0, 3) = Vec3(p.x(), p.y(), fz).cast<float>();
  return post;
}

// The floor rectangle, mm (x0, y0, x1, y1): the scene's, or when it has none, fitted to the wire
// and the ring with a 60 mm margin.
std::array<double, 4> floor_rect(const Scene& s) {
  std::array<double, 4> rect{s.floor_rect[0], s.floor_rect[1], s.floor_rect[2], s.floor_rect[3]};
  if (!(rect[2] > rect[0] && rect[3] > rect[1])) {
    Eigen::AlignedBox3d box;
    for (const Vec3& p : s.wire) box.extend(p);
    box.extend(s.ring.p);
    const double m = 60.0;
    rect[0] = box.min().x() - m;
    rect[1] = box.min().y() - m;
    rect[2] = box.max().x() + m;
    rect[3] = box.max().y() + m;
  }
  return rect;
}

struct Rgba {
  float r, g, b, a;
};

// Palette.
const V3f kWireColour(0.80f, 0.62f, 0.30f);   // brass
const V3f kWireContact(0.92f, 0.16f, 0.10f);  // buzz: red
const V3f kRingColour(0.18f, 0.45f, 0.92f);
const V3f kTargetColour(0.25f, 0.95f, 0.45f);
const V3f kGoalColour(0.20f, 0.78f, 0.35f);
const V3f kStartColour(0.85f, 0.85f, 0.88f);
const Rgba kPanel{0.06f, 0.07f, 0.09f, 0.72f};
const Rgba kTextMain{0.96f, 0.97f, 0.98f, 1.0f};
const Rgba kTextDim{0.66f, 0.70f, 0.76f, 1.0f};
const Rgba kGaugeBack{1.0f, 1.0f, 1.0f, 0.12f};
const Rgba kGaugeFill{0.33f, 0.70f, 1.0f, 0.95f};
const Rgba kGaugeWarn{1.0f, 0.35f, 0.25f, 0.95f};

Rgba status_colour(const std::string& s) {
  if (s.find("CONTACT") != std::string::npos) return {1.0f, 0.42f, 0.35f, 1.0f};
  if (s.find("PAUSE") != std::string::npos) return {1.0f, 0.78f, 0.25f, 1.0f};
  if (s.find("RUN") != std::string::npos) return {0.45f, 0.92f, 0.55f, 1.0f};
  if (s.find("COMPLETE") != std::string::npos) return {0.45f, 0.80f, 1.0f, 1.0f};
  return kTextDim;
}

// Mesa allocates and frees its per-frame buffers (bins, vertex data, text textures) on the heap;
// glibc's default trims the heap top and serves large blocks by mmap, so the same memory was
// unmapped and page-faulted back in every frame (~100 faults a frame at 1280x720, each a trap to
// the kernel). Keep freed memory mapped: fixed thresholds far above any frame's needs. Process-
// wide and once; the game's memory is bounded by its largest frame.
void keep_heap_mapped() {
  static const bool done = [] {
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    return true;
  }();
  (void)done;
}

constexpr int kShadowW = 512, kShadowH = 320;
constexpr int kShadowMaxLevel = 2;  // the floor shader's look-up is in level 2

}  // namespace

struct Renderer::Impl {
  RendererOptions opt;
  Program mesh, shadow, floor, background, hud;
  GpuMesh wire, torus, sphere, cylinder, floor_quad;
  GLuint empty_vao = 0, hud_vao = 0, hud_vbo = 0;
  GLuint shadow_fbo = 0, shadow_tex = 0;
  GLuint msaa_fbo = 0, msaa_colour = 0, msaa_depth = 0;
  int msaa_w = 0, msaa_h = 0;
  MeshData wire_data, floor_data;
  std::size_t wire_index_count = 0;
  std::array<float, 5> floor_uploaded{};  // the floor quad's rect and height as last uploaded
  std::vector<Vec3> wire_points;
  double torus_major = -1.0, torus_tube = -1.0;  // the torus mesh's size as last built
  TextCache text;
  long triangles = 0;

  explicit Impl(const RendererOptions& o) : opt(o), text(o.font_dir) {
    keep_heap_mapped();
    mesh.build(kMeshVs, kMeshFs, "mesh");
    shadow.build(kShadowVs, kShadowFs, "shadow");
    floor.build(kFloorVs, kFloorFs, "floor");
    background.build(kBackgroundVs, kBackgroundFs, "background");
    hud.build(kHudVs, kHudFs, "hud");
    for (GpuMesh* m : {&wire, &torus, &sphere, &cylinder, &floor_quad}) m->create();
    sphere.upload(build_sphere(24, 12), GL_STATIC_DRAW);
    cylinder.upload(build_cylinder(16), GL_STATIC_DRAW);
    glGenVertexArrays(1, &empty_vao);
    // The HUD's unit quad (two triangles).
    const float quad[] = {0, 0, 1, 0, 1, 1, 0, 0, 1, 1, 0, 1};
    glGenVertexArrays(1, &hud_vao);
    glGenBuffers(1, &hud_vbo);
    glBindVertexArray(hud_vao);
    glBindBuffer(GL_ARRAY_BUFFER, hud_vbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    glBindVertexArray(0);
    // The shadow mask: one channel, linear filtering for the blur.
    glGenTextures(1, &shadow_tex);
    glBindTexture(GL_TEXTURE_2D, shadow_tex);
    // Levels 0..2 only: the floor samples level 2, and each generated level is a separate pass on
    // llvmpipe (the full chain of 512×320 was nine).
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, kShadowW, kShadowH, 0, GL_RED, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, kShadowMaxLevel);
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glGenFramebuffers(1, &shadow_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, shadow_tex, 0);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("the shadow framebuffer is incomplete");
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }

  ~Impl() {
    text.clear();
    for (GpuMesh* m : {&wire, &torus, &sphere, &cylinder, &floor_quad}) m->destroy();
    glDeleteVertexArrays(1, &empty_vao);
    glDeleteVertexArrays(1, &hud_vao);
    glDeleteBuffers(1, &hud_vbo);
    glDeleteFramebuffers(1, &shadow_fbo);
    glDeleteTextures(1, &shadow_tex);
    release_msaa();
    for (Program* p : {&mesh, &shadow, &floor, &background, &hud}) glDeleteProgram(p->id);
  }

  void release_msaa() {
    if (msaa_fbo) glDeleteFramebuffers(1, &msaa_fbo);
    if (msaa_colour) glDeleteRenderbuffers(1, &msaa_colour);
    if (msaa_depth) glDeleteRenderbuffers(1, &msaa_depth);
    msaa_fbo = msaa_colour = msaa_depth = 0;
    msaa_w = msaa_h = 0;
  }

  void ensure_msaa(int w, int h) {
    if (opt.samples <= 1 || (w == msaa_w && h == msaa_h)) return;
    release_msaa();
    glGenRenderbuffers(1, &msaa_colour);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_colour);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, opt.samples, GL_RGBA8, w, h);
    glGenRenderbuffers(1, &msaa_depth);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, opt.samples, GL_DEPTH_COMPONENT24, w, h);
    glGenFramebuffers(1, &msaa_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_colour);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("the multisampled framebuffer is incomplete");
    msaa_w = w;
    msaa_h = h;
  }

  // ---- the 3-D part ----

  /// What the passes of one frame share, worked out before the first.
  struct WorldFrame {
    V3f light;                   ///< unit, towards the key light
    std::array<double, 4> rect;  ///< the floor rectangle, mm: x0, y0, x1, y1
    double fz;                   ///< the floor's height, mm
    Mat4 ring_m;                 ///< the ring's model matrix
    Vec3 goal, start;            ///< the wire's ends, mm
    double marker_r;             ///< the goal marker's radius, mm (the start's is 0.8 of it)
    Mat4 vp;                     ///< the camera's view-projection
  };

  void draw_world(const Scene& s) {
    // (1) meshes
    update_wire(s);
    update_torus(s);
    const WorldFrame f = world_frame(s);
    triangles = 0;
    // (2) shadow mask
    draw_shadow_mask(s, f);
    // (3) the scene, multisampled: opaque meshes, the floor, the background behind them, then the
    // translucent ghost ring at the target pose
    begin_scene(s.width, s.height);
    draw_meshes(s, f);
    draw_floor(f, s.height);
    draw_background();
    if (s.show_target) draw_ghost_ring(s.target);
    // (4) resolve
    resolve(s.width, s.height);
  }

  // Wire mesh from this frame's centreline, resampled to rings about 0.75 wire radii apart (and
  // the ends): the spline is smooth at that spacing (a 20 mm bend deviates < 0.06 mm from its
  // chords), and the tube's vertex and triangle-setup cost (drawn twice: shadow and colour; on
  // llvmpipe setup and binning run on the calling thread) does not grow with the sampling of the
  // centreline. The centreline was ~1.2 mm between the points drawn before.
  void update_wire(const Scene& s) {
    wire_points.clear();
    if (!s.wire.empty()) {
      const double min_step2 = std::pow(0.75 * s.wire_radius_mm, 2.0);
      wire_points.push_back(s.wire.front());
      for (std::size_t i = 1; i + 1 < s.wire.size(); ++i)
        if ((s.wire[i] - wire_points.back()).squaredNorm() >= min_step2) wire_points.push_back(s.wire[i]);
      if (s.wire.size() > 1) wire_points.push_back(s.wire.back());
    }
    build_tube(wire_points, s.wire_radius_mm, 12, wire_data);
    // The tube's indices depend only on the point count: upload them when it changes.
    const bool new_indices = wire_data.indices.size() != wire_index_count;
    wire.upload(wire_data, GL_STREAM_DRAW, new_indices);
    wire.count = GLsizei(wire_data.indices.size());
    wire_index_count = wire_data.indices.size();
  }

  // The ring's torus, rebuilt only when its size changes.
  void update_torus(const Scene& s) {
    const double ring_major = s.ring_inner_radius_mm + s.ring_tube_radius_mm;
    if (torus.count == 0 || torus_major != ring_major || torus_tube != s.ring_tube_radius_mm) {
      torus.upload(build_torus(ring_major, s.ring_tube_radius_mm, 48, 12), GL_STATIC_DRAW);
      torus_major = ring_major;
      torus_tube = s.ring_tube_radius_mm;
    }
  }

  static WorldFrame world_frame(const Scene& s) {
    WorldFrame f;
    // Key light from above, front left.
    f.light = V3f(-0.35f, -0.55f, 1.0f).normalized();
    f.rect = floor_rect(s);
    f.fz = s.floor_z_mm;
    f.ring_m = pose_matrix(s.ring);
    f.goal = s.wire.empty() ? Vec3::Zero() : s.wire.back();
    f.start = s.wire.empty() ? Vec3::Zero() : s.wire.front();
    f.marker_r = s.wire_radius_mm * 1.6;
    const Camera& c = s.camera;
    Mat4 proj = perspective(c.fov_y_rad, double(s.width) / double(s.height), c.near_mm, c.far_mm);
    proj(0, 2) -= float(c.shift_x);  // x_ndc += shift_x (off-axis)
    f.vp = proj * look_at(c.eye, c.centre, c.up);
    return f;
  }

  // Shadows fall straight down (their own light, not the key light): a shadow is then exactly
  // below its caster, the cue for where the ring is over the wire.
  void draw_shadow_mask(const Scene& s, const WorldFrame& f) {
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
    glViewport(0, 0, kShadowW, kShadowH);
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendEquation(GL_MAX);
    glUseProgram(shadow.id);
    shadow.set("u_light", V3f(V3f::UnitZ()));
    shadow.set("u_floor", float(f.fz));
    shadow.set("u_rect", float(f.rect[0]), float(f.rect[1]), float(f.rect[2]), float(f.rect[3]));
    cast_shadow(wire, Mat4::Identity());
    cast_shadow(torus, f.ring_m);
    if (s.show_end_markers && !s.wire.empty()) {
      cast_shadow(sphere, translate_scale(f.goal, f.marker_r));
      cast_shadow(sphere, translate_scale(f.start, f.marker_r * 0.8));
    }
    glBlendEquation(GL_FUNC_ADD);
  }

  void cast_shadow(const GpuMesh& m, const Mat4& model) {
    shadow.set("u_model", model);
    m.draw();
    triangles += m.count / 3;
  }

  void begin_scene(int w, int h) {
    ensure_msaa(w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, opt.samples > 1 ? msaa_fbo : 0);
    glViewport(0, 0, w, h);
    glClearColor(0.2f, 0.25f, 0.3f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_BLEND);
  }

  // The opaque meshes, lit: the wire, the ring, the end markers on their posts, the ring's drop line.
  void draw_meshes(const Scene& s, const WorldFrame& f) {
    glEnable(GL_DEPTH_TEST);
    glUseProgram(mesh.id);
    mesh.set("u_viewproj", f.vp);
    mesh.set("u_light", f.light);
    mesh.set("u_fill", V3f(V3f(-f.light.x(), -f.light.y(), 0.3f).normalized()));
    mesh.set("u_eye", V3f(s.camera.eye.cast<float>()));
    draw_solid(wire, Mat4::Identity(), s.contact ? kWireContact : kWireColour, 1.0f, 0.55f, 40.0f);
    draw_solid(torus, f.ring_m, kRingColour, 1.0f, 0.7f, 60.0f);
    if (s.show_end_markers && !s.wire.empty()) {
      draw_solid(sphere, translate_scale(f.goal, f.marker_r), kGoalColour, 1.0f, 0.4f, 30.0f);
      draw_solid(sphere, translate_scale(f.start, f.marker_r * 0.8), kStartColour, 1.0f, 0.4f, 30.0f);
      // Posts from the floor to the end markers: heights against the floor's grid.
      for (const Vec3& p : {f.goal, f.start})
        draw_solid(cylinder, post_matrix(p, f.fz, 0.8f), V3f(0.55f, 0.55f, 0.58f), 1.0f, 0.2f, 20.0f);
    }
    // A drop line under the ring for its height above the floor.
    draw_solid(cylinder, post_matrix(s.ring.p, f.fz, 0.5f), V3f(0.35f, 0.55f, 0.95f), 1.0f, 0.1f, 10.0f);
  }

  /// One lit mesh through the mesh program (in use, its frame's uniforms set).
  void draw_solid(const GpuMesh& m, const Mat4& model, const V3f& colour, float alpha, float spec, float shine) {
    mesh.set("u_model", model);
    mesh.set("u_color", colour);
    mesh.set("u_alpha", alpha);
    mesh.set("u_spec", spec);
    mesh.set("u_shine", shine);
    m.draw();
    triangles += m.count / 3;
  }

  // Floor: the shadow rectangle, fading out at its edges.
  void draw_floor(const WorldFrame& f, int h) {
    const std::array<double, 4>& rect = f.rect;
    const double fz = f.fz;
    floor_data.vertices = {{{float(rect[0]), float(rect[1]), float(fz)}, {0, 0, 1}},
                           {{float(rect[2]), float(rect[1]), float(fz)}, {0, 0, 1}},
                           {{float(rect[2]), float(rect[3]), float(fz)}, {0, 0, 1}},
                           {{float(rect[0]), float(rect[3]), float(fz)}, {0, 0, 1}}};
    floor_data.indices = {0, 1, 2, 0, 2, 3};
    const std::array<float, 5> floor_key{float(rect[0]), float(rect[1]), float(rect[2]), float(rect[3]), float(fz)};
    if (floor_quad.count == 0 || floor_key != floor_uploaded) {
      floor_quad.upload(floor_data, GL_STATIC_DRAW);
      floor_uploaded = floor_key;
    }
    glUseProgram(floor.id);
    floor.set("u_viewport_h", float(h));
    floor.set("u_viewproj", f.vp);
    floor.set("u_rect", float(rect[0]), float(rect[1]), float(rect[2]), float(rect[3]));
    floor.set("u_texel", 1.0f / kShadowW, 1.0f / kShadowH);
    floor.set("u_base", V3f(0.82f, 0.81f, 0.78f));
    floor.seti("u_shadow", 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, shadow_tex);
    glGenerateMipmap(GL_TEXTURE_2D);  // the blur of the shadow mask
    floor_quad.draw();
  }

  // Background last, at the far plane: only where nothing else was drawn.
  void draw_background() {
    glUseProgram(background.id);
    glBindVertexArray(empty_vao);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
  }

  // Translucent last: the ghost ring at the target pose.
  void draw_ghost_ring(const Pose& target) {
    glUseProgram(mesh.id);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    draw_solid(torus, pose_matrix(target), kTargetColour, 0.35f, 0.3f, 30.0f);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }

  // The multisampled frame into the default framebuffer.
  void resolve(int w, int h) {
    if (opt.samples > 1) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
      glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }
  }

  // ---- the HUD ----

  // The renderer's fonts as the layout measures them.
  struct FontMeasure : TextMeasure {
    TextCache& text;
    explicit FontMeasure(TextCache& t) : text(t) {}
    TextSize size(const std::string& s, HudFont font, int px) override {
      if (s.empty()) return {};
      const TextTexture& t = text.get(s, style_of(font), px);
      return {float(t.width), float(t.height)};
    }
  };

  static TextStyle style_of(HudFont f) {
    return f == HudFont::Bold ? TextStyle::Bold : f == HudFont::Mono ? TextStyle::Mono : TextStyle::Regular;
  }

  int vw = 0, vh = 0;

  void quad(float x, float y, float w, float h, const Rgba& c, float radius = 0.0f) {
    hud.set("u_rect", x, y, w, h);
    hud.set("u_color", c.r, c.g, c.b, c.a);
    hud.seti("u_textured", 0);
    hud.set("u_radius", radius);
    glDrawArrays(GL_TRIANGLES, 0, 6);
  }
  /// Draws text with its top-left at (x, y); returns its width.
  float label(const std::string& s, TextStyle style, int px, float x, float y, const Rgba& c) {
    if (s.empty()) return 0.0f;
    const TextTexture& t = text.get(s, style, px);
    glBindTexture(GL_TEXTURE_2D, t.texture);
    hud.set("u_rect", std::round(x), std::round(y), float(t.width), float(t.height));
    hud.set("u_color", c.r, c.g, c.b, c.a);
    hud.seti("u_textured", 1);
    hud.set("u_radius", 0.0f);
    glDrawArrays(GL_TRIANGLES, 0, 6);
    return float(t.width);
  }
  float text_width(const std::string& s, TextStyle style, int px) {
    return s.empty() ? 0.0f : float(text.get(s, style, px).width);
  }

  std::vector<HudItem> layout(const Scene& s) {
    FontMeasure m(text);
    return render::hud_layout(s, m);
  }

  // Every element of the layout, in its order.
  void draw_hud(const Scene& s) {
    begin_hud(s.width, s.height);
    const float k = std::clamp(float(vh) / 720.0f, 0.6f, 2.5f);
    for (const HudItem& i : layout(s)) draw_item(i, k);
    glBindVertexArray(0);
    glDisable(GL_BLEND);
    text.end_frame();
  }

  void draw_item(const HudItem& i, float k) {
    const TextStyle st = style_of(i.font);
    switch (i.kind) {
      case HudItem::Kind::Panel:
        quad(i.x, i.y, i.w, i.h, kPanel, 10 * k);
        break;
      case HudItem::Kind::Title:
      case HudItem::Kind::OverlayTitle:
      case HudItem::Kind::OverlayLine:
        label(i.text, st, i.font_px, i.x, i.y, kTextMain);
        break;
      case HudItem::Kind::Status: {
        const Rgba sc = status_colour(i.value);
        quad(i.x, i.y + 3 * k, 8 * k, 8 * k + 6 * k, sc, 3 * k);
        label(i.value, st, i.font_px, i.x + 16 * k, i.y, sc);
        break;
      }
      case HudItem::Kind::Row:
      case HudItem::Kind::Gauge:
        // The label at the left, dim, and the value aligned right.
        label(i.text, st, i.font_px, i.x, i.y, kTextDim);
        label(i.value, st, i.font_px, i.x + i.w - text_width(i.value, st, i.font_px), i.y, kTextMain);
        if (i.kind == HudItem::Kind::Gauge) {
          const float by = i.y + 22 * k, bh = 9 * k;
          quad(i.x, by, i.w, bh, kGaugeBack, bh / 2);
          if (i.fraction > 0)
            quad(i.x, by, std::max(float(i.fraction) * i.w, bh), bh, i.fraction > i.warn_at ? kGaugeWarn : kGaugeFill,
                 bh / 2);
        }
        break;
      case HudItem::Kind::Hint:
        quad(i.x, i.y, i.w, i.h, kPanel, 8 * k);
        label(i.text, st, i.font_px, i.x + 14 * k, i.y + 5 * k, kTextDim);
        break;
      case HudItem::Kind::Overlay:
        quad(i.x, i.y, i.w, i.h, {0.05f, 0.06f, 0.08f, 0.86f}, 14 * k);
        break;
      case HudItem::Kind::Timeline: {
        // The text above the track on a panel of its own, the track, its fill to the position, a
        // knob there, and a thin mark at a seek's target.
        const float tw = text_width(i.value, st, i.font_px);
        quad(i.x - 8 * k, i.y - 30 * k, std::max(tw + 16 * k, 120 * k), 24 * k, kPanel, 6 * k);
        label(i.value, st, i.font_px, i.x, i.y - 27 * k, kTextMain);
        quad(i.x, i.y, i.w, i.h, {0.06f, 0.07f, 0.09f, 0.80f}, i.h / 2);
        const float fx = float(i.fraction) * i.w;
        if (fx > 0) quad(i.x, i.y, std::max(fx, i.h), i.h, kGaugeFill, i.h / 2);
        if (i.target >= 0) quad(i.x + float(i.target) * i.w - 1.5f * k, i.y - 5 * k, 3 * k, i.h + 10 * k, kGaugeWarn);
        quad(i.x + fx - 8 * k, i.y + i.h / 2 - 8 * k, 16 * k, 16 * k, kTextMain, 8 * k);
        break;
      }
      case HudItem::Kind::Banner:
        // Over its own shadow.
        label(i.value, st, i.font_px, i.x + 4 * k, i.y + 4 * k, {0, 0, 0, 0.45f});
        label(i.value, st, i.font_px, i.x, i.y, kTextMain);
        break;
    }
  }

  void begin_hud(int w, int h) {
    vw = w;
    vh = h;
    glViewport(0, 0, vw, vh);
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glUseProgram(hud.id);
    hud.set("u_viewport", float(vw), float(vh));
    hud.seti("u_tex", 0);
    glActiveTexture(GL_TEXTURE0);
    glBindVertexArray(hud_vao);
  }
};

Renderer::Renderer(const RendererOptions& opt) : impl_(std::make_unique<Impl>(opt)) {}
Renderer::~Renderer() = default;

void Renderer::draw(const Scene& scene) {
  if (scene.width < 1 || scene.height < 1) return;
  impl_->draw_world(scene);
  impl_->draw_hud(scene);
}

void Renderer::finish() { glFinish(); }

void Renderer::read_pixels(int width, int height, Image& img) {
  if (img.width != width || img.height != height) img = Image(width, height);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
  // GL rows run bottom to top; images top to bottom.
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  for (int y = 0; y < height / 2; ++y)
    std::swap_ranges(img.rgba.begin() + std::ptrdiff_t(y * row), img.rgba.begin() + std::ptrdiff_t((y + 1) * row),
                     img.rgba.begin() + std::ptrdiff_t((height - 1 - y) * row));
}

long Renderer::triangles_last_frame() const noexcept { return impl_->triangles; }

std::vector<HudItem> Renderer::hud_layout(const Scene& scene) { return impl_->layout(scene); }

}  // namespace sh::render
