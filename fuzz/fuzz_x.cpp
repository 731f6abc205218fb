// fuzz_x — libFuzzer target: X bytes (txt, bin 32/64, tzip, bzip) → parse →
// import → skin at the rest pose → free. Any crash, sanitizer report, leak or
// timeout is a bug; each one found becomes a named fixture under tests/fixtures/x/
// with a test in tests/x/.
// The first byte of inputs without an X header picks an encoding and the rest
// is parsed as that body, so mutations reach every reader, not just the header check.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "asekit/anim/pose.h"
#include "asekit/anim/skinning.h"
#include "asekit/core/diagnostics.h"
#include "asekit/scene/import_x.h"
#include "asekit/x/parser.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  std::string framed;
  if (!asekit::x::looks_like_x(bytes) && size > 0) {
    static constexpr const char* kHeaders[] = {"xof 0303txt 0032", "xof 0303bin 0032", "xof 0303bin 0064",
                                               "xof 0303tzip0032", "xof 0303bzip0032"};
    framed = kHeaders[data[0] % 5];
    framed.append(bytes.substr(1));
    bytes = framed;
  }
  asekit::Diagnostics diags("fuzz.x");
  const asekit::x::Document doc = asekit::x::parse(bytes, diags);
  asekit::ImportOptions options;
  options.resolve_textures = false;  // no file-system access while fuzzing
  const asekit::Scene scene = asekit::import_x(doc, options, diags);
  if (!scene.skins.empty()) {
    auto bindings = asekit::anim::PoseBindings::build(scene, scene.animation.clips.empty() ? nullptr : &scene.animation.clips[0]);
    std::vector<asekit::Mat4> locals(scene.nodes.size()), worlds(scene.nodes.size());
    asekit::anim::PoseJob pose{&scene, scene.animation.clips.empty() ? nullptr : &scene.animation.clips[0], &bindings,
                               0.0, {}, locals, worlds};
    if (pose.Run()) {
      for (const asekit::Skin& skin : scene.skins) {
        std::vector<asekit::Mat4> palette(skin.joints.size());
        asekit::anim::SkinPaletteJob pj{&skin, worlds, palette, {}};
        if (!pj.Run() || palette.empty()) continue;
        const asekit::Mesh& m = scene.meshes[skin.mesh];
        std::vector<asekit::Vec3> out(m.positions.size()), out_n(m.normals.size());
        asekit::anim::SkinningJob sj{palette, {}, skin.joint_indices, skin.joint_weights, m.positions, m.normals, out, out_n};
        (void)sj.Run();
      }
    }
  }
  return 0;
}
