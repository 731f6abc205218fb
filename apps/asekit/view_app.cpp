// The viewer's frame loop, model loading, cameras and screenshots.
#include "view_app.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <fmt/format.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>

#include "asekit/image/image.h"
#include "cli_common.h"

namespace asekit::view {


namespace {

Viewer* viewer_of(GLFWwindow* w) { return static_cast<Viewer*>(glfwGetWindowUserPointer(w)); }

// Installed before ImGui's backend, which chains to them: ImGui sees every
// event first in its own callbacks and then calls these.
void key_cb(GLFWwindow* w, int key, int /*scancode*/, int action, int mods) {
  if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureKeyboard) return;
  // Held keys (fly movement) are polled each frame; events are presses.
  if (action == GLFW_PRESS || action == GLFW_REPEAT) viewer_of(w)->on_key({key, mods});
}
void mouse_cb(GLFWwindow* w, int button, int action, int mods) { viewer_of(w)->on_mouse_button(button, action, mods); }
void cursor_cb(GLFWwindow* w, double x, double y) { viewer_of(w)->on_cursor(x, y); }
void scroll_cb(GLFWwindow* w, double /*dx*/, double dy) {
  if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse) return;
  viewer_of(w)->on_scroll(dy);
}
void drop_cb(GLFWwindow* w, int count, const char** paths) {
  // Several files: the last one wins, as there is one model at a time.
  if (count > 0 && paths[count - 1]) viewer_of(w)->on_drop(paths[count - 1]);
}

}  // namespace

Viewer::~Viewer() { shutdown(); }

bool Viewer::init_window(std::string* error) {
  render::WindowOptions wo;
  wo.width = opt_.width;
  wo.height = opt_.height;
  wo.title = "asekit view";
  // Automated runs should not wait for a vertical blank that Xvfb never sends.
  wo.vsync = opt_.exit_after_frames == 0;
  ctx_ = render::create_window_context(wo, error);
  if (!ctx_) return false;
  GLFWwindow* w = ctx_->window();
  glfwSetWindowUserPointer(w, this);
  glfwSetKeyCallback(w, key_cb);
  glfwSetMouseButtonCallback(w, mouse_cb);
  glfwSetCursorPosCallback(w, cursor_cb);
  glfwSetScrollCallback(w, scroll_cb);
  glfwSetDropCallback(w, drop_cb);
  renderer_ = render::Renderer::create(error);
  if (!renderer_) return false;
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  // No imgui.ini next to whatever file the user opened.
  io.IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 4.f;
  if (!ImGui_ImplGlfw_InitForOpenGL(w, true) || !ImGui_ImplOpenGL3_Init("#version 330 core")) {
    if (error) *error = "cannot initialise Dear ImGui's GLFW / OpenGL 3 backends";
    return false;
  }
  imgui_ready_ = true;
  return true;
}

void Viewer::shutdown() {
  if (ctx_) ctx_->make_current();
  free_thumbnails();
  character_.reset();
  model_.reset();
  renderer_.reset();
  if (imgui_ready_) {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    imgui_ready_ = false;
  }
  ctx_.reset();
}

void Viewer::status(std::string message) {
  std::printf("asekit view: %s\n", message.c_str());
  std::fflush(stdout);
  status_ = std::move(message);
  fonts_dirty_ = true;
  status_until_s_ = now_s_ + 4.0;
}

