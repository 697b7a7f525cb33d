#include "render/window_copy.h"

#include "render/gl.h"

namespace autocage::render {

namespace {

void blit(GLuint from, GLuint to, int width, int height) {
  glDisable(GL_SCISSOR_TEST);  // it would clip the copy
  glBindFramebuffer(GL_READ_FRAMEBUFFER, from);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, to);
  glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  gl::bind_default_framebuffer();
}

}  // namespace

WindowCopy::WindowCopy() = default;
WindowCopy::~WindowCopy() = default;
WindowCopy::WindowCopy(WindowCopy&&) noexcept = default;
WindowCopy& WindowCopy::operator=(WindowCopy&&) noexcept = default;

void WindowCopy::save(int width, int height) {
  if (!pixels_ || pixels_->width() != width || pixels_->height() != height) {
    pixels_.reset();
    pixels_ = std::make_unique<gl::Framebuffer>(width, height, 0);
  }
  blit(0, pixels_->id(), width, height);
}

bool WindowCopy::restore(int width, int height) const {
  if (!pixels_ || pixels_->width() != width || pixels_->height() != height) return false;
  blit(pixels_->id(), 0, width, height);
  return true;
}

void WindowCopy::clear() { pixels_.reset(); }

bool load_gl(void (*(*get_proc_address)(const char* name))()) {
  return gladLoadGL(get_proc_address) != 0;
}

}  // namespace autocage::render
