// An OSMesa context for rendering without a display (the CLI and the tests): a core 3.3 context
// drawing into a client-memory RGBA buffer, with glad loaded through OSMesaGetProcAddress.
#include <glad/gl.h>

#include <GL/osmesa.h>

#include "core/errors.h"
#include "render/renderer.h"

namespace autocage::render {

HeadlessContext::HeadlessContext(int width, int height) : width_(width), height_(height) {
  if (width <= 0 || height <= 0) {
    throw Error("headless context: bad size " + std::to_string(width) + "x" +
                std::to_string(height));
  }
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         8,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  OSMesaContext context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!context) throw Error("OSMesa cannot create an OpenGL 3.3 core context");
  context_ = context;
  buffer_.resize(static_cast<size_t>(width) * height * 4);
  if (!OSMesaMakeCurrent(context, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(context);
    context_ = nullptr;
    throw Error("OSMesa cannot make its context current at " + std::to_string(width) + "x" +
                std::to_string(height));
  }
  const int version = gladLoadGL(reinterpret_cast<GLADloadfunc>(OSMesaGetProcAddress));
  if (GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version) < 33) {
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(context);
    context_ = nullptr;
    throw Error("OSMesa gives OpenGL " + std::to_string(GLAD_VERSION_MAJOR(version)) + "." +
                std::to_string(GLAD_VERSION_MINOR(version)) + ", 3.3 core is needed");
  }
}

HeadlessContext::~HeadlessContext() {
  if (!context_) return;
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

}  // namespace autocage::render
