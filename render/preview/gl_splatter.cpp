#include "render/preview/gl_splatter.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/glext.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vslsph::render {

namespace {

const char* const kSplatVertex = R"(#version 330 core
layout(location = 0) in vec3 center;
layout(location = 1) in float radius;
layout(location = 2) in vec3 color;
uniform mat4 view;
uniform mat4 projection;
out vec2 corner;
out vec3 v_color;
out vec3 center_view;
out float v_radius;
void main() {
  // Triangle strip of a unit quad, two triangles.
  corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1)) * 2.0 - 1.0;
  v_color = color;
  v_radius = radius;
  center_view = (view * vec4(center, 1.0)).xyz;
  gl_Position = projection * vec4(center_view + vec3(corner * radius, 0.0), 1.0);
}
)";

const char* const kSplatFragment = R"(#version 330 core
in vec2 corner;
in vec3 v_color;
in vec3 center_view;
in float v_radius;
uniform mat4 projection;
uniform int flat_discs;
out vec4 frag;
void main() {
  float r2 = dot(corner, corner);
  if (r2 > 1.0) discard;
  if (flat_discs != 0) {
    frag = vec4(v_color, 1.0);
    gl_FragDepth = gl_FragCoord.z;
    return;
  }
  vec3 n = vec3(corner, sqrt(1.0 - r2));
  vec3 light = normalize(vec3(-0.4, 0.6, 0.7));
  float diffuse = max(dot(n, light), 0.0);
  float spec = pow(max(dot(reflect(-light, n), vec3(0.0, 0.0, 1.0)), 0.0), 40.0);
  frag = vec4(v_color * (0.35 + 0.65 * diffuse) + vec3(0.25 * spec), 1.0);
  vec4 clip = projection * vec4(center_view + v_radius * n, 1.0);
  gl_FragDepth = 0.5 * (clip.z / clip.w) + 0.5;
}
)";

const char* const kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 view;
uniform mat4 projection;
out vec3 p_view;
void main() {
  p_view = (view * vec4(position, 1.0)).xyz;
  gl_Position = projection * vec4(p_view, 1.0);
}
)";

const char* const kMeshFragment = R"(#version 330 core
in vec3 p_view;
uniform int flat_discs;
out vec4 frag;
void main() {
  float shade = 1.0;
  if (flat_discs == 0) {
    vec3 n = normalize(cross(dFdx(p_view), dFdy(p_view)));
    shade = 0.45 + 0.45 * abs(dot(n, normalize(vec3(-0.4, 0.6, 0.7))));
  }
  frag = vec4(vec3(0.55 * shade), 1.0);
}
)";

GLuint compile(GLenum type, const char* source) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("preview: shader compilation failed: ") + log);
  }
  return s;
}

GLuint link(const char* vs, const char* fs) {
  const GLuint p = glCreateProgram();
  const GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("preview: shader link failed: ") + log);
  }
  return p;
}

}  // namespace

GlView orthographic_view(float x0, float x1, float y0, float y1) {
  GlView v;
  v.flat = true;
  Eigen::Matrix4f p = Eigen::Matrix4f::Identity();
  p(0, 0) = 2 / (x1 - x0);
  p(1, 1) = 2 / (y1 - y0);
  p(2, 2) = -1;  // z in [-1, 1] maps to depth; all of a 2D frame lies at z = 0
  p(0, 3) = -(x1 + x0) / (x1 - x0);
  p(1, 3) = -(y1 + y0) / (y1 - y0);
  v.projection = p;
  return v;
}

GlView perspective_view(const Eigen::Vector3f& eye, const Eigen::Vector3f& target, const Eigen::Vector3f& up,
                        float fov_y_deg, float aspect, float n, float f) {
  GlView v;
  const Eigen::Vector3f fw = (target - eye).normalized();
  const Eigen::Vector3f s = fw.cross(up).normalized();
  const Eigen::Vector3f u = s.cross(fw);
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
  view.block<1, 3>(0, 0) = s.transpose();
  view.block<1, 3>(1, 0) = u.transpose();
  view.block<1, 3>(2, 0) = -fw.transpose();
  view(0, 3) = -s.dot(eye);
  view(1, 3) = -u.dot(eye);
  view(2, 3) = fw.dot(eye);
  const float t = 1.0f / std::tan(0.5f * fov_y_deg * 3.14159265358979f / 180.0f);
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = (f + n) / (n - f);
  p(2, 3) = 2 * f * n / (n - f);
  p(3, 2) = -1;
  v.view = view;
  v.projection = p;
  return v;
}

