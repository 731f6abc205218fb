// WindowContext: a GLFW window drawing into its default framebuffer.
#include <epoxy/gl.h>
// GLFW must not pull in a GL header of its own: epoxy provides the GL names.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstring>
#include <vector>

#include "asekit/render/glfw_context.h"

namespace asekit::render {

namespace {

// glfwInit / glfwTerminate are process-wide: count the windows so that
// closing one viewer window does not pull GLFW from under another.
int g_glfw_users = 0;
std::string g_glfw_error;

void on_glfw_error(int code, const char* description) {
  g_glfw_error = std::string(description ? description : "unknown GLFW error") + " (GLFW error " +
                 std::to_string(code) + ")";
}

class GlfwWindowContext final : public WindowContext {
 public:
  ~GlfwWindowContext() override {
    if (window_) glfwDestroyWindow(window_);
    if (initialised_ && --g_glfw_users == 0) glfwTerminate();
  }

  bool init(const WindowOptions& o, std::string* error) {
    glfwSetErrorCallback(on_glfw_error);
    g_glfw_error.clear();
    if (g_glfw_users == 0 && !glfwInit()) {
      if (error) *error = g_glfw_error.empty() ? std::string("glfwInit failed") : g_glfw_error;
      return false;
    }
    ++g_glfw_users;
    initialised_ = true;
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_SAMPLES, o.samples > 1 ? o.samples : 0);
    glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_TRUE);
    glfwWindowHint(GLFW_DEPTH_BITS, 24);
    window_ = glfwCreateWindow(o.width, o.height, o.title.c_str(), nullptr, nullptr);
    if (!window_) {
      if (error) *error = g_glfw_error.empty() ? std::string("cannot create an OpenGL 3.3 core window") : g_glfw_error;
      return false;
    }
    glfwMakeContextCurrent(window_);
    if (epoxy_gl_version() < 33) {
      if (error) *error = "OpenGL 3.3 is not available";
      return false;
    }
    glfwSwapInterval(o.vsync ? 1 : 0);
    // Whether GL_FRAMEBUFFER_SRGB encodes on this window: drivers may ignore
    // the hint, and the renderer must then encode in its shaders.
    GLint encoding = GL_LINEAR;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_BACK_LEFT, GL_FRAMEBUFFER_ATTACHMENT_COLOR_ENCODING,
                                          &encoding);
    if (glGetError() != GL_NO_ERROR) encoding = GL_LINEAR;
    srgb_ = encoding == GL_SRGB;
    return true;
  }

  GLFWwindow* window() const override { return window_; }
  bool make_current() override {
    glfwMakeContextCurrent(window_);
    return glfwGetCurrentContext() == window_;
  }
  int width() const override {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return w;
  }
  int height() const override {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return h;
  }
  std::uint32_t framebuffer() const override { return 0; }
  bool srgb_framebuffer() const override { return srgb_; }
  void swap() override { glfwSwapBuffers(window_); }

  image::Image read_pixels() override {
    const int w = width(), h = height();
    if (w <= 0 || h <= 0) return {};
    image::Image img = image::make_image(w, h);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
    image::flip_rows(img);
    // The window has no meaningful alpha (compositors may leave anything there).
    for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
    return img;
  }

 private:
  GLFWwindow* window_ = nullptr;
  bool initialised_ = false;
  bool srgb_ = false;
};

}  // namespace

std::unique_ptr<WindowContext> create_window_context(const WindowOptions& options, std::string* error) {
  auto ctx = std::make_unique<GlfwWindowContext>();
  if (!ctx->init(options, error)) return nullptr;
  return ctx;
}

}  // namespace asekit::render
