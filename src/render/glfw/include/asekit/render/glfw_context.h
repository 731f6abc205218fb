// asekit/render/glfw_context.h — the window implementation of Context
// (asekit/render/context.h): a GLFW window with an OpenGL 3.3 core context.
//
// framebuffer() is 0 (the window's default framebuffer), swap() presents it,
// read_pixels() reads the back buffer as it stands (call it after drawing and
// before swap() to capture the frame that is about to be shown).
// Sizes: width()/height() are the framebuffer's pixels, which differ from the
// window's screen coordinates on high-DPI displays.
// Ownership: the context owns its window; GLFW is initialised by the first
// window and terminated with the last one.
// Thread safety: GLFW requires window creation, event polling and destruction
// on the main thread; the GL context belongs to the thread that made it current.
#pragma once

#include <memory>
#include <string>

#include "asekit/render/context.h"

struct GLFWwindow;

namespace asekit::render {

struct WindowOptions {
  int width = 1280, height = 720;  // window size in screen coordinates
  std::string title = "asekit";
  int samples = 4;                 // MSAA of the default framebuffer (0 = off)
  bool vsync = true;
};

class WindowContext : public Context {
 public:
  virtual GLFWwindow* window() const = 0;
};

// Null with *error (GLFW's own description) when there is no display, or no
// OpenGL 3.3 core context can be created on it. Current on return.
std::unique_ptr<WindowContext> create_window_context(const WindowOptions& options, std::string* error);

}  // namespace asekit::render