void Viewer::open(const std::string& path) {
  ctx_->make_current();
  free_thumbnails();
  // Keep what the user looked at across a reload of the same file.
  const bool same = path == path_ && model_ != nullptr;
  std::string selected_name;
  double time_s = 0.0;
  bool playing = opt_.frame ? false : true;
  std::size_t clip_index = 0;
  if (same) {
    if (overlays_.selected != kNone) selected_name = model_->scene->nodes[static_cast<std::size_t>(overlays_.selected)].name;
    time_s = model_->instance->clock().time_s();
    playing = model_->instance->clock().playing();
    clip_index = model_->clip_index;
  }
  model_.reset();
  overlays_.selected = kNone;
  path_ = path;
  diags_ = Diagnostics(path);
  load_failed_ = false;
  file_watch_.take(path);
  if (!path.empty()) browser_dir_ = std::filesystem::absolute(path).parent_path();
  if (path.empty()) return;

  cli::InputOptions in;
  in.path = path;
  in.axes = "gl";  // the renderer's cameras and grid assume right-handed Y up
  in.texture_dirs = opt_.texture_dirs;
  in.encoding = opt_.encoding;
  character_.reset();
  in.up = opt_.up;
  if (!same) show_browser_ = false;  // the dialog would cover the model it opened
  try {
    // A model or a character file, as every command reads them (cli::load_input).
    auto cache = std::make_shared<character::ModelCache>();
    in.cache = cache.get();
    cli::LoadedInput m = cli::load_input(in);
    diags_.append(m.diags);
    if (!m.ok) {
      load_failed_ = true;
      status("cannot load " + printable(path) + " (see Diagnostics)");
      return;
    }
    auto l = std::make_unique<Loaded>();
    l->scene = m.scene;
    if (m.character) character_ = std::make_unique<CharacterTool>(m.character, cli::character_options(in), cache);
    const Scene& sc = *l->scene;
    if (!same && !opt_.clip.empty()) {
      for (std::size_t i = 0; i < sc.animation.clips.size(); ++i) {
        if (sc.animation.clips[i].name == opt_.clip) clip_index = i;
      }
    }
    if (clip_index >= sc.animation.clips.size()) clip_index = 0;
    // The import has already warned about unresolved maps.
    l->gpu = render::SceneGpu::create(sc, diags_, false);
    l->dynamic = render::InstanceGpu::create(*l->gpu);
    for (std::size_t i = 0; i < sc.nodes.size(); ++i) {
      if (sc.nodes[i].camera != kNone) l->cameras.push_back(static_cast<std::int32_t>(i));
    }
    for (const Mesh& mesh : sc.meshes) l->triangles += mesh.indices.size() / 3;
    model_ = std::move(l);
    select_clip(clip_index);
    auto& clock = model_->instance->clock();
    if (same) {
      clock.seek(time_s);
    } else if (opt_.frame) {
      clock.seek(*opt_.frame / (sc.time.frames_per_second > 0 ? sc.time.frames_per_second : 30.0));
    }
    if (playing) clock.play(); else clock.pause();
    model_->instance->update_pose();
    if (character_) start_character(same, time_s, playing);
    if (!same && !opt_.select.empty()) selected_name = opt_.select;
    if (!selected_name.empty()) overlays_.selected = sc.find_node(selected_name);
    if (!same) {
      camera_mode_ = CameraMode::kOrbit;
      file_camera_ = kNone;
      frame_model();
    }
    title_.clear();
    update_title();
    remember_recent(path);
    status(fmt::format("{} {}: {} nodes, {} meshes, {} triangles", same ? "reloaded" : "opened", printable(path),
                       sc.nodes.size(), sc.meshes.size(), model_->triangles));
  } catch (const std::exception& e) {
    // Never a crash: whatever escaped the loaders is one more diagnostic.
    model_.reset();
    load_failed_ = true;
    report(Severity::kError, path, "view.load", std::string("internal error while loading: ") + e.what());
  }
}

void Viewer::reload() {
  if (!path_.empty()) open(path_);
}

void Viewer::poll_file_change() {
  if (path_.empty() || now_s_ < next_poll_s_) return;
  next_poll_s_ = now_s_ + 0.5;
  if (character_) {
    // The character file: its edit history decides (view_character.h).
    note(character_->poll_file());
    return;
  }
  if (file_watch_.settled_change(path_)) reload();
}

void Viewer::select_clip(std::size_t index) {
  if (!model_) return;
  const Scene& sc = *model_->scene;
  if (index >= sc.animation.clips.size()) index = 0;
  model_->clip_index = index;
  model_->model = anim::Model::create(model_->scene, index);
  model_->instance = std::make_unique<anim::Instance>(model_->model, play_mode_);
  model_->instance->clock().set_speed(speed_);
  model_->bounds = render::animated_bounds(sc, model_->model->clip());
}

