// The viewer's keyboard and mouse (docs/viewer.md lists every binding; the
// help overlay, view_panels.cpp, shows the same table).
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "asekit/core/text.h"
#include "view_app.h"

namespace asekit::view {

namespace {

struct NamedKey {
  const char* name;
  int key;
};
constexpr NamedKey kNamedKeys[] = {
    {"space", GLFW_KEY_SPACE},     {"left", GLFW_KEY_LEFT},         {"right", GLFW_KEY_RIGHT},
    {"up", GLFW_KEY_UP},           {"down", GLFW_KEY_DOWN},         {"home", GLFW_KEY_HOME},
    {"end", GLFW_KEY_END},         {"pageup", GLFW_KEY_PAGE_UP},    {"pagedown", GLFW_KEY_PAGE_DOWN},
    {"tab", GLFW_KEY_TAB},         {"escape", GLFW_KEY_ESCAPE},     {"esc", GLFW_KEY_ESCAPE},
    {"f1", GLFW_KEY_F1},           {"f12", GLFW_KEY_F12},           {"minus", GLFW_KEY_MINUS},
    {"lbracket", GLFW_KEY_LEFT_BRACKET}, {"rbracket", GLFW_KEY_RIGHT_BRACKET}, {"period", GLFW_KEY_PERIOD},
    {"wait", 0},
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

}  // namespace

bool parse_key_script(const std::string& script, std::vector<KeyEvent>& out, std::string* error) {
  out.clear();
  if (trim(script).empty()) return true;
  std::size_t pos = 0;
  while (pos <= script.size()) {
    const std::size_t comma = script.find(',', pos);
    std::string tok = to_lower_ascii(trim(script.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos)));
    pos = comma == std::string::npos ? script.size() + 1 : comma + 1;
    KeyEvent e;
    for (;;) {
      if (tok.rfind("shift+", 0) == 0) {
        e.mods |= GLFW_MOD_SHIFT;
        tok.erase(0, 6);
      } else if (tok.rfind("ctrl+", 0) == 0) {
        e.mods |= GLFW_MOD_CONTROL;
        tok.erase(0, 5);
      } else {
        break;
      }
    }
    bool found = false;
    if (tok.size() == 1 && (std::isalnum(static_cast<unsigned char>(tok[0])))) {
      // GLFW's printable key codes are the upper-case ASCII letters and digits.
      e.key = std::toupper(static_cast<unsigned char>(tok[0]));
      found = true;
    }
    for (const NamedKey& k : kNamedKeys) {
      if (!found && tok == k.name) {
        e.key = k.key;
        found = true;
      }
    }
    if (!found) {
      if (error) *error = "unknown key '" + tok + "' (letters, digits, space, left, right, up, down, home, end, "
                          "pageup, pagedown, tab, escape, f1, f12, minus, lbracket, rbracket, period, wait; "
                          "prefixes shift+ ctrl+)";
      return false;
    }
    out.push_back(e);
  }
  return true;
}

void Viewer::on_key(const KeyEvent& e) {
  if (e.key == 0) return;  // "wait" in a script
  if (inspect_key(e)) return;
  const bool shift = (e.mods & GLFW_MOD_SHIFT) != 0;
  const bool ctrl = (e.mods & GLFW_MOD_CONTROL) != 0;
  const bool fly = camera_mode_ == CameraMode::kFly;
  anim::Clock* clock = model_ ? &model_->instance->clock() : nullptr;
  auto repose = [this] {
    if (model_) model_->instance->update_pose();
  };
  // A character's keys first (edits, its own clock); not while flying.
  if (character_ && !fly && character_->on_key(e, tool_frame())) return;
  if (ctrl && shift && e.key == GLFW_KEY_N) {
    new_character();
    return;
  }
  // In fly mode W/A/S/D/Q/E move the camera (polled in fly_move) instead.
  if (fly && !ctrl &&
      (e.key == GLFW_KEY_W || e.key == GLFW_KEY_A || e.key == GLFW_KEY_S || e.key == GLFW_KEY_D ||
       e.key == GLFW_KEY_Q || e.key == GLFW_KEY_E)) {
    return;
  }
  switch (e.key) {
    case GLFW_KEY_SPACE:
      if (clock) {
        if (clock->playing()) clock->pause(); else clock->play();
      }
      break;
    case GLFW_KEY_LEFT:
    case GLFW_KEY_RIGHT:
      if (clock) {
        clock->pause();
        clock->step_frames((e.key == GLFW_KEY_LEFT ? -1.0 : 1.0) * (shift ? 10.0 : 1.0));
        repose();
      }
      break;
    case GLFW_KEY_HOME:
      if (clock) {
        clock->seek(clock->start_s());
        repose();
      }
      break;
    case GLFW_KEY_END:
      if (clock) {
        clock->seek(clock->end_s());
        repose();
      }
      break;
    case GLFW_KEY_G:
    case GLFW_KEY_1: overlays_.grid = !overlays_.grid; break;
    case GLFW_KEY_X:
    case GLFW_KEY_2: overlays_.axes = !overlays_.axes; break;
    case GLFW_KEY_W:
      if (shift) {
        shaded_ = !shaded_;
      } else {
        overlays_.wireframe = !overlays_.wireframe;
      }
      break;
    case GLFW_KEY_3: overlays_.wireframe = !overlays_.wireframe; break;
    case GLFW_KEY_B:
    case GLFW_KEY_4: overlays_.skeleton = !overlays_.skeleton; break;
    case GLFW_KEY_5: overlays_.bounds = !overlays_.bounds; break;
    case GLFW_KEY_K: show_weights_ = !show_weights_; break;
    case GLFW_KEY_N:
    case GLFW_KEY_6: overlays_.normals = !overlays_.normals; break;
    case GLFW_KEY_7: overlays_.gizmos = !overlays_.gizmos; break;
    case GLFW_KEY_F: frame_model(); break;
    case GLFW_KEY_C: cycle_camera(); break;
    case GLFW_KEY_S:
    case GLFW_KEY_F12:
      want_screenshot_ = true;
      break;
    case GLFW_KEY_R: request_open(path_); break;
    case GLFW_KEY_H:
    case GLFW_KEY_F1: show_help_ = !show_help_; break;
    case GLFW_KEY_O: show_browser_ = !show_browser_; break;
    case GLFW_KEY_TAB: show_panels_ = !show_panels_; break;
    case GLFW_KEY_V:
      if (fly) {
        camera_mode_ = CameraMode::kOrbit;
        status("camera: orbit");
      } else {
        // Start flying from where the current view is, so nothing jumps.
        if (camera_mode_ == CameraMode::kFile) camera_mode_ = CameraMode::kOrbit;
        camera_mode_ = CameraMode::kFly;
        status("camera: fly (W/A/S/D/Q/E move, left drag looks, V leaves)");
      }
      break;
    case GLFW_KEY_L:
      play_mode_ = play_mode_ == anim::PlayMode::kLoop   ? anim::PlayMode::kOnce
                   : play_mode_ == anim::PlayMode::kOnce ? anim::PlayMode::kPingPong
                                                          : anim::PlayMode::kLoop;
      if (clock) clock->set_mode(play_mode_);
      break;
    case GLFW_KEY_LEFT_BRACKET:
    case GLFW_KEY_RIGHT_BRACKET:
      speed_ = std::clamp(speed_ * (e.key == GLFW_KEY_LEFT_BRACKET ? 0.5 : 2.0), -16.0, 16.0);
      if (clock) clock->set_speed(speed_);
      break;
    case GLFW_KEY_MINUS:
      speed_ = -speed_;
      if (clock) clock->set_speed(speed_);
      break;
    case GLFW_KEY_0:
      speed_ = 1.0;
      if (clock) clock->set_speed(speed_);
      break;
    case GLFW_KEY_PAGE_UP:
    case GLFW_KEY_PAGE_DOWN:
      if (model_ && model_->scene->animation.clips.size() > 1) {
        const std::size_t n = model_->scene->animation.clips.size();
        select_clip((model_->clip_index + (e.key == GLFW_KEY_PAGE_UP ? n - 1 : 1)) % n);
      }
      break;
    case GLFW_KEY_ESCAPE:
      if (show_help_) show_help_ = false;
      else if (fly) camera_mode_ = CameraMode::kOrbit;
      break;
    case GLFW_KEY_Q:
      if (ctrl && ctx_) glfwSetWindowShouldClose(ctx_->window(), GLFW_TRUE);
      break;
    default: break;
  }
}

void Viewer::on_mouse_button(int button, int action, int mods) {
  const bool imgui_mouse = ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse;
  if (character_ && (action == GLFW_RELEASE || !imgui_mouse)) {
    double x = 0, y = 0;
    glfwGetCursorPos(ctx_->window(), &x, &y);
    if (character_->on_mouse_button(button, action, mods, x, y)) return;
  }
  if (action == GLFW_RELEASE) {
    // A left click that did not drag picks the bone or node under the cursor.
    if (button == GLFW_MOUSE_BUTTON_LEFT && dragging_orbit_ && !mouse_moved_ && camera_mode_ != CameraMode::kFly) {
      pick_at(mouse_x_, mouse_y_);
    }
    dragging_orbit_ = dragging_pan_ = dragging_dolly_ = false;
    return;
  }
  if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse) return;
  if (button == GLFW_MOUSE_BUTTON_LEFT) {
    if (mods & GLFW_MOD_SHIFT) dragging_pan_ = true; else dragging_orbit_ = true;
  } else if (button == GLFW_MOUSE_BUTTON_MIDDLE) {
    dragging_pan_ = true;
  } else if (button == GLFW_MOUSE_BUTTON_RIGHT) {
    dragging_dolly_ = true;
  }
  glfwGetCursorPos(ctx_->window(), &mouse_x_, &mouse_y_);
  press_x_ = mouse_x_, press_y_ = mouse_y_;
  mouse_moved_ = false;
}

