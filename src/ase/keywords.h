// keywords.h — private: every ASE keyword the parser knows, and a perfect-enough
// hash lookup (FNV-1a into an open-addressed table, one compare per hit), so
// dispatch is a switch on an enum rather than a chain of string compares.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <string_view>

namespace asekit::ase::detail {

#define ASEKIT_ASE_KEYWORDS(X)                                                              \
  X(ASCIIEXPORT, "3DSMAX_ASCIIEXPORT")                                                      \
  X(COMMENT, "COMMENT")                                                                     \
  X(SCENE, "SCENE")                                                                         \
  X(SCENE_FILENAME, "SCENE_FILENAME")                                                       \
  X(SCENE_FIRSTFRAME, "SCENE_FIRSTFRAME")                                                   \
  X(SCENE_LASTFRAME, "SCENE_LASTFRAME")                                                     \
  X(SCENE_FRAMESPEED, "SCENE_FRAMESPEED")                                                   \
  X(SCENE_TICKSPERFRAME, "SCENE_TICKSPERFRAME")                                             \
  X(SCENE_BACKGROUND_STATIC, "SCENE_BACKGROUND_STATIC")                                     \
  X(SCENE_AMBIENT_STATIC, "SCENE_AMBIENT_STATIC")                                           \
  X(MATERIAL_LIST, "MATERIAL_LIST")                                                         \
  X(MATERIAL_COUNT, "MATERIAL_COUNT")                                                       \
  X(MATERIAL, "MATERIAL")                                                                   \
  X(SUBMATERIAL, "SUBMATERIAL")                                                             \
  X(NUMSUBMTLS, "NUMSUBMTLS")                                                               \
  X(MATERIAL_NAME, "MATERIAL_NAME")                                                         \
  X(MATERIAL_CLASS, "MATERIAL_CLASS")                                                       \
  X(MATERIAL_AMBIENT, "MATERIAL_AMBIENT")                                                   \
  X(MATERIAL_DIFFUSE, "MATERIAL_DIFFUSE")                                                   \
  X(MATERIAL_SPECULAR, "MATERIAL_SPECULAR")                                                 \
  X(MATERIAL_SHINE, "MATERIAL_SHINE")                                                       \
  X(MATERIAL_SHINESTRENGTH, "MATERIAL_SHINESTRENGTH")                                       \
  X(MATERIAL_TRANSPARENCY, "MATERIAL_TRANSPARENCY")                                         \
  X(MATERIAL_WIRESIZE, "MATERIAL_WIRESIZE")                                                 \
  X(MATERIAL_SHADING, "MATERIAL_SHADING")                                                   \
  X(MATERIAL_XP_FALLOFF, "MATERIAL_XP_FALLOFF")                                             \
  X(MATERIAL_SELFILLUM, "MATERIAL_SELFILLUM")                                               \
  X(MATERIAL_FALLOFF, "MATERIAL_FALLOFF")                                                   \
  X(MATERIAL_XP_TYPE, "MATERIAL_XP_TYPE")                                                   \
  X(MATERIAL_TWOSIDED, "MATERIAL_TWOSIDED")                                                 \
  X(MATERIAL_SOFTEN, "MATERIAL_SOFTEN")                                                     \
  X(MATERIAL_WIRE, "MATERIAL_WIRE")                                                         \
  X(MATERIAL_WIREUNITS, "MATERIAL_WIREUNITS")                                               \
  X(MATERIAL_FACEMAP, "MATERIAL_FACEMAP")                                                   \
  X(MAP_DIFFUSE, "MAP_DIFFUSE")                                                             \
  X(MAP_AMBIENT, "MAP_AMBIENT")                                                             \
  X(MAP_SPECULAR, "MAP_SPECULAR")                                                           \
  X(MAP_SHINE, "MAP_SHINE")                                                                 \
  X(MAP_SHINESTRENGTH, "MAP_SHINESTRENGTH")                                                 \
  X(MAP_SELFILLUM, "MAP_SELFILLUM")                                                         \
  X(MAP_OPACITY, "MAP_OPACITY")                                                             \
  X(MAP_FILTERCOLOR, "MAP_FILTERCOLOR")                                                     \
  X(MAP_BUMP, "MAP_BUMP")                                                                   \
  X(MAP_REFLECT, "MAP_REFLECT")                                                             \
  X(MAP_REFRACT, "MAP_REFRACT")                                                             \
  X(MAP_GENERIC, "MAP_GENERIC")                                                             \
  X(MAP_NAME, "MAP_NAME")                                                                   \
  X(MAP_CLASS, "MAP_CLASS")                                                                 \
  X(MAP_SUBNO, "MAP_SUBNO")                                                                 \
  X(MAP_AMOUNT, "MAP_AMOUNT")                                                               \
  X(BITMAP, "BITMAP")                                                                       \
  X(MAP_TYPE, "MAP_TYPE")                                                                   \
  X(UVW_U_OFFSET, "UVW_U_OFFSET")                                                           \
  X(UVW_V_OFFSET, "UVW_V_OFFSET")                                                           \
  X(UVW_U_TILING, "UVW_U_TILING")                                                           \
  X(UVW_V_TILING, "UVW_V_TILING")                                                           \
  X(UVW_ANGLE, "UVW_ANGLE")                                                                 \
  X(UVW_BLUR, "UVW_BLUR")                                                                   \
  X(UVW_BLUR_OFFSET, "UVW_BLUR_OFFSET")                                                     \
  X(UVW_NOUSE_AMT, "UVW_NOUSE_AMT")                                                         \
  X(UVW_NOISE_AMT, "UVW_NOISE_AMT")                                                         \
  X(UVW_NOISE_SIZE, "UVW_NOISE_SIZE")                                                       \
  X(UVW_NOISE_LEVEL, "UVW_NOISE_LEVEL")                                                     \
  X(UVW_NOISE_PHASE, "UVW_NOISE_PHASE")                                                     \
  X(BITMAP_FILTER, "BITMAP_FILTER")                                                         \
  X(GROUP, "GROUP")                                                                         \
  X(GEOMOBJECT, "GEOMOBJECT")                                                               \
  X(HELPEROBJECT, "HELPEROBJECT")                                                           \
  X(SHAPEOBJECT, "SHAPEOBJECT")                                                             \
  X(CAMERAOBJECT, "CAMERAOBJECT")                                                           \
  X(LIGHTOBJECT, "LIGHTOBJECT")                                                             \
  X(NODE_NAME, "NODE_NAME")                                                                 \
  X(NODE_PARENT, "NODE_PARENT")                                                             \
  X(NODE_TM, "NODE_TM")                                                                     \
  X(INHERIT_POS, "INHERIT_POS")                                                             \
  X(INHERIT_ROT, "INHERIT_ROT")                                                             \
  X(INHERIT_SCL, "INHERIT_SCL")                                                             \
  X(TM_ROW0, "TM_ROW0")                                                                     \
  X(TM_ROW1, "TM_ROW1")                                                                     \
  X(TM_ROW2, "TM_ROW2")                                                                     \
  X(TM_ROW3, "TM_ROW3")                                                                     \
  X(TM_POS, "TM_POS")                                                                       \
  X(TM_ROTAXIS, "TM_ROTAXIS")                                                               \
  X(TM_ROTANGLE, "TM_ROTANGLE")                                                             \
  X(TM_SCALE, "TM_SCALE")                                                                   \
  X(TM_SCALEAXIS, "TM_SCALEAXIS")                                                           \
  X(TM_SCALEAXISANG, "TM_SCALEAXISANG")                                                     \
  X(MESH, "MESH")                                                                           \
  X(TIMEVALUE, "TIMEVALUE")                                                                 \
  X(MESH_NUMVERTEX, "MESH_NUMVERTEX")                                                       \
  X(MESH_NUMFACES, "MESH_NUMFACES")                                                         \
  X(MESH_VERTEX_LIST, "MESH_VERTEX_LIST")                                                   \
  X(MESH_VERTEX, "MESH_VERTEX")                                                             \
  X(MESH_FACE_LIST, "MESH_FACE_LIST")                                                       \
  X(MESH_FACE, "MESH_FACE")                                                                 \
  X(MESH_SMOOTHING, "MESH_SMOOTHING")                                                       \
  X(MESH_MTLID, "MESH_MTLID")                                                               \
  X(MESH_NUMTVERTEX, "MESH_NUMTVERTEX")                                                     \
  X(MESH_TVERTLIST, "MESH_TVERTLIST")                                                       \
  X(MESH_TVERT, "MESH_TVERT")                                                               \
  X(MESH_NUMTVFACES, "MESH_NUMTVFACES")                                                     \
  X(MESH_TFACELIST, "MESH_TFACELIST")                                                       \
  X(MESH_TFACE, "MESH_TFACE")                                                               \
  X(MESH_MAPPINGCHANNEL, "MESH_MAPPINGCHANNEL")                                             \
  X(MESH_NUMCVERTEX, "MESH_NUMCVERTEX")                                                     \
  X(MESH_CVERTLIST, "MESH_CVERTLIST")                                                       \
  X(MESH_VERTCOL, "MESH_VERTCOL")                                                           \
  X(MESH_NUMCVFACES, "MESH_NUMCVFACES")                                                     \
  X(MESH_CFACELIST, "MESH_CFACELIST")                                                       \
  X(MESH_CFACE, "MESH_CFACE")                                                               \
  X(MESH_NORMALS, "MESH_NORMALS")                                                           \
  X(MESH_FACENORMAL, "MESH_FACENORMAL")                                                     \
  X(MESH_VERTEXNORMAL, "MESH_VERTEXNORMAL")                                                 \
  X(MESH_ANIMATION, "MESH_ANIMATION")                                                       \
  X(MATERIAL_REF, "MATERIAL_REF")                                                           \
  X(WIREFRAME_COLOR, "WIREFRAME_COLOR")                                                     \
  X(PROP_MOTIONBLUR, "PROP_MOTIONBLUR")                                                     \
  X(PROP_CASTSHADOW, "PROP_CASTSHADOW")                                                     \
  X(PROP_RECVSHADOW, "PROP_RECVSHADOW")                                                     \
  X(HELPER_CLASS, "HELPER_CLASS")                                                           \
  X(BOUNDINGBOX_MIN, "BOUNDINGBOX_MIN")                                                     \
  X(BOUNDINGBOX_MAX, "BOUNDINGBOX_MAX")                                                     \
  X(SHAPE_LINECOUNT, "SHAPE_LINECOUNT")                                                     \
  X(SHAPE_LINE, "SHAPE_LINE")                                                               \
  X(SHAPE_VERTEXCOUNT, "SHAPE_VERTEXCOUNT")                                                 \
  X(SHAPE_VERTEX_KNOT, "SHAPE_VERTEX_KNOT")                                                 \
  X(SHAPE_VERTEX_INTERP, "SHAPE_VERTEX_INTERP")                                             \
  X(SHAPE_CLOSED, "SHAPE_CLOSED")                                                           \
  X(CAMERA_TYPE, "CAMERA_TYPE")                                                             \
  X(CAMERA_SETTINGS, "CAMERA_SETTINGS")                                                     \
  X(CAMERA_ANIMATION, "CAMERA_ANIMATION")                                                   \
  X(CAMERA_NEAR, "CAMERA_NEAR")                                                             \
  X(CAMERA_FAR, "CAMERA_FAR")                                                               \
  X(CAMERA_FOV, "CAMERA_FOV")                                                               \
  X(CAMERA_TDIST, "CAMERA_TDIST")                                                           \
  X(LIGHT_TYPE, "LIGHT_TYPE")                                                               \
  X(LIGHT_SHADOWS, "LIGHT_SHADOWS")                                                         \
  X(LIGHT_USELIGHT, "LIGHT_USELIGHT")                                                       \
  X(LIGHT_SPOTSHAPE, "LIGHT_SPOTSHAPE")                                                     \
  X(LIGHT_USEGLOBAL, "LIGHT_USEGLOBAL")                                                     \
  X(LIGHT_ABSMAPBIAS, "LIGHT_ABSMAPBIAS")                                                   \
  X(LIGHT_OVERSHOOT, "LIGHT_OVERSHOOT")                                                     \
  X(LIGHT_SETTINGS, "LIGHT_SETTINGS")                                                       \
  X(LIGHT_ANIMATION, "LIGHT_ANIMATION")                                                     \
  X(LIGHT_COLOR, "LIGHT_COLOR")                                                             \
  X(LIGHT_INTENS, "LIGHT_INTENS")                                                           \
  X(LIGHT_ASPECT, "LIGHT_ASPECT")                                                           \
  X(LIGHT_HOTSPOT, "LIGHT_HOTSPOT")                                                         \
  X(LIGHT_FALLOFF, "LIGHT_FALLOFF")                                                         \
  X(LIGHT_TDIST, "LIGHT_TDIST")                                                             \
  X(LIGHT_MAPBIAS, "LIGHT_MAPBIAS")                                                         \
  X(LIGHT_MAPRANGE, "LIGHT_MAPRANGE")                                                       \
  X(LIGHT_MAPSIZE, "LIGHT_MAPSIZE")                                                         \
  X(LIGHT_RAYBIAS, "LIGHT_RAYBIAS")                                                         \
  X(TM_ANIMATION, "TM_ANIMATION")                                                           \
  X(CONTROL_POS_TRACK, "CONTROL_POS_TRACK")                                                 \
  X(CONTROL_ROT_TRACK, "CONTROL_ROT_TRACK")                                                 \
  X(CONTROL_SCALE_TRACK, "CONTROL_SCALE_TRACK")                                             \
  X(CONTROL_POS_LINEAR, "CONTROL_POS_LINEAR")                                               \
  X(CONTROL_ROT_LINEAR, "CONTROL_ROT_LINEAR")                                               \
  X(CONTROL_SCALE_LINEAR, "CONTROL_SCALE_LINEAR")                                           \
  X(CONTROL_POS_TCB, "CONTROL_POS_TCB")                                                     \
  X(CONTROL_ROT_TCB, "CONTROL_ROT_TCB")                                                     \
  X(CONTROL_SCALE_TCB, "CONTROL_SCALE_TCB")                                                 \
  X(CONTROL_POS_BEZIER, "CONTROL_POS_BEZIER")                                               \
  X(CONTROL_ROT_BEZIER, "CONTROL_ROT_BEZIER")                                               \
  X(CONTROL_SCALE_BEZIER, "CONTROL_SCALE_BEZIER")                                           \
  X(CONTROL_POS_SAMPLE, "CONTROL_POS_SAMPLE")                                               \
  X(CONTROL_ROT_SAMPLE, "CONTROL_ROT_SAMPLE")                                               \
  X(CONTROL_SCALE_SAMPLE, "CONTROL_SCALE_SAMPLE")                                           \
  X(CONTROL_POS_KEY, "CONTROL_POS_KEY")                                                     \
  X(CONTROL_ROT_KEY, "CONTROL_ROT_KEY")                                                     \
  X(CONTROL_SCALE_KEY, "CONTROL_SCALE_KEY")                                                 \
  X(CONTROL_TCB_POS_KEY, "CONTROL_TCB_POS_KEY")                                             \
  X(CONTROL_TCB_ROT_KEY, "CONTROL_TCB_ROT_KEY")                                             \
  X(CONTROL_TCB_SCALE_KEY, "CONTROL_TCB_SCALE_KEY")                                         \
  X(CONTROL_BEZIER_POS_KEY, "CONTROL_BEZIER_POS_KEY")                                       \
  X(CONTROL_BEZIER_ROT_KEY, "CONTROL_BEZIER_ROT_KEY")                                       \
  X(CONTROL_BEZIER_SCALE_KEY, "CONTROL_BEZIER_SCALE_KEY")

enum class Kw : std::uint16_t {
  kUnknown,
#define ASEKIT_ASE_KW_ENUM(id, text) id,
  ASEKIT_ASE_KEYWORDS(ASEKIT_ASE_KW_ENUM)
#undef ASEKIT_ASE_KW_ENUM
      kCount
};

inline constexpr std::array<std::string_view, static_cast<std::size_t>(Kw::kCount)> kKeywordNames = {
    "",
#define ASEKIT_ASE_KW_NAME(id, text) text,
    ASEKIT_ASE_KEYWORDS(ASEKIT_ASE_KW_NAME)
#undef ASEKIT_ASE_KW_NAME
};

// Mixes the length and five sampled bytes: cheap, and spreads the ~190 names
// (many sharing MESH_ / CONTROL_ prefixes) well enough for short probe runs.
constexpr std::uint32_t keyword_hash(std::string_view s) {
  const std::size_t n = s.size();
  if (n == 0) return 0;
  auto at = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(s[i])); };
  std::uint32_t h = static_cast<std::uint32_t>(n) * 0x9E3779B1u;
  h = (h ^ at(0)) * 0x85EBCA77u;
  h = (h ^ at(n - 1)) * 0xC2B2AE3Du;
  h = (h ^ at(n / 2)) * 0x27D4EB2Fu;
  h = (h ^ at(n > 5 ? 5 : 0)) * 0x165667B1u;
  h = (h ^ at(n > 2 ? n - 3 : 0)) * 0x9E3779B1u;
  return h ^ (h >> 15);
}

