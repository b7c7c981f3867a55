#include "llvmpipe/llvmpipe_frame.h"

#include <cstring>
#include <stdexcept>
#include <vector>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include "llvmpipe/llvmpipe_gl.h"

#include <glm/mat4x4.hpp>

#include "render/texture.h"

namespace mtp::bench {
namespace {

constexpr int kDepthBits = 24;  // scene-spec.md §3: any format of at least 24 bits
constexpr int kGlMajor = 3, kGlMinor = 3;

const char* const kVertexShader = R"(#version 330 compatibility
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 uv;
uniform mat4 model;
uniform mat4 clip_from_world;
out vec3 world_pos;
out vec3 world_normal;
out vec2 tex_uv;
void main() {
  vec4 w = model * vec4(position, 1.0);
  world_pos = w.xyz;
  world_normal = mat3(model) * normal;
  tex_uv = uv;
  gl_Position = clip_from_world * w;
}
)";

const char* const kFragmentShader = R"(#version 330 compatibility
in vec3 world_pos;
in vec3 world_normal;
in vec2 tex_uv;
uniform vec3 eye;
uniform vec3 to_light;
uniform vec3 ambient;
uniform vec3 diffuse;
uniform vec3 specular;
uniform float shininess;
uniform bool textured;
uniform vec2 uv_scale;
uniform sampler2D tex;
layout(location = 0) out vec4 colour;
void main() {
  vec3 N = normalize(world_normal);
  vec3 V = normalize(eye - world_pos);
  vec3 H = normalize(to_light + V);
  float ndl = max(dot(N, to_light), 0.0);
  float spec = ndl > 0.0 ? pow(max(dot(N, H), 0.0), shininess) : 0.0;
  vec3 t = textured ? texture(tex, tex_uv * uv_scale).rgb : vec3(1.0);
  colour = vec4(clamp(ambient * t + diffuse * t * ndl + specular * spec, 0.0, 1.0), 1.0);
}
)";

void uniform(GLuint program, const char* name, const glm::vec3& v) {
  glUniform3f(glGetUniformLocation(program, name), v.x, v.y, v.z);
}

}  // namespace

struct LlvmpipeFrame::State {
  OSMesaContext context = nullptr;
  int width = 0, height = 0, samples = 1;
  std::vector<std::uint8_t> buffer;  // OSMesa's colour buffer, RGBA8, row 0 at the bottom
  GLuint program = 0, vbo = 0, ibo = 0, texture = 0, fbo = 0, colour_rb = 0, depth_rb = 0;
  GLsizei index_count = 0;
};