// Framed once this frame's panels are laid out (view_inspect.cpp), into the
// part of the window they leave free.
void Viewer::frame_model() { request_frame(kNone); }

void Viewer::cycle_camera() {
  // Orbit → each file camera → orbit. Fly mode counts as the orbit slot.
  if (!model_ || model_->cameras.empty()) {
    camera_mode_ = CameraMode::kOrbit;
    status("the file has no cameras");
    return;
  }
  const auto& cams = model_->cameras;
  if (camera_mode_ != CameraMode::kFile) {
    camera_mode_ = CameraMode::kFile;
    file_camera_ = cams.front();
  } else {
    auto it = std::find(cams.begin(), cams.end(), file_camera_);
    if (it == cams.end() || ++it == cams.end()) {
      camera_mode_ = CameraMode::kOrbit;
      file_camera_ = kNone;
    } else {
      file_camera_ = *it;
    }
  }
  status(camera_mode_ == CameraMode::kFile
             ? "camera: " + printable(model_->scene->nodes[static_cast<std::size_t>(file_camera_)].name)
             : std::string("camera: orbit"));
}

render::ViewCamera Viewer::current_camera(float aspect) const {
  Bounds b;
  if (model_) b = model_->bounds;
  if (camera_mode_ == CameraMode::kFile && model_ && file_camera_ != kNone) {
    const auto& inst = *model_->instance;
    const double t = inst.clock().time_s();
    return render::file_camera_view(*model_->scene, file_camera_, inst.worlds(),
                                    render::camera_fov_x(*model_->scene, model_->model->clip(), file_camera_, t),
                                    aspect, b);
  }
  return orbit_.view_camera(b);
}

void Viewer::advance(double dt_s) {
  if (character_) {
    character_->update(dt_s * speed_);
    return;
  }
  if (model_) model_->instance->frame_move(dt_s);
}

void Viewer::draw_frame() {
  ctx_->make_current();
  update_fonts();
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  draw_ui();
  ImGui::Render();
  apply_frame_request();

  const int w = ctx_->width(), h = ctx_->height();
  if (w > 0 && h > 0) {
    render::FrameSettings fs;
    fs.camera = current_camera(static_cast<float>(w) / static_cast<float>(h));
    fs.overlays = overlays_;
    fs.shaded = shaded_;
    inspect_overlay_lines(fs);
    if (show_weights_) fs.weight_joint = overlays_.selected;  // kNone when nothing is selected
    if (const auto crowd = crowd_draws(); !crowd.empty()) {
      fs.scene_box = crowd_->box;
      fs.instancing = render::InstanceDrawing::kInstanced;
      renderer_->render(*ctx_, fs, crowd);
    } else if (model_) {
      fs.scene_box = model_->bounds;
      render::DrawInstance di;
      di.model = model_->gpu.get();
      di.worlds = model_->instance->worlds();
      di.time_s = model_->instance->clock().time_s();
      di.dynamic = model_->dynamic.get();
      std::vector<render::DrawInstance> draws;
      if (character_) {
        // The character's pose, its attachments on their bones, its hit volumes.
        di.worlds = character_->worlds();
        draws.push_back(di);
        character_->add_draws(draws);
        character_->add_lines(fs.lines);
      } else {
        draws.push_back(di);
      }
      renderer_->render(*ctx_, fs, draws);
    } else {
      renderer_->render(*ctx_, fs, {});
    }
    stats_ = renderer_->stats();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  }
}

bool Viewer::save_screenshot(const std::string& path) {
  ctx_->make_current();
  const image::Image img = ctx_->read_pixels();
  std::string err;
  if (img.empty() || !image::write_png_file(path, img, &err)) {
    report(Severity::kError, path, "cli.write", "cannot write the screenshot: " + (img.empty() ? std::string("empty window") : err));
    return false;
  }
  status(fmt::format("screenshot {} ({}x{})", printable(path), img.width, img.height));
  return true;
}

