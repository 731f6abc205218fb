// Helpers shared by the render tests: a model file loaded as the renderer
// draws it, and a headless renderer for it.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "asekit/core/diagnostics.h"
#include "asekit/import/load.h"
#include "asekit/render/offline.h"

namespace asekit::test {

// `path` (any format, detected by content) imported with GL axes (right-handed,
// Y up), maps also looked for under `search_paths`. Null when load_model_file()
// refuses the file; its diagnostics are dropped.
inline std::shared_ptr<const Scene> load_scene(const std::string& path, std::vector<std::string> search_paths = {}) {
  auto scene = std::make_shared<Scene>();
  Diagnostics d(path);
  ImportOptions o;
  o.axes = Axes::kGL;
  o.model_path = path;
  o.search_paths = std::move(search_paths);
  if (!load_model_file(path, o, *scene, d)) return nullptr;
  return scene;
}

// A headless renderer for `scene`; texture warnings go to `diags` when given.
// Null, with a non-fatal test failure naming the error, when none can be made.
inline std::unique_ptr<render::HeadlessRenderer> make_renderer(std::shared_ptr<const Scene> scene,
                                                               const render::RenderOptions& o,
                                                               Diagnostics* diags = nullptr) {
  Diagnostics local;
  std::string err;
  auto r = render::HeadlessRenderer::create(std::move(scene), o, diags ? *diags : local, &err);
  EXPECT_TRUE(r) << err;
  return r;
}

}  // namespace asekit::test