// String equality, eight bytes at a time for the usual 8..24-byte keywords (a
// memcmp call costs more than the compare itself at these lengths).
inline bool same_text(std::string_view a, std::string_view b) {
  const std::size_t n = a.size();
  if (n != b.size()) return false;
  if (n < 8) return a == b;
  const auto load = [](const char* p) {
    std::uint64_t x;
    std::memcpy(&x, p, 8);
    return x;
  };
  for (std::size_t i = 0; i + 8 < n; i += 8) {
    if (load(a.data() + i) != load(b.data() + i)) return false;
  }
  return load(a.data() + n - 8) == load(b.data() + n - 8);
}

class KeywordTable {
 public:
  static constexpr std::size_t kSlots = 1024;  // power of two, > 4 × the keyword count

  constexpr KeywordTable() : slots_{} {
    for (std::size_t i = 1; i < kKeywordNames.size(); ++i) {
      std::size_t h = keyword_hash(kKeywordNames[i]) & (kSlots - 1);
      while (slots_[h] != 0) h = (h + 1) & (kSlots - 1);
      slots_[h] = static_cast<std::uint16_t>(i);
    }
  }

  Kw find(std::string_view s) const {
    std::size_t h = keyword_hash(s) & (kSlots - 1);
    for (;;) {
      const std::uint16_t i = slots_[h];
      if (i == 0) return Kw::kUnknown;
      if (same_text(kKeywordNames[i], s)) return static_cast<Kw>(i);
      h = (h + 1) & (kSlots - 1);
    }
  }

 private:
  std::array<std::uint16_t, kSlots> slots_;
};

inline constexpr KeywordTable kKeywordTable{};

inline Kw find_keyword(std::string_view s) { return kKeywordTable.find(s); }
inline std::string_view keyword_name(Kw k) { return kKeywordNames[static_cast<std::size_t>(k)]; }

}  // namespace asekit::ase::detail