void Viewer::report(Severity severity, const std::string& path, const char* code, const std::string& message) {
  Diagnostic d;
  d.severity = severity;
  d.code = code;
  d.file = path;
  d.message = message;
  note({path.empty() ? message : printable(path) + ": " + message, std::move(d)});
}

void Viewer::note(const StatusNote& n) {
  if (n.empty()) return;
  if (!n.problem) return status(n.text);
  const Diagnostic& d = *n.problem;
  if (d.file.empty()) {
    std::fprintf(stderr, "asekit: %s: %s\n", std::string(to_string(d.severity)).c_str(), d.message.c_str());
  } else {
    std::fprintf(stderr, "%s\n", cli::diagnostic_line(d).c_str());
  }
  Diagnostics one(d.file);
  one.report(d.severity, d.code, {d.line, d.column}, d.message);
  diags_.append(one);
  status_ = n.text;
  fonts_dirty_ = true;
  status_until_s_ = now_s_ + 4.0;
}

std::string Viewer::next_screenshot_name() const {
  const std::string stem = path_.empty() ? std::string("asekit") : std::filesystem::path(path_).stem().string();
  for (int i = 1; i < 10000; ++i) {
    std::string name = fmt::format("{}-view-{:03d}.png", stem, i);
    std::error_code ec;
    if (!std::filesystem::exists(name, ec)) return name;
  }
  return stem + "-view.png";
}

void Viewer::write_state_json(const std::string& path) const {
  nlohmann::json j;
  j["file"] = path_;
  j["loaded"] = model_ != nullptr;
  j["errors"] = diags_.error_count();
  j["warnings"] = diags_.warning_count();
  j["overlays"] = {{"grid", overlays_.grid},         {"axes", overlays_.axes},
                   {"wireframe", overlays_.wireframe}, {"skeleton", overlays_.skeleton},
                   {"bounds", overlays_.bounds},       {"normals", overlays_.normals},
                   {"gizmos", overlays_.gizmos}};
  j["shaded"] = shaded_;
  j["camera"] = camera_mode_ == CameraMode::kOrbit ? "orbit" : camera_mode_ == CameraMode::kFly ? "fly" : "file";
  j["selected"] = overlays_.selected;
  j["help"] = show_help_;
  j["frames_drawn"] = frames_drawn_;
  j["window"] = {ctx_ ? ctx_->width() : 0, ctx_ ? ctx_->height() : 0};
  j["draw_calls"] = stats_.draw_calls;
  j["triangles"] = stats_.triangles;
  j["crowd"] = crowd_count_;
  if (model_) {
    const auto& c = model_->instance->clock();
    j["playing"] = c.playing();
    j["time_s"] = c.time_s();
    j["frame"] = c.time_s() * model_->scene->time.frames_per_second;
    j["speed"] = c.speed();
    j["mode"] = c.mode() == anim::PlayMode::kLoop ? "loop" : c.mode() == anim::PlayMode::kOnce ? "once" : "ping-pong";
  }
  if (character_) j["character"] = character_->state_json(tool_frame());
  j["title"] = title_;
  inspect_state_json(j);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f << j.dump(2) << '\n';
    if (!f) return;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
}

