// Texture resolution (asekit/import/resolve.h) on the fixtures in tests/fixtures/scene.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "asekit/import/resolve.h"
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

// A scratch folder: model/ (with a file symlink and a folder symlink that lead
// out, and one that stays inside), model2/ (a sibling whose name extends
// model's), outside/.
struct SymlinkTree {
  std::filesystem::path root, model, outside;
  SymlinkTree() {
    namespace fs = std::filesystem;
    root = fs::temp_directory_path() / ("asekit_resolve_" + std::to_string(::getpid()));
    fs::remove_all(root);
    model = root / "model";
    outside = root / "outside";
    fs::create_directories(model / "maps");
    fs::create_directories(outside / "deep");
    fs::create_directories(root / "model2");
    for (const fs::path& p : {outside / "secret.tga", outside / "deep" / "deep.tga", model / "maps" / "in.tga",
                              root / "model2" / "sib.tga"})
      std::ofstream(p) << "x";
    fs::create_symlink(outside / "secret.tga", model / "secret.tga");
    fs::create_directory_symlink(outside / "deep", model / "deep");
    fs::create_symlink(model / "maps" / "in.tga", model / "alias.tga");
  }
  ~SymlinkTree() { std::filesystem::remove_all(root); }
};

TEST(ResolveTexture, SymlinksLeadingOutAreRefused) {
  SymlinkTree t;
  std::string refused;
  EXPECT_TRUE(resolve_texture("secret.tga", t.model.string(), {}, &refused).empty());
  EXPECT_EQ(refused, (t.model / "secret.tga").string());
  refused.clear();
  EXPECT_TRUE(resolve_texture("deep/deep.tga", t.model.string(), {}, &refused).empty());
  EXPECT_FALSE(refused.empty());
  EXPECT_TRUE(resolve_texture("c:\\art\\DEEP\\deep.tga", t.model.string(), {}).empty());
  // A symlink that stays inside is fine.
  EXPECT_EQ(resolve_texture("alias.tga", t.model.string(), {}), (t.model / "alias.tga").string());
  // The outside folder named as a search folder admits its own files.
  EXPECT_FALSE(resolve_texture("secret.tga", t.model.string(), {t.outside.string()}).empty());
}

TEST(InsideFolders, CanonicalComponentsNotStringPrefixes) {
  SymlinkTree t;
  const std::string model = t.model.string();
  EXPECT_TRUE(inside_folders((t.model / "maps" / "in.tga").string(), {model}));
  EXPECT_TRUE(inside_folders((t.model / "maps" / ".." / "maps" / "in.tga").string(), {model}));
  EXPECT_FALSE(inside_folders((t.root / "model2" / "sib.tga").string(), {model}));  // "/model" ⊄ "/model2"
  EXPECT_FALSE(inside_folders((t.model / "secret.tga").string(), {model}));
  EXPECT_FALSE(inside_folders((t.model / "deep" / "deep.tga").string(), {model}));
  EXPECT_TRUE(inside_folders((t.model / "deep" / "deep.tga").string(), {model, t.outside.string()}));
  EXPECT_FALSE(inside_folders((t.model / "maps").string(), {model}));  // a folder is not a file
  // A folder that cannot be resolved admits nothing (was: everything).
  EXPECT_FALSE(inside_folders((t.model / "maps" / "in.tga").string(), {(t.root / "missing").string()}));
  EXPECT_FALSE(inside_folders((t.model / "maps" / "in.tga").string(), {}));
  EXPECT_FALSE(inside_folders((t.model / "missing.tga").string(), {model}));
}

}  // namespace
}  // namespace asekit
