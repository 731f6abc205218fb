// asekit/render/context.h — where the renderer's OpenGL calls go.
//
// A Context owns an OpenGL 3.3 core context and the framebuffer the renderer
// draws into, behind a small interface with two implementations (as Dear
// ImGui's backends split platform from renderer):
//   - HeadlessContext (this module): EGL without any display server
//     (EGL_MESA_platform_surfaceless, else the default display), drawing into
//     an offscreen, multisampled sRGB framebuffer object the context owns.
//     Works on Mesa llvmpipe (CPU) and on GPU drivers.
//   - a window (GLFW, in the viewer): framebuffer() is 0, swap() presents.
// Everything else in asekit/render talks only to this interface.
//
// Pixels: read_pixels() returns the last drawn image as RGBA8, sRGB encoded,
// TOP row first (already flipped from GL's bottom-up order).
// Thread safety: a context and every GL object created while it is current
// belong to the thread that made it current; use them from that thread only.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "asekit/image/image.h"

namespace asekit::render {

class Context {
 public:
  virtual ~Context() = default;
  // Makes the context current on the calling thread; false on failure.
  virtual bool make_current() = 0;
  // Size of framebuffer() in pixels (a window's may differ from its size in
  // screen coordinates on high-DPI displays).
  virtual int width() const = 0;
  virtual int height() const = 0;
  // GL framebuffer object to draw into (0: the window's default framebuffer).
  virtual std::uint32_t framebuffer() const = 0;
  // Whether framebuffer() encodes linear output to sRGB (GL_FRAMEBUFFER_SRGB
  // works on it). When false the renderer encodes in its shaders instead.
  virtual bool srgb_framebuffer() const = 0;
  // Presents the frame (window) or resolves multisampling (headless).
  virtual void swap() = 0;
  // The current image of framebuffer(), RGBA8 sRGB, top row first.
  virtual image::Image read_pixels() = 0;
};

struct HeadlessOptions {
  int width = 256, height = 256;  // framebuffer size in pixels, each 1..16384
  int samples = 4;                // MSAA samples (clamped to what the driver offers; 0 = off)
};

// EGL + FBO, no display needed. Returns null and sets *error (the EGL/GL
// reason) when no OpenGL 3.3 core context can be created. The context is
// current on the calling thread when this returns.
std::unique_ptr<Context> create_headless_context(const HeadlessOptions& options, std::string* error);

// Changes the size of a headless context's framebuffer (reallocates its
// storage; content is lost). False when `ctx` is not headless or on failure.
bool resize_headless_context(Context& ctx, int width, int height);

// "llvmpipe (LLVM 15.0.6, 256 bits)" etc.: GL_RENDERER of the current context.
std::string gl_renderer_name();

}  // namespace asekit::render
