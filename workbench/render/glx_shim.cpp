// The five GLX entry points GLEW asks for, answered without an X server (see
// docs/rendering.md "The off-screen path"). Debian's VTK 9.1 calls glewInit(),
// whose GLX build loads GL functions through glXGetProcAddressARB and then insists on a
// current GLX display. These definitions, exported from the program (-rdynamic) and so
// found before libGLX's, send the look-ups to OSMesa and give harmless answers to the
// display, version and extension queries. They are process-wide: a process using them
// must not also open VTK's X render window.
#include <GL/osmesa.h>

#include <string_view>

#include "workbench/render/offscreen.h"

namespace {
// a stand-in for a Display*: GLEW only compares it with null.
int fake_display = 0;
const char kEmpty[] = "";
}  // namespace

extern "C" {

__attribute__((visibility("default"))) void* glXGetCurrentDisplay() { return &fake_display; }

__attribute__((visibility("default"))) int glXQueryVersion(void*, int* major, int* minor) {
  if (major) *major = 1;
  if (minor) *minor = 4;
  return 1;
}

__attribute__((visibility("default"))) const char* glXGetClientString(void*, int) { return kEmpty; }

__attribute__((visibility("default"))) const char* glXQueryExtensionsString(void*, int) { return kEmpty; }

// GLEW loads even the glX* functions through this look-up: those come from here (others
// of the GLX family are absent), every gl* function from OSMesa.
__attribute__((visibility("default"))) void (*glXGetProcAddressARB(const unsigned char* name))() {
  const std::string_view n(reinterpret_cast<const char*>(name));
  using Fn = void (*)();
  if (n.starts_with("glX")) {
    if (n == "glXGetCurrentDisplay") return reinterpret_cast<Fn>(&glXGetCurrentDisplay);
    if (n == "glXQueryVersion") return reinterpret_cast<Fn>(&glXQueryVersion);
    if (n == "glXGetClientString") return reinterpret_cast<Fn>(&glXGetClientString);
    if (n == "glXQueryExtensionsString") return reinterpret_cast<Fn>(&glXQueryExtensionsString);
    return nullptr;
  }
  return reinterpret_cast<Fn>(OSMesaGetProcAddress(reinterpret_cast<const char*>(name)));
}

__attribute__((visibility("default"))) void (*glXGetProcAddress(const unsigned char* name))() {
  return glXGetProcAddressARB(name);
}

}  // extern "C"

namespace beams::render {
int GlxShimAnchor() { return fake_display; }
}  // namespace beams::render
