// A copy of the window's pixels (the default framebuffer's colour) kept on the GPU, so that a
// frame in which nothing changed can be put back instead of drawn again.
#pragma once

#include <memory>

namespace autocage::render {

namespace gl {
class Framebuffer;
}

class WindowCopy {
 public:
  WindowCopy();
  ~WindowCopy();
  WindowCopy(WindowCopy&&) noexcept;
  WindowCopy& operator=(WindowCopy&&) noexcept;

  /// Copies the window's current pixels (width x height, from its lower left corner).
  void save(int width, int height);
  /// Puts the saved pixels back into the window; false (and nothing drawn) unless a copy of that
  /// size was saved.
  bool restore(int width, int height) const;
  /// Forgets the copy (and frees it: call while the context lives).
  void clear();

 private:
  std::unique_ptr<gl::Framebuffer> pixels_;
};

/// Loads the OpenGL 3.3 core functions of the current context through `get_proc_address` (the
/// window system's, e.g. glfwGetProcAddress); false if they are missing.
bool load_gl(void (*(*get_proc_address)(const char* name))());

}  // namespace autocage::render
