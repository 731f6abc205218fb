// HeadlessContext: EGL (surfaceless Mesa platform, else the default display)
// with an OpenGL 3.3 core context drawing into FBOs this context owns.
#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <algorithm>
#include <cstring>
#include <mutex>

#include "asekit/render/context.h"

namespace asekit::render {

namespace {

// An EGLDisplay is shared by the whole process: eglTerminate on it would
// destroy every other context, so it is initialised once and counted. The
// last user does not terminate it either: that would unload the driver, and
// creating the next context would pay its (LLVM) start-up again.
std::mutex g_display_mutex;
EGLDisplay g_display = EGL_NO_DISPLAY;
int g_display_users = 0;

bool has_ext(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

EGLDisplay acquire_display(std::string* error) {
  std::lock_guard lock(g_display_mutex);
  if (g_display != EGL_NO_DISPLAY) {
    ++g_display_users;
    return g_display;
  }
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  EGLDisplay d = EGL_NO_DISPLAY;
  // Surfaceless first: it needs no X server, no /dev/dri, no pbuffer support.
  if (has_ext(client, "EGL_MESA_platform_surfaceless") && has_ext(client, "EGL_EXT_platform_base")) {
    d = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (d != EGL_NO_DISPLAY && !eglInitialize(d, &major, &minor)) d = EGL_NO_DISPLAY;
  }
  if (d == EGL_NO_DISPLAY) {
    d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    EGLint major = 0, minor = 0;
    if (d != EGL_NO_DISPLAY && !eglInitialize(d, &major, &minor)) d = EGL_NO_DISPLAY;
  }
  if (d == EGL_NO_DISPLAY) {
    if (error) *error = "no EGL display could be initialised (is Mesa's libegl-mesa0 installed?)";
    return EGL_NO_DISPLAY;
  }
  g_display = d;
  g_display_users = 1;
  return d;
}

void release_display() {
  std::lock_guard lock(g_display_mutex);
  --g_display_users;
}

class HeadlessContext final : public Context {
 public:
  ~HeadlessContext() override {
    if (context_ != EGL_NO_CONTEXT) {
      eglMakeCurrent(display_, surface_, surface_, context_);
      destroy_targets();
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display_, context_);
    }
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
    if (display_ != EGL_NO_DISPLAY) release_display();
  }

  bool init(const HeadlessOptions& o, std::string* error) {
    display_ = acquire_display(error);
    if (display_ == EGL_NO_DISPLAY) return false;
    if (!eglBindAPI(EGL_OPENGL_API)) {
      if (error) *error = "EGL: desktop OpenGL API not available";
      return false;
    }
    const char* dext = eglQueryString(display_, EGL_EXTENSIONS);
    const bool surfaceless = has_ext(dext, "EGL_KHR_surfaceless_context");
    const EGLint cfg_attr[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE,
                               surfaceless ? 0 : EGL_PBUFFER_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8,
                               EGL_BLUE_SIZE, 8, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n = 0;
    if (!eglChooseConfig(display_, cfg_attr, &config, 1, &n) || n < 1) {
      if (!has_ext(dext, "EGL_KHR_no_config_context")) {
        if (error) *error = "EGL: no config for desktop OpenGL";
        return false;
      }
      config = EGL_NO_CONFIG_KHR;
    }
    const EGLint ctx_attr[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, ctx_attr);
    if (context_ == EGL_NO_CONTEXT) {
      if (error) *error = "EGL: cannot create an OpenGL 3.3 core context";
      return false;
    }
    if (!surfaceless) {
      const EGLint pb_attr[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
      surface_ = eglCreatePbufferSurface(display_, config, pb_attr);
      if (surface_ == EGL_NO_SURFACE) {
        if (error) *error = "EGL: cannot create a pbuffer surface";
        return false;
      }
    }
    if (!make_current()) {
      if (error) *error = "EGL: eglMakeCurrent failed";
      return false;
    }
    if (epoxy_gl_version() < 33) {
      if (error) *error = "OpenGL 3.3 is not available";
      return false;
    }
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    samples_ = std::clamp(o.samples, 0, static_cast<int>(max_samples));
    if (samples_ == 1) samples_ = 0;
    return resize(o.width, o.height, error);
  }

  bool resize(int w, int h, std::string* error) {
    if (w < 1 || h < 1 || w > 16384 || h > 16384) {
      if (error) *error = "framebuffer size out of range";
      return false;
    }
    make_current();
    destroy_targets();
    width_ = w;
    height_ = h;
    glGenRenderbuffers(1, &resolve_color_);
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_color_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_SRGB8_ALPHA8, w, h);
    glGenFramebuffers(1, &resolve_fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color_);
    if (samples_ > 0) {
      glGenRenderbuffers(1, &ms_color_);
      glBindRenderbuffer(GL_RENDERBUFFER, ms_color_);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_SRGB8_ALPHA8, w, h);
      glGenFramebuffers(1, &draw_fbo_);
      glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, ms_color_);
    } else {
      draw_fbo_ = resolve_fbo_;
    }
    glGenRenderbuffers(1, &depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_);
    if (samples_ > 0) {
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_DEPTH24_STENCIL8, w, h);
    } else {
      glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, w, h);
    }
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth_);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      if (error) *error = "offscreen framebuffer incomplete";
      return false;
    }
    return true;
  }

  bool make_current() override {
    return eglMakeCurrent(display_, surface_, surface_, context_) == EGL_TRUE;
  }
  int width() const override { return width_; }
  int height() const override { return height_; }
  std::uint32_t framebuffer() const override { return draw_fbo_; }
  bool srgb_framebuffer() const override { return true; }

  void swap() override {
    if (draw_fbo_ != resolve_fbo_) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo_);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
      glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }
    glFinish();
  }

  image::Image read_pixels() override {
    swap();
    image::Image img = image::make_image(width_, height_);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    image::flip_rows(img);
    return img;
  }

 private:
  void destroy_targets() {
    if (draw_fbo_ && draw_fbo_ != resolve_fbo_) glDeleteFramebuffers(1, &draw_fbo_);
    if (resolve_fbo_) glDeleteFramebuffers(1, &resolve_fbo_);
    GLuint rbs[] = {ms_color_, resolve_color_, depth_};
    for (GLuint rb : rbs) {
      if (rb) glDeleteRenderbuffers(1, &rb);
    }
    draw_fbo_ = resolve_fbo_ = ms_color_ = resolve_color_ = depth_ = 0;
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  EGLSurface surface_ = EGL_NO_SURFACE;
  int width_ = 0, height_ = 0, samples_ = 0;
  GLuint draw_fbo_ = 0, resolve_fbo_ = 0, ms_color_ = 0, resolve_color_ = 0, depth_ = 0;
};

}  // namespace

std::unique_ptr<Context> create_headless_context(const HeadlessOptions& options, std::string* error) {
  auto ctx = std::make_unique<HeadlessContext>();
  if (!ctx->init(options, error)) return nullptr;
  return ctx;
}

bool resize_headless_context(Context& ctx, int width, int height) {
  auto* h = dynamic_cast<HeadlessContext*>(&ctx);
  return h && h->resize(width, height, nullptr);
}

std::string gl_renderer_name() {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "";
}

}  // namespace asekit::render
