// Shader loading and the GL context: a shader folder missing a file is an InputError naming
// it; #include lines are expanded; the source-tree shaders give the same image as the
// embedded ones; llvmpipe is used.
#include <gtest/gtest.h>

#include <filesystem>

#include <fstream>

#include "render/shader_source.h"
#include "render/splat_renderer.h"
#include "render_test_util.h"
#include "tests/test_paths.h"
#include "util/error.h"

namespace pba {
namespace {

namespace fs = std::filesystem;

TEST(RenderShaders, MissingShaderFileIsInputErrorNamingIt) {
  const fs::path dir = fs::temp_directory_path() / "pba_render_missing_shader";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& e : fs::directory_iterator(fs::path(PBA_SOURCE_DIR) / "shaders"))
    if (e.path().filename() != "shade.frag.glsl")
      fs::copy_file(e.path(), dir / e.path().filename());
  RenderSettings settings;
  settings.width = 32;
  settings.height = 32;
  settings.shader_dir = dir.string();
  try {
    SplatRenderer renderer(settings);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shade.frag.glsl"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(RenderShaders, SourceTreeShadersMatchEmbedded) {
  RenderSettings settings;
  settings.width = 64;
  settings.height = 48;
  const SplatFrame frame = test::fibonacci_sphere(800, {0, 1, 0}, 0.8f, {0.3f, 0.6f, 0.3f});
  Camera camera;
  camera.position = {0, 2, 5};
  camera.target = {0, 0.8f, 0};
  SplatRenderer embedded(settings);
  settings.shader_dir = std::string(PBA_SOURCE_DIR) + "/shaders";
  SplatRenderer from_disk(settings);
  EXPECT_EQ(embedded.render(frame, camera).rgba, from_disk.render(frame, camera).rgba);
}

TEST(RenderShaders, IncludeLinesAreReplacedByTheNamedFilesInPlace) {
  const fs::path dir = fs::temp_directory_path() / "pba_render_shader_includes";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto write = [&](const char* name, const char* text) { std::ofstream(dir / name) << text; };
  write("main.glsl", "#version 450 core\n#include \"a.glsl\"\nvoid main() {}\n");
  write("a.glsl", "float a;\n#include \"b.glsl\"\nfloat c;");  // no final newline
  write("b.glsl", "float b;\n");
  EXPECT_EQ(shader_source(dir.string(), "main.glsl"),
            "#version 450 core\nfloat a;\nfloat b;\nfloat c;\nvoid main() {}\n");
  write("main.glsl", "#include \"missing.glsl\"\n");
  try {
    shader_source(dir.string(), "main.glsl");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.glsl"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(RenderContext, DescriptionNamesLlvmpipe) {
  RenderSettings settings;
  settings.width = 8;
  settings.height = 8;
  SplatRenderer renderer(settings);
  const std::string d = renderer.gl_description();
  EXPECT_NE(d.find("llvmpipe"), std::string::npos) << d;
  EXPECT_NE(d.find("4.5"), std::string::npos) << d;
}

}  // namespace
}  // namespace pba
