// Texture resolution (asekit/scene/resolve.h) on the fixtures in tests/fixtures/scene.
#include <gtest/gtest.h>

#include <filesystem>

#include "asekit/scene/resolve.h"
#include "test_paths.h"

namespace asekit {
namespace {

std::string dir() { return test::fixture("scene/textures"); }
std::string search() { return test::fixture("scene/search"); }
std::string canon(const std::string& p) { return p.empty() ? p : std::filesystem::weakly_canonical(p).string(); }

TEST(ResolveTexture, RelativePathInModelFolder) {
  EXPECT_EQ(canon(resolve_texture("Maps/Wood.BMP", dir(), {})), canon(dir() + "/Maps/Wood.BMP"));
  EXPECT_EQ(canon(resolve_texture("Maps\\Wood.BMP", dir(), {})), canon(dir() + "/Maps/Wood.BMP"));
}

TEST(ResolveTexture, AbsoluteWindowsPathsByTailCaseInsensitive) {
  EXPECT_EQ(canon(resolve_texture("d:\\work\\MAPS\\wood.bmp", dir(), {})), canon(dir() + "/Maps/Wood.BMP"));
  EXPECT_EQ(canon(resolve_texture("\\\\base\\art\\SKIN.TGA", dir(), {})), canon(dir() + "/skin.tga"));
  EXPECT_EQ(canon(resolve_texture("//base/other/skin.tga", dir(), {})), canon(dir() + "/skin.tga"));
}

TEST(ResolveTexture, SearchFoldersAfterModelFolder) {
  EXPECT_EQ(canon(resolve_texture("c:\\x\\extra.PNG", dir(), {search()})), canon(search() + "/Extra.png"));
  EXPECT_TRUE(resolve_texture("c:\\x\\extra.PNG", dir(), {}).empty());
}

TEST(ResolveTexture, NeverOutsideTheFolders) {
  EXPECT_TRUE(resolve_texture("../outside.tga", dir(), {}).empty());
  EXPECT_TRUE(resolve_texture("Maps/../../outside.tga", dir(), {}).empty());
  EXPECT_TRUE(resolve_texture(test::fixture("scene/outside.tga"), dir(), {}).empty());
  EXPECT_TRUE(resolve_texture("None", dir(), {}).empty());
  EXPECT_TRUE(resolve_texture("", dir(), {}).empty());
  EXPECT_TRUE(resolve_texture("Maps", dir(), {}).empty());  // a folder is not a texture
  EXPECT_TRUE(resolve_texture("skin.tga", "", {}).empty());
}

}  // namespace
}  // namespace asekit
