// An OSMesa context for rendering without a display (the CLI and the tests): a core 3.3 context
// drawing into a client-memory RGBA buffer, with glad loaded through OSMesaGetProcAddress.
//
// libOSMesa is opened with dlopen on the first context, not linked: it pulls in LLVM, whose
// loading and static constructors would slow every start of every program that links it, and
// most runs of the CLI (generate, check, deform) never draw.
// clang-format off
#include <glad/gl.h>  // first: it refuses to follow another GL header
#include <GL/osmesa.h>
// clang-format on
#include <dlfcn.h>

#include <string>

#include "core/errors.h"
#include "render/renderer.h"

namespace autocage::render {
namespace {

// The five OSMesa entry points the context uses, from the library opened at run time.
struct OsMesa {
  decltype(&::OSMesaCreateContextAttribs) create_context_attribs = nullptr;
  decltype(&::OSMesaMakeCurrent) make_current = nullptr;
  decltype(&::OSMesaDestroyContext) destroy_context = nullptr;
  decltype(&::OSMesaGetProcAddress) get_proc_address = nullptr;
  std::string error;  // why it could not be loaded; empty when it was
};

template <class F>
bool find_symbol(void* library, const char* name, F& out) {
  out = reinterpret_cast<F>(dlsym(library, name));
  return out != nullptr;
}

OsMesa load_osmesa() {
  OsMesa api;
  void* library = nullptr;
  std::string tried;
  for (const char* name : {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"}) {
    library = dlopen(name, RTLD_NOW | RTLD_LOCAL);
    if (library) break;
    if (!tried.empty()) tried += "; ";
    const char* why = dlerror();
    tried += why ? why : name;
  }
  if (!library) {
    api.error = "OSMesa cannot be loaded (" + tried + ")";
    return api;
  }
  // The library stays open for the life of the process: contexts may be made at any time.
  if (!find_symbol(library, "OSMesaCreateContextAttribs", api.create_context_attribs) ||
      !find_symbol(library, "OSMesaMakeCurrent", api.make_current) ||
      !find_symbol(library, "OSMesaDestroyContext", api.destroy_context) ||
      !find_symbol(library, "OSMesaGetProcAddress", api.get_proc_address)) {
    api.error = "OSMesa lacks an entry point of the 3.3 core recipe";
  }
  return api;
}

const OsMesa& osmesa() {
  static const OsMesa api = load_osmesa();  // thread-safe, once
  return api;
}

}  // namespace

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
  const OsMesa& api = osmesa();
  if (!api.error.empty()) throw Error(api.error);
  OSMesaContext context = api.create_context_attribs(attribs, nullptr);
  if (!context) throw Error("OSMesa cannot create an OpenGL 3.3 core context");
  context_ = context;
  buffer_.resize(static_cast<size_t>(width) * height * 4);
  if (!api.make_current(context, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
    api.destroy_context(context);
    context_ = nullptr;
    throw Error("OSMesa cannot make its context current at " + std::to_string(width) + "x" +
                std::to_string(height));
  }
  const int version = gladLoadGL(reinterpret_cast<GLADloadfunc>(api.get_proc_address));
  if (GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version) < 33) {
    api.make_current(nullptr, nullptr, 0, 0, 0);
    api.destroy_context(context);
    context_ = nullptr;
    throw Error("OSMesa gives OpenGL " + std::to_string(GLAD_VERSION_MAJOR(version)) + "." +
                std::to_string(GLAD_VERSION_MINOR(version)) + ", 3.3 core is needed");
  }
}

HeadlessContext::~HeadlessContext() {
  if (!context_) return;
  osmesa().make_current(nullptr, nullptr, 0, 0, 0);
  osmesa().destroy_context(static_cast<OSMesaContext>(context_));
}

}  // namespace autocage::render
