// GLX stand-ins that let Debian's X-only VTK 9.1 run on an OSMesa context.
//
// VTK loads OpenGL through GLEW's GLX path: glewInit() asks glXGetProcAddressARB for every
// entry point, and glxewInit() calls glXGetCurrentDisplay, glXQueryVersion and
// glXGetClientString. This file defines those names so that, exported from the executable
// (CMake ENABLE_EXPORTS), they take precedence over libGLX's: lookups go to
// OSMesaGetProcAddress and the GLX queries get harmless answers. There is no X display;
// the "display" handed back is a dummy address that nothing dereferences (GLEW only tests it
// against null and passes it back to our own stand-ins).
//
// Linked as the OBJECT library drumseg_render_gl into every executable that renders.

#include <GL/osmesa.h>

#include <cstring>

namespace {

using Proc = void (*)();

// Opaque stand-in for an X Display: only its address is used.
char dummyDisplay[64];

}  // namespace

extern "C" {

// The X types are opaque here; we never include Xlib.
struct _XDisplay;
using Display = _XDisplay;

__attribute__((visibility("default"))) Display* glXGetCurrentDisplay() {
  return reinterpret_cast<Display*>(dummyDisplay);
}

__attribute__((visibility("default"))) int glXQueryVersion(Display*, int* major, int* minor) {
  // GLX 1.4: the newest core GLX GLEW knows; it unlocks no extension we then need.
  if (major) *major = 1;
  if (minor) *minor = 4;
  return 1;
}

__attribute__((visibility("default"))) const char* glXGetClientString(Display*, int) {
  // No GLX extensions, no vendor: GLEW then marks every GLX extension unavailable.
  return "";
}

__attribute__((visibility("default"))) const char* glXQueryExtensionsString(Display*, int) {
  return "";
}

__attribute__((visibility("default"))) Proc glXGetProcAddressARB(const unsigned char* name);

__attribute__((visibility("default"))) Proc glXGetProcAddress(const unsigned char* name) {
  return glXGetProcAddressARB(name);
}

Proc glXGetProcAddressARB(const unsigned char* name) {
  const char* n = reinterpret_cast<const char*>(name);
  if (n == nullptr) return nullptr;
  // GLEW's GLX 1.2+ initialisation looks these up through the same function; answer with
  // the stand-ins above so that its "is GLX 1.2 there" check passes.
  if (std::strcmp(n, "glXGetCurrentDisplay") == 0)
    return reinterpret_cast<Proc>(&glXGetCurrentDisplay);
  if (std::strcmp(n, "glXQueryVersion") == 0) return reinterpret_cast<Proc>(&glXQueryVersion);
  if (std::strcmp(n, "glXGetClientString") == 0)
    return reinterpret_cast<Proc>(&glXGetClientString);
  if (std::strcmp(n, "glXQueryExtensionsString") == 0)
    return reinterpret_cast<Proc>(&glXQueryExtensionsString);
  if (std::strcmp(n, "glXGetProcAddress") == 0 || std::strcmp(n, "glXGetProcAddressARB") == 0)
    return reinterpret_cast<Proc>(&glXGetProcAddressARB);
  if (std::strncmp(n, "glX", 3) == 0) return nullptr;  // no other GLX on OSMesa
  return reinterpret_cast<Proc>(OSMesaGetProcAddress(n));
}

}  // extern "C"
