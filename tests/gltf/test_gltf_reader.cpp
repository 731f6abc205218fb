// gltf::Reader and gltf::BufferWriter (asekit_gltf_doc) on their own: data
// written with the writer reads back as the values written, the GLB header
// is the specification's ASCII ("glTF", "JSON", "BIN\0"), normalized integers
// decode by the specification's formulas, sparse accessors replace exactly
// their indices, data: URIs decode, and bad input is reported with its code.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "asekit/core/diagnostics.h"
#include "asekit/gltf/reader.h"
#include "asekit/gltf/writer.h"

using namespace asekit;
using namespace asekit::gltf;

namespace {

bool has_code(const Diagnostics& d, std::string_view code) {
  for (const Diagnostic& e : d.entries())
    if (e.code == code) return true;
  return false;
}

std::uint32_t u32(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

// A GLB of the writer's buffer with `accessors` / `views` and a buffer 0.
std::string glb_of(BufferWriter& w, OrderedJson extra = OrderedJson::object()) {
  OrderedJson doc = {{"asset", {{"version", "2.0"}}}};
  doc["bufferViews"] = w.views();
  doc["accessors"] = w.accessors();
  std::string& bin = w.finish_bin();
  doc["buffers"] = OrderedJson::array({{{"byteLength", bin.size()}}});
  for (auto it = extra.begin(); it != extra.end(); ++it) doc[it.key()] = it.value();
  return assemble_glb(doc.dump(), bin);
}

template <class T>
std::vector<T> read(Reader& r, std::uint64_t accessor, int& comps, bool want_uint = false) {
  std::vector<T> out;
  std::size_t count = 0;
  const Json index(accessor);
  EXPECT_TRUE(r.read_accessor(&index, "/test", out, comps, count, want_uint));
  return out;
}

}  // namespace

TEST(GltfReader, WriterOutputReadsBackAsWritten) {
  BufferWriter w;
  const std::vector<float> pos = {0.f, 1.f, 2.f, -3.5f, 4.25f, 1e-20f};
  const std::vector<std::uint16_t> idx = {1, 0, 1};
  const std::vector<float> mat = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  const int a0 = w.add_accessor(w.add_view(pos.data(), pos.size() * 4, kArrayBuffer), kFloat, 2, "VEC3");
  const int a1 = w.add_accessor(w.add_view(idx.data(), idx.size() * 2, kElementArrayBuffer), kUShort, 3, "SCALAR");
  const int a2 = w.add_accessor(w.add_view(mat.data(), mat.size() * 4, 0), kFloat, 1, "MAT4");
  const std::string glb = glb_of(w);
  // The container, byte by byte as the specification spells it.
  ASSERT_GE(glb.size(), 28u);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_EQ(u32(glb, 4), 2u);
  EXPECT_EQ(u32(glb, 8), glb.size());
  EXPECT_EQ(glb.substr(16, 4), "JSON");
  const std::size_t bin_at = 20 + u32(glb, 12);
  EXPECT_EQ(u32(glb, 12) % 4, 0u);
  EXPECT_EQ(glb.substr(bin_at + 4, 4), std::string("BIN\0", 4));
  EXPECT_EQ(glb.size() % 4, 0u);

  Diagnostics d;
  Reader r(d);
  ASSERT_TRUE(r.read_json(glb));
  r.read_buffers({});
  EXPECT_TRUE(r.document().glb);
  EXPECT_FALSE(d.has_errors()) << (d.entries().empty() ? "" : format(d.entries()[0]));
  int comps = 0;
  EXPECT_EQ(read<float>(r, static_cast<std::uint64_t>(a0), comps), pos);
  EXPECT_EQ(comps, 3);
  EXPECT_EQ(read<std::uint32_t>(r, static_cast<std::uint64_t>(a1), comps, true), (std::vector<std::uint32_t>{1, 0, 1}));
  EXPECT_EQ(read<float>(r, static_cast<std::uint64_t>(a2), comps), mat);
  EXPECT_EQ(comps, 16);
  // The 2-byte index view is padded so the next view starts aligned.
  EXPECT_EQ(w.views()[2]["byteOffset"].get<std::size_t>() % 4, 0u);
  // Unsigned integers wanted, floats there: refused with the accessor's path.
  std::vector<std::uint32_t> u;
  std::size_t count = 0;
  const Json index(a0);
  EXPECT_FALSE(r.read_accessor(&index, "/use", u, comps, count, true));
  EXPECT_TRUE(has_code(d, "gltf.accessor"));
}

TEST(GltfReader, NormalizedIntegersBySpecFormula) {
  BufferWriter w;
  const std::int8_t s8[4] = {-128, -127, 0, 127};
  const std::uint8_t u8[4] = {0, 51, 255, 128};
  const std::int16_t s16[4] = {-32768, -32767, 16384, 32767};
  const std::uint16_t u16[4] = {0, 65535, 1, 32768};
  const int a = w.add_accessor(w.add_view(s8, 4, 0), kByte, 1, "VEC4", {}, {}, true);
  const int b = w.add_accessor(w.add_view(u8, 4, 0), kUByte, 1, "VEC4", {}, {}, true);
  const int c = w.add_accessor(w.add_view(s16, 8, 0), kShort, 1, "VEC4", {}, {}, true);
  const int e = w.add_accessor(w.add_view(u16, 8, 0), kUShort, 1, "VEC4", {}, {}, true);
  Diagnostics d;
  Reader r(d);
  const std::string glb = glb_of(w);  // the Reader views these bytes: they must outlive it
  ASSERT_TRUE(r.read_json(glb));
  r.read_buffers({});
  int comps = 0;
  // glTF 2.0 §3.11: signed max(c / (2^(b-1) - 1), -1), unsigned c / (2^b - 1).
  const auto near = [](const std::vector<float>& got, std::vector<double> want) {
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-7) << i;
  };
  near(read<float>(r, static_cast<std::uint64_t>(a), comps), {-1.0, -1.0, 0.0, 1.0});
  near(read<float>(r, static_cast<std::uint64_t>(b), comps), {0.0, 0.2, 1.0, 128.0 / 255.0});
  near(read<float>(r, static_cast<std::uint64_t>(c), comps), {-1.0, -1.0, 16384.0 / 32767.0, 1.0});
  near(read<float>(r, static_cast<std::uint64_t>(e), comps), {0.0, 1.0, 1.0 / 65535.0, 32768.0 / 65535.0});
  EXPECT_FALSE(d.has_errors());
}