LlvmpipeFrame::LlvmpipeFrame(const render::Scene& scene, const render::Camera& camera, int width, int height,
                             int samples)
    : s_(std::make_unique<State>()) {
  if (scene.objects.empty()) throw std::invalid_argument("llvmpipe: the scene has no object");
  s_->width = width;
  s_->height = height;
  s_->samples = samples;
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         kDepthBits,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_COMPAT_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         kGlMajor,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         kGlMinor,
                         0};
  s_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!s_->context) throw std::runtime_error("llvmpipe: OSMesaCreateContextAttribs failed");
  s_->buffer.resize(static_cast<std::size_t>(width) * height * 4);
  if (!OSMesaMakeCurrent(s_->context, s_->buffer.data(), GL_UNSIGNED_BYTE, width, height))
    throw std::runtime_error("llvmpipe: OSMesaMakeCurrent failed");

  const render::Object& object = scene.objects.front();
  const GLuint vs = compile_shader(GL_VERTEX_SHADER, kVertexShader, "a shader"),
               fs = compile_shader(GL_FRAGMENT_SHADER, kFragmentShader, "a shader");
  s_->program = glCreateProgram();
  glAttachShader(s_->program, vs);
  glAttachShader(s_->program, fs);
  glLinkProgram(s_->program);
  GLint linked = 0;
  glGetProgramiv(s_->program, GL_LINK_STATUS, &linked);
  if (!linked) throw std::runtime_error("llvmpipe: the program does not link");
  glUseProgram(s_->program);
  const glm::mat4 model(object.model), clip(camera.clip_from_world());
  glUniformMatrix4fv(glGetUniformLocation(s_->program, "model"), 1, GL_FALSE, &model[0][0]);
  glUniformMatrix4fv(glGetUniformLocation(s_->program, "clip_from_world"), 1, GL_FALSE, &clip[0][0]);
  uniform(s_->program, "eye", glm::vec3(camera.position()));
  if (scene.lighting.directional.size() != 1 || !scene.lighting.point.empty())
    throw std::invalid_argument("llvmpipe: the shader has exactly one directional light");
  const render::DirectionalLight& light = scene.lighting.directional.front();
  uniform(s_->program, "to_light", light.to_light);
  const render::Material& m = object.material;
  uniform(s_->program, "ambient", m.ambient * scene.lighting.ambient);
  uniform(s_->program, "diffuse", m.diffuse * light.intensity);
  uniform(s_->program, "specular", m.specular * light.intensity);
  glUniform1f(glGetUniformLocation(s_->program, "shininess"), m.shininess);
  glUniform1i(glGetUniformLocation(s_->program, "textured"), m.texture ? 1 : 0);
  glUniform2f(glGetUniformLocation(s_->program, "uv_scale"), m.uv_scale.x, m.uv_scale.y);
  glUniform1i(glGetUniformLocation(s_->program, "tex"), 0);

  // The mesh, once: interleaved position, normal, uv (render::Vertex is the spec's 32-byte layout).
  glGenBuffers(1, &s_->vbo);
  glBindBuffer(GL_ARRAY_BUFFER, s_->vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(object.mesh.vertices.size() * sizeof(render::Vertex)),
               object.mesh.vertices.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &s_->ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, s_->ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(object.mesh.indices.size() * sizeof(std::uint32_t)),
               object.mesh.indices.data(), GL_STATIC_DRAW);
  s_->index_count = static_cast<GLsizei>(object.mesh.indices.size());
  const auto stride = static_cast<GLsizei>(sizeof(render::Vertex));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(12));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(24));

  if (m.texture) {
    // The project's mip chain, level by level, so both renderers sample the same texels.
    glGenTextures(1, &s_->texture);
    glBindTexture(GL_TEXTURE_2D, s_->texture);
    for (int i = 0; i < m.texture->level_count(); ++i) {
      const render::MipLevel& l = m.texture->level(i);
      glTexImage2D(GL_TEXTURE_2D, i, GL_RGBA8, l.width, l.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                   l.texels.data());
    }
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, m.texture->level_count() - 1);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  }

  if (samples > 1) {
    glGenFramebuffers(1, &s_->fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, s_->fbo);
    glGenRenderbuffers(1, &s_->colour_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, s_->colour_rb);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, s_->colour_rb);
    glGenRenderbuffers(1, &s_->depth_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, s_->depth_rb);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, s_->depth_rb);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("llvmpipe: the multisampled framebuffer is incomplete");
    GLint got = 0;
    glGetIntegerv(GL_SAMPLES, &got);
    if (got != samples) throw std::runtime_error("llvmpipe: the framebuffer has another sample count");
    glEnable(GL_MULTISAMPLE);
  }
  glViewport(0, 0, width, height);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glDisable(GL_BLEND);
  glDisable(GL_DITHER);
  const render::Rgba8 c = scene.clear_color;
  glClearColor(c.r / 255.0f, c.g / 255.0f, c.b / 255.0f, c.a / 255.0f);
  glClearDepth(1.0);
  glFinish();
  if (glGetError() != GL_NO_ERROR) throw std::runtime_error("llvmpipe: a GL error while setting up");
}

LlvmpipeFrame::~LlvmpipeFrame() {
  if (s_->context) OSMesaDestroyContext(s_->context);
}

void LlvmpipeFrame::draw() {
  glBindFramebuffer(GL_FRAMEBUFFER, s_->fbo);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDrawElements(GL_TRIANGLES, s_->index_count, GL_UNSIGNED_INT, nullptr);
  if (s_->fbo) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, s_->fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, 0, s_->width, s_->height, 0, 0, s_->width, s_->height, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
  }
  glFinish();
}

render::ColorImage LlvmpipeFrame::image() const {
  render::ColorImage img(s_->width, s_->height);
  std::memcpy(img.pixels.data(), s_->buffer.data(), s_->buffer.size());
  return img;
}

std::string LlvmpipeFrame::renderer() {
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return r ? r : "?";
}

}  // namespace mtp::bench