const Viewer::Thumb* Viewer::thumbnail(const std::string& path) {
  for (const Thumb& t : thumbs_) {
    if (t.path == path) return &t;
  }
  Thumb t;
  t.path = path;
  std::string err;
  image::Image img = image::load_image_file(path, &err);
  if (img.empty()) {
    t.error = err;
  } else {
    // Thumbnails only: a box-filtered copy no larger than 128 pixels keeps
    // many big textures from costing GPU memory twice.
    const int step = std::max(1, std::max(img.width, img.height) / 128);
    image::Image small = image::make_image(std::max(1, img.width / step), std::max(1, img.height / step));
    for (int y = 0; y < small.height; ++y) {
      for (int x = 0; x < small.width; ++x) std::copy_n(img.pixel(x * step, y * step), 4, small.pixel(x, y));
    }
    glGenTextures(1, &t.texture);
    glBindTexture(GL_TEXTURE_2D, t.texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, small.width, small.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 small.rgba.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glBindTexture(GL_TEXTURE_2D, 0);
    t.width = img.width;
    t.height = img.height;
  }
  thumbs_.push_back(std::move(t));
  return &thumbs_.back();
}

void Viewer::free_thumbnails() {
  for (Thumb& t : thumbs_) {
    if (t.texture) glDeleteTextures(1, &t.texture);
  }
  thumbs_.clear();
}

int Viewer::run() {
  std::string err;
  if (!parse_key_script(opt_.script, script_, &err)) {
    cli::usage_error("--script: " + err);
    return cli::kExitUsage;
  }
  if (!init_window(&err)) {
    std::fprintf(stderr,
                 "asekit: error: cannot open a window: %s\n"
                 "  (no display? `asekit render FILE -o OUT.png` renders without one)\n",
                 err.c_str());
    return cli::kExitLoadFailed;
  }
  std::error_code ec;
  browser_dir_ = std::filesystem::current_path(ec);
  bool missing = false;
  if (!opt_.path.empty()) {
    missing = !std::filesystem::exists(opt_.path, ec);
    open(opt_.path);
  } else {
    frame_model();
  }
  GLFWwindow* w = ctx_->window();
  double last = glfwGetTime();
  double fps_acc = 0.0;
  int fps_frames = 0;
  const bool automated = opt_.exit_after_frames > 0;
  while (!glfwWindowShouldClose(w)) {
    glfwPollEvents();
    const double now = glfwGetTime();
    // A stall (window drag, breakpoint) must not make the animation jump.
    const double real_dt = std::clamp(now - last, 0.0, 0.1);
    last = now;
    // Automated runs advance by a fixed step so their screenshots repeat.
    const double dt = automated ? 1.0 / 60.0 : real_dt;
    now_s_ = now;
    if (!pending_open_.empty()) {
      const std::string p = std::move(pending_open_);
      pending_open_.clear();
      request_open(p);
    }
    if (script_pos_ < script_.size()) on_key(script_[script_pos_++]);
    poll_file_change();
    // Interactive runs with --state-json keep it current (tests driving the window read it).
    if (!automated && !opt_.state_json.empty() && now_s_ >= next_state_s_) {
      next_state_s_ = now_s_ + 0.25;
      write_state_json(opt_.state_json);
    }
    fly_move(dt);
    turntable(dt);
    advance(dt);
    draw_frame();
    ++frames_drawn_;
    frame_ms_ = frame_ms_ == 0.0 ? real_dt * 1000.0 : frame_ms_ * 0.9 + real_dt * 100.0;
    fps_acc += real_dt;
    if (++fps_frames >= 30 || fps_acc >= 0.5 || (fps_ == 0.0 && fps_frames >= 2)) {
      fps_ = fps_acc > 0 ? fps_frames / fps_acc : 0.0;
      fps_acc = 0.0;
      fps_frames = 0;
    }
    if (want_screenshot_) {
      want_screenshot_ = false;
      save_screenshot(next_screenshot_name());
    }
    if (automated && frames_drawn_ >= static_cast<std::uint64_t>(opt_.exit_after_frames) &&
        script_pos_ >= script_.size()) {
      if (!opt_.screenshot.empty() && !save_screenshot(opt_.screenshot)) exit_code_ = cli::kExitLoadFailed;
      break;
    }
    if (glfwWindowShouldClose(w) && !automated && !confirm_close()) glfwSetWindowShouldClose(w, GLFW_FALSE);
    ctx_->swap();
  }
  if (!opt_.state_json.empty()) write_state_json(opt_.state_json);
  // Automated runs report a FILE that is not there (a typo in a script);
  // content that fails to parse is the viewer doing its job: exit 0.
  if (automated && missing && exit_code_ == 0) exit_code_ = cli::kExitLoadFailed;
  shutdown();
  return exit_code_;
}

int run_viewer(const ViewerOptions& options) {
  Viewer v(options);
  return v.run();
}

}  // namespace asekit::view