TEST(GltfReader, SparseReplacesExactlyItsIndices) {
  BufferWriter w;
  const std::vector<float> base(5, 7.f);
  const std::uint8_t sidx[2] = {1, 3};
  const float svals[2] = {-1.f, -2.f};
  const int acc = w.add_accessor(w.add_view(base.data(), 20, 0), kFloat, 5, "SCALAR");
  const int iv = w.add_view(sidx, 2, 0), vv = w.add_view(svals, 8, 0);
  w.accessors()[static_cast<std::size_t>(acc)]["sparse"] = {
      {"count", 2}, {"indices", {{"bufferView", iv}, {"componentType", kUByte}}}, {"values", {{"bufferView", vv}}}};
  // Indices not increasing: the accessor is refused.
  OrderedJson bad = w.accessors()[static_cast<std::size_t>(acc)];
  const std::uint8_t down[2] = {3, 1};
  bad["sparse"]["indices"]["bufferView"] = w.add_view(down, 2, 0);
  w.accessors().push_back(bad);
  Diagnostics d;
  Reader r(d);
  const std::string glb = glb_of(w);  // the Reader views these bytes: they must outlive it
  ASSERT_TRUE(r.read_json(glb));
  r.read_buffers({});
  int comps = 0;
  EXPECT_EQ(read<float>(r, static_cast<std::uint64_t>(acc), comps), (std::vector<float>{7, -1, 7, -2, 7}));
  std::vector<float> out;
  std::size_t count = 0;
  const Json index(1);
  EXPECT_FALSE(r.read_accessor(&index, "/bad", out, comps, count));
  EXPECT_TRUE(out.empty());
  EXPECT_TRUE(has_code(d, "gltf.sparse"));
}

