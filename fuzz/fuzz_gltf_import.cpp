// fuzz_gltf_import — libFuzzer target: glTF bytes (.gltf JSON or .glb) → the
// whole import → pose every clip at its start and end → skin at that pose →
// free. Any crash, sanitizer report, leak or timeout is a bug; each one found
// becomes a named case in tests/scene/test_import_gltf.cpp. External buffers
// and images come from the input's file sections (fuzz_gltf_files.h).
// fuzz_gltf fuzzes the document reader alone.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "asekit/anim/pose.h"
#include "asekit/anim/skinning.h"
#include "asekit/anim/vertex_anim.h"
#include "asekit/core/diagnostics.h"
#include "asekit/import/import_gltf.h"
#include "fuzz_gltf_files.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = asekit_fuzz::write_sections(std::string_view(reinterpret_cast<const char*>(data), size));
  asekit::Diagnostics diags("fuzz.gltf");
  asekit::ImportOptions options;
  options.axes = size > 0 && data[size - 1] % 3 == 1 ? asekit::Axes::kMax : asekit::Axes::kGL;
  options.model_path = (asekit_fuzz::model_dir() / "model.gltf").string();
  const asekit::Scene scene = asekit::import_gltf(bytes, options, diags);
  std::vector<asekit::Mat4> locals(scene.nodes.size()), worlds(scene.nodes.size());
  std::vector<const asekit::Clip*> clips = {nullptr};
  for (const asekit::Clip& c : scene.animation.clips) clips.push_back(&c);
  for (const asekit::Clip* clip : clips) {
    const auto bindings = asekit::anim::PoseBindings::build(scene, clip);
    for (const double t : {clip ? clip->start_s : 0.0, clip ? clip->end_s : 0.0}) {
      asekit::anim::PoseJob pose{&scene, clip, &bindings, t, {}, locals, worlds};
      if (!pose.Run()) continue;
      for (const asekit::Skin& skin : scene.skins) {
        const asekit::Mesh& m = scene.meshes[static_cast<std::size_t>(skin.mesh)];
        std::vector<asekit::Vec3> out(m.positions.size()), out_n(m.normals.size());
        (void)asekit::anim::skin_mesh(scene, skin, worlds, out, out_n);
      }
    }
  }
  for (const asekit::Mesh& m : scene.meshes) {
    if (m.snapshots.empty()) continue;
    std::vector<asekit::Vec3> p(m.positions.size());
    (void)asekit::anim::blend_snapshots(m, m.snapshots.back().time_s * 0.5, p, {});
  }
  return 0;
}