struct GlSplatter::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;  ///< RGBA, bottom row first
  GLuint splat_program = 0, mesh_program = 0, vao = 0, splat_vbo = 0, mesh_vbo = 0;
};

GlSplatter::GlSplatter(int width, int height) : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->context) throw std::runtime_error("preview: OSMesa cannot create an OpenGL 3.3 core context");
  impl_->buffer.resize(std::size_t(width) * height * 4);
  if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(impl_->context);
    throw std::runtime_error("preview: OSMesaMakeCurrent failed for " + std::to_string(width) + "x" +
                             std::to_string(height));
  }
  impl_->splat_program = link(kSplatVertex, kSplatFragment);
  impl_->mesh_program = link(kMeshVertex, kMeshFragment);
  glGenVertexArrays(1, &impl_->vao);
  glGenBuffers(1, &impl_->splat_vbo);
  glGenBuffers(1, &impl_->mesh_vbo);
}

GlSplatter::~GlSplatter() {
  if (!impl_->context) return;
  OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_);
  glDeleteBuffers(1, &impl_->splat_vbo);
  glDeleteBuffers(1, &impl_->mesh_vbo);
  glDeleteVertexArrays(1, &impl_->vao);
  glDeleteProgram(impl_->splat_program);
  glDeleteProgram(impl_->mesh_program);
  OSMesaDestroyContext(impl_->context);
}

Image8 GlSplatter::draw(const GlView& v, const std::vector<Splat>& splats, const std::vector<float>& walls,
                        const std::vector<float>& obstacles, const std::array<float, 3>& bg) {
  OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_);
  glViewport(0, 0, width_, height_);
  glClearColor(bg[0], bg[1], bg[2], 1);
  glClearDepth(1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glBindVertexArray(impl_->vao);
  const GLint flat = v.flat ? 1 : 0;

  for (int pass = 0; pass < 2; ++pass) {
    const std::vector<float>& tris = pass == 0 ? walls : obstacles;
    if (tris.empty()) continue;
    if (pass == 0) {
      glEnable(GL_CULL_FACE);
      glCullFace(GL_BACK);
    }
    glUseProgram(impl_->mesh_program);
    glUniformMatrix4fv(glGetUniformLocation(impl_->mesh_program, "view"), 1, GL_FALSE, v.view.data());
    glUniformMatrix4fv(glGetUniformLocation(impl_->mesh_program, "projection"), 1, GL_FALSE, v.projection.data());
    glUniform1i(glGetUniformLocation(impl_->mesh_program, "flat_discs"), flat);
    glBindBuffer(GL_ARRAY_BUFFER, impl_->mesh_vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(tris.size() * sizeof(float)), tris.data(), GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    glVertexAttribDivisor(0, 0);
    glDisableVertexAttribArray(1);
    glDisableVertexAttribArray(2);
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(tris.size() / 3));
    glDisable(GL_CULL_FACE);
  }
  if (!splats.empty()) {
    glUseProgram(impl_->splat_program);
    glUniformMatrix4fv(glGetUniformLocation(impl_->splat_program, "view"), 1, GL_FALSE, v.view.data());
    glUniformMatrix4fv(glGetUniformLocation(impl_->splat_program, "projection"), 1, GL_FALSE, v.projection.data());
    glUniform1i(glGetUniformLocation(impl_->splat_program, "flat_discs"), flat);
    glBindBuffer(GL_ARRAY_BUFFER, impl_->splat_vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(splats.size() * sizeof(Splat)), splats.data(), GL_STREAM_DRAW);
    const auto stride = GLsizei(sizeof(Splat));
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Splat, center)));
    glVertexAttribDivisor(0, 1);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Splat, radius)));
    glVertexAttribDivisor(1, 1);
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Splat, color)));
    glVertexAttribDivisor(2, 1);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(splats.size()));
    glVertexAttribDivisor(0, 0);
    glVertexAttribDivisor(1, 0);
    glVertexAttribDivisor(2, 0);
  }
  glFinish();
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) throw std::runtime_error("preview: OpenGL error " + std::to_string(int(error)));

  Image8 out;
  out.width = width_;
  out.height = height_;
  out.rgb.resize(3 * std::size_t(width_) * height_);
  for (int y = 0; y < height_; ++y) {
    const unsigned char* row = &impl_->buffer[4 * std::size_t(height_ - 1 - y) * width_];
    for (int x = 0; x < width_; ++x)
      for (int c = 0; c < 3; ++c) out.rgb[3 * (std::size_t(y) * width_ + x) + c] = row[4 * x + c];
  }
  return out;
}

}  // namespace vslsph::render
