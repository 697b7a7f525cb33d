#include "render/gl.h"

#include <algorithm>

#include <glm/gtc/type_ptr.hpp>

#include "core/errors.h"

namespace autocage::render::gl {

namespace {

Handle<ShaderTraits> compile_shader(const std::string& name, GLenum type, const char* source) {
  Handle<ShaderTraits> shader(glCreateShader(type));
  GLuint id = shader.id();
  glShaderSource(id, 1, &source, nullptr);
  glCompileShader(id);
  GLint ok = 0;
  glGetShaderiv(id, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetShaderiv(id, GL_INFO_LOG_LENGTH, &length);
    std::string log(std::max(length, 1), '\0');
    glGetShaderInfoLog(id, length, nullptr, log.data());
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    for (char& c : log) c = c == '\n' ? ' ' : c;  // errors are one line
    throw Error("shader " + name + (type == GL_VERTEX_SHADER ? " (vertex)" : " (fragment)") +
                " does not compile: " + log);
  }
  return shader;
}

}  // namespace

Buffer::Buffer(GLenum target, const void* data, size_t bytes) {
  GLuint id = 0;
  glGenBuffers(1, &id);
  handle_ = Handle<BufferTraits>(id);
  glBindBuffer(target, id);
  glBufferData(target, static_cast<GLsizeiptr>(bytes), data, GL_STATIC_DRAW);
}

VertexArray VertexArray::create() {
  GLuint id = 0;
  glGenVertexArrays(1, &id);
  VertexArray vao;
  vao.handle_ = Handle<VertexArrayTraits>(id);
  return vao;
}

void VertexArray::bind() const { glBindVertexArray(handle_.id()); }

Program::Program(const std::string& name, const char* vertex_source, const char* fragment_source) {
  if (!vertex_source || !fragment_source) throw Error("shader program " + name + " has no source");
  Handle<ShaderTraits> vs = compile_shader(name, GL_VERTEX_SHADER, vertex_source);
  Handle<ShaderTraits> fs = compile_shader(name, GL_FRAGMENT_SHADER, fragment_source);
  handle_ = Handle<ProgramTraits>(glCreateProgram());
  GLuint id = handle_.id();
  glAttachShader(id, vs.id());
  glAttachShader(id, fs.id());
  glLinkProgram(id);
  glDetachShader(id, vs.id());
  glDetachShader(id, fs.id());
  GLint ok = 0;
  glGetProgramiv(id, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetProgramiv(id, GL_INFO_LOG_LENGTH, &length);
    std::string log(std::max(length, 1), '\0');
    glGetProgramInfoLog(id, length, nullptr, log.data());
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    for (char& c : log) c = c == '\n' ? ' ' : c;
    throw Error("shader program " + name + " does not link: " + log);
  }
}

void Program::use() const { glUseProgram(handle_.id()); }

GLint Program::location(const char* uniform) const {
  auto it = locations_.find(uniform);
  if (it != locations_.end()) return it->second;
  GLint loc = glGetUniformLocation(handle_.id(), uniform);
  locations_.emplace(uniform, loc);
  return loc;
}

void Program::set(const char* uniform, const glm::mat4& m) const {
  glUniformMatrix4fv(location(uniform), 1, GL_FALSE, glm::value_ptr(m));
}
void Program::set(const char* uniform, const glm::vec4& v) const {
  glUniform4fv(location(uniform), 1, glm::value_ptr(v));
}
void Program::set(const char* uniform, float f) const { glUniform1f(location(uniform), f); }
void Program::set(const char* uniform, bool b) const { glUniform1i(location(uniform), b ? 1 : 0); }

Renderbuffer::Renderbuffer(GLenum format, int width, int height, int samples) {
  GLuint id = 0;
  glGenRenderbuffers(1, &id);
  handle_ = Handle<RenderbufferTraits>(id);
  glBindRenderbuffer(GL_RENDERBUFFER, id);
  if (samples > 0) {
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height);
  } else {
    glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
  }
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
}

Framebuffer::Framebuffer(int width, int height, int samples)
    : color_(GL_RGBA8, width, height, samples),
      depth_(GL_DEPTH_COMPONENT24, width, height, samples),
      width_(width),
      height_(height),
      samples_(samples) {
  GLuint id = 0;
  glGenFramebuffers(1, &id);
  handle_ = Handle<FramebufferTraits>(id);
  const GLuint previous_draw = bound_draw_framebuffer(), previous_read = bound_read_framebuffer();
  glBindFramebuffer(GL_FRAMEBUFFER, id);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_.id());
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_.id());
  GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, previous_draw);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, previous_read);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw Error("framebuffer " + std::to_string(width) + "x" + std::to_string(height) + " with " +
                std::to_string(samples) + " samples is incomplete (status " +
                std::to_string(status) + ")");
  }
}

GLuint bound_draw_framebuffer() {
  GLint id = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &id);
  return static_cast<GLuint>(id);
}

GLuint bound_read_framebuffer() {
  GLint id = 0;
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &id);
  return static_cast<GLuint>(id);
}

}  // namespace autocage::render::gl