void Viewer::on_cursor(double x, double y) {
  if (character_ && character_->on_cursor(x, y, tool_frame())) {
    mouse_x_ = x;
    mouse_y_ = y;
    return;
  }
  const double dx = x - mouse_x_, dy = y - mouse_y_;
  mouse_x_ = x;
  mouse_y_ = y;
  if (std::abs(x - press_x_) + std::abs(y - press_y_) > 3.0) mouse_moved_ = true;
  int ww = 1, wh = 1;
  glfwGetWindowSize(ctx_->window(), &ww, &wh);
  const auto h = static_cast<float>(std::max(1, wh));
  const auto fdx = static_cast<float>(dx) / h, fdy = static_cast<float>(dy) / h;
  if (dragging_orbit_) {
    if (camera_mode_ == CameraMode::kFile) camera_mode_ = CameraMode::kOrbit;
    if (camera_mode_ == CameraMode::kFly) {
      // Look around: turn about the eye, not the target.
      const Vec3 eye = orbit_.target - orbit_.forward() * orbit_.distance;
      orbit_.orbit(-fdx * 3.f, fdy * 3.f);
      orbit_.target = eye + orbit_.forward() * orbit_.distance;
    } else {
      orbit_.orbit(-fdx * 3.f, fdy * 3.f);
    }
  } else if (dragging_pan_) {
    if (camera_mode_ == CameraMode::kFile) camera_mode_ = CameraMode::kOrbit;
    orbit_.pan(-fdx, fdy);
  } else if (dragging_dolly_) {
    if (camera_mode_ == CameraMode::kFile) camera_mode_ = CameraMode::kOrbit;
    orbit_.dolly(std::exp(fdy * 2.f));
  }
}

