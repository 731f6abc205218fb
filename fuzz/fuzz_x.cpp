// fuzz_x — libFuzzer target: X bytes (txt, bin 32/64, tzip, bzip) → parse →
// import → skin at the rest pose → free. Any crash, sanitizer report, leak or
// timeout is a bug; each one found becomes a named fixture under tests/fixtures/x/
// with a test in tests/x/.
// The first byte of inputs without an X header picks an encoding and the rest
// is parsed as that body, so mutations reach every reader, not just the header check.
// Two of those encodings pack the rest into MSZIP chunks here (tzip / bzip, each
// chunk deflated with the previous one as its dictionary, the declared size
// exact or half of it), so mutated bodies reach the inflater's limits and the
// readers behind it too.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include <zlib.h>

#include "asekit/anim/pose.h"
#include "asekit/anim/skinning.h"
#include "asekit/core/diagnostics.h"
#include "asekit/import/import_x.h"
#include "asekit/x/parser.h"

namespace {

// `body` as MSZIP chunks of at most 32 KiB, after a declared total size.
std::string mszip(std::string_view body, std::uint32_t declared) {
  std::string out(4, '\0');
  std::memcpy(out.data(), &declared, 4);
  std::string_view prev;
  for (std::size_t pos = 0; pos < body.size(); pos += 32768) {
    const std::string_view raw = body.substr(pos, 32768);
    z_stream zs{};
    if (deflateInit2(&zs, 6, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY) != Z_OK) break;
    if (!prev.empty())
      deflateSetDictionary(&zs, reinterpret_cast<const Bytef*>(prev.data()), static_cast<uInt>(prev.size()));
    std::string packed(deflateBound(&zs, static_cast<uLong>(raw.size())), '\0');
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
    zs.avail_in = static_cast<uInt>(raw.size());
    zs.next_out = reinterpret_cast<Bytef*>(packed.data());
    zs.avail_out = static_cast<uInt>(packed.size());
    const int r = deflate(&zs, Z_FINISH);
    packed.resize(zs.total_out);
    deflateEnd(&zs);
    if (r != Z_STREAM_END || packed.size() + 2 > 0xFFFF) break;
    const auto raw_size = static_cast<std::uint16_t>(raw.size());
    const auto packed_size = static_cast<std::uint16_t>(packed.size() + 2);
    out.append(reinterpret_cast<const char*>(&raw_size), 2).append(reinterpret_cast<const char*>(&packed_size), 2);
    out += "CK";
    out += packed;
    prev = raw;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  std::string framed;
  if (!asekit::x::looks_like_x(bytes) && size > 0) {
    static constexpr const char* kHeaders[] = {"xof 0303txt 0032", "xof 0303bin 0032", "xof 0303bin 0064",
                                               "xof 0303tzip0032", "xof 0303bzip0032", "xof 0303tzip0032",
                                               "xof 0303bzip0032"};
    const int mode = data[0] % 7;
    framed = kHeaders[mode];
    if (mode >= 5) {
      const auto total = static_cast<std::uint32_t>(16 + size - 1);
      framed += mszip(bytes.substr(1), (data[0] / 7) % 2 ? total / 2 : total);
    } else {
      framed.append(bytes.substr(1));
    }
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