TEST(GltfReader, DataUrisAndPathRules) {
  std::string bytes, mime, why;
  // "AAEC/w==" is 0x00 0x01 0x02 0xFF (RFC 4648).
  ASSERT_TRUE(decode_data_uri("data:application/octet-stream;base64,AAEC/w==", bytes, mime, why));
  EXPECT_EQ(bytes, std::string("\x00\x01\x02\xFF", 4));
  EXPECT_EQ(mime, "application/octet-stream");
  EXPECT_FALSE(decode_data_uri("data:text/plain,hello", bytes, mime, why));
  EXPECT_NE(why.find("base64"), std::string::npos);
  EXPECT_FALSE(decode_data_uri("data:;base64,A", bytes, mime, why));  // a length base64 cannot have
  EXPECT_TRUE(has_scheme("DATA:x", "data:"));
  EXPECT_FALSE(has_scheme("dat", "data:"));
  std::string out;
  EXPECT_TRUE(percent_decode("a%20b%2Fc", out));
  EXPECT_EQ(out, "a b/c");
  EXPECT_FALSE(percent_decode("a%2", out));
  EXPECT_EQ(unsafe_reason("tex/a.png"), "");
  EXPECT_NE(unsafe_reason("../a.png"), "");
  EXPECT_NE(unsafe_reason("/etc/passwd"), "");
  EXPECT_NE(unsafe_reason("c:a.png"), "");
  EXPECT_NE(unsafe_reason("http://x/a.png"), "");
}

TEST(GltfReader, BadContainersAndJson) {
  {
    Diagnostics d;
    Reader r(d);
    EXPECT_FALSE(r.read_json(std::string(kMaxJsonDepth + 1, '[') + std::string(kMaxJsonDepth + 1, ']')));
    EXPECT_TRUE(has_code(d, "gltf.json-depth"));
  }
  {
    Diagnostics d;
    Reader r(d);
    EXPECT_FALSE(r.read_json("{\n  \"asset\": ,\n}"));
    ASSERT_TRUE(has_code(d, "gltf.json"));
    EXPECT_EQ(d.entries()[0].line, 2u);  // positioned at the bad byte
  }
  {
    // A number too large for a double (found by fuzz_gltf: out_of_range escaped
    // and terminated the process): an error at the number, not a crash.
    Diagnostics d;
    Reader r(d);
    EXPECT_FALSE(r.read_json("{\n  \"asset\": 25552555E5425552555E54}"));
    ASSERT_TRUE(has_code(d, "gltf.json"));
    EXPECT_EQ(d.entries()[0].line, 2u);
    EXPECT_EQ(d.entries()[0].column, 12u);
  }
  {
    Diagnostics d;
    Reader r(d);
    std::string glb = assemble_glb("{}", "");
    glb.resize(glb.size() - 1);  // the header's length is now past the bytes present
    EXPECT_FALSE(r.read_json(glb));  // and the JSON chunk no longer fits
    EXPECT_TRUE(has_code(d, "gltf.glb"));
    EXPECT_TRUE(has_code(d, "gltf.glb-chunk"));
  }
}

TEST(GltfReader, BudgetIsProportionalAndReportedOnce) {
  Diagnostics d;
  Reader r(d);
  const std::string text = R"({"asset": {"version": "2.0"}})";
  ASSERT_TRUE(r.read_json(text));
  r.read_buffers({});
  EXPECT_EQ(r.budget_bytes(), kBudgetFloor + kBudgetPerByte * text.size());
  EXPECT_TRUE(r.charge(r.budget_bytes() - 10, "/a"));
  EXPECT_FALSE(r.charge(11, "/b"));
  EXPECT_FALSE(r.charge(11, "/c"));
  std::size_t reports = 0;
  for (const Diagnostic& e : d.entries()) reports += e.code == "gltf.budget" ? 1 : 0;
  EXPECT_EQ(reports, 1u);
  EXPECT_TRUE(r.charge(10, "/d"));
}