void Viewer::on_scroll(double dy) {
  if (camera_mode_ == CameraMode::kFile) camera_mode_ = CameraMode::kOrbit;
  orbit_.dolly(std::pow(0.9f, static_cast<float>(dy)));
}

void Viewer::on_drop(const std::string& path) { pending_open_ = path; }

void Viewer::fly_move(double dt_s) {
  if (camera_mode_ != CameraMode::kFly || !ctx_) return;
  if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureKeyboard) return;
  GLFWwindow* w = ctx_->window();
  auto down = [w](int k) { return glfwGetKey(w, k) == GLFW_PRESS; };
  const Vec3 f = orbit_.forward();
  const Vec3 right = glm::normalize(glm::cross(f, Vec3(0.f, 1.f, 0.f)));
  Vec3 move(0.f);
  if (down(GLFW_KEY_W)) move += f;
  if (down(GLFW_KEY_S)) move -= f;
  if (down(GLFW_KEY_D)) move += right;
  if (down(GLFW_KEY_A)) move -= right;
  if (down(GLFW_KEY_E)) move += Vec3(0.f, 1.f, 0.f);
  if (down(GLFW_KEY_Q)) move -= Vec3(0.f, 1.f, 0.f);
  if (glm::dot(move, move) == 0.f) return;
  // Speed scales with the model so small and huge files both fly sensibly.
  float size = 2.f;
  if (model_ && !model_->bounds.empty()) size = glm::length(model_->bounds.max - model_->bounds.min);
  const bool fast = down(GLFW_KEY_LEFT_SHIFT) || down(GLFW_KEY_RIGHT_SHIFT);
  const float speed = size * 0.5f * (fast ? 4.f : 1.f);
  orbit_.target += glm::normalize(move) * speed * static_cast<float>(dt_s);
}

}  // namespace asekit::view
