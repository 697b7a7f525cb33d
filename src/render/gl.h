// Move-only owners for the OpenGL objects the renderer uses: each GL name has exactly one owner,
// deleted when it goes away. Include this before anything else that pulls in GL headers.
#pragma once

#include <glad/gl.h>

#include <string>
#include <unordered_map>
#include <utility>

#include <glm/glm.hpp>

namespace autocage::render::gl {

/// One GL name plus how to delete it. Deleting needs the context that made it to be current.
template <class Traits>
class Handle {
 public:
  Handle() = default;
  explicit Handle(GLuint id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset() {
    if (id_) Traits::destroy(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

struct BufferTraits {
  static void destroy(GLuint id) { glDeleteBuffers(1, &id); }
};
struct VertexArrayTraits {
  static void destroy(GLuint id) { glDeleteVertexArrays(1, &id); }
};
struct ShaderTraits {
  static void destroy(GLuint id) { glDeleteShader(id); }
};
struct ProgramTraits {
  static void destroy(GLuint id) { glDeleteProgram(id); }
};
struct RenderbufferTraits {
  static void destroy(GLuint id) { glDeleteRenderbuffers(1, &id); }
};
struct FramebufferTraits {
  static void destroy(GLuint id) { glDeleteFramebuffers(1, &id); }
};

/// A buffer object (vertices or indices).
class Buffer {
 public:
  /// Creates the buffer and fills it (GL_STATIC_DRAW); target is GL_ARRAY_BUFFER or
  /// GL_ELEMENT_ARRAY_BUFFER and stays bound.
  Buffer(GLenum target, const void* data, size_t bytes);
  Buffer() = default;
  GLuint id() const { return handle_.id(); }

 private:
  Handle<BufferTraits> handle_;
};

/// A vertex array object: which buffers feed which attributes.
class VertexArray {
 public:
  static VertexArray create();
  VertexArray() = default;
  void bind() const;
  GLuint id() const { return handle_.id(); }
  explicit operator bool() const { return bool(handle_); }

 private:
  Handle<VertexArrayTraits> handle_;
};

/// A linked shader program, with its uniform locations cached by name.
class Program {
 public:
  /// Compiles and links; raises Error with `name` and the GLSL log on failure.
  Program(const std::string& name, const char* vertex_source, const char* fragment_source);
  Program() = default;
  void use() const;
  GLuint id() const { return handle_.id(); }

  void set(const char* uniform, const glm::mat4& m) const;
  void set(const char* uniform, const glm::vec4& v) const;
  void set(const char* uniform, float f) const;
  void set(const char* uniform, bool b) const;

 private:
  GLint location(const char* uniform) const;
  Handle<ProgramTraits> handle_;
  mutable std::unordered_map<std::string, GLint> locations_;
};

/// A renderbuffer with storage, multisampled if samples > 0.
class Renderbuffer {
 public:
  Renderbuffer(GLenum format, int width, int height, int samples);
  Renderbuffer() = default;
  GLuint id() const { return handle_.id(); }

 private:
  Handle<RenderbufferTraits> handle_;
};

/// A framebuffer object with a colour and a depth renderbuffer.
class Framebuffer {
 public:
  /// RGBA8 colour and 24-bit depth, `samples` per pixel (0: single-sampled). Raises Error if the
  /// result is not complete. Leaves the framebuffer bindings as they were.
  Framebuffer(int width, int height, int samples);
  Framebuffer() = default;
  GLuint id() const { return handle_.id(); }
  int width() const { return width_; }
  int height() const { return height_; }
  int samples() const { return samples_; }
  explicit operator bool() const { return bool(handle_); }

 private:
  Renderbuffer color_, depth_;
  Handle<FramebufferTraits> handle_;
  int width_ = 0, height_ = 0, samples_ = 0;
};

/// The framebuffer bound for drawing / reading right now.
GLuint bound_draw_framebuffer();
GLuint bound_read_framebuffer();

}  // namespace autocage::render::gl
