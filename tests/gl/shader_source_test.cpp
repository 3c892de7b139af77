#include "gl/shader_source.hpp"

#include <gtest/gtest.h>

#include <map>

#include "core/error.hpp"
#include "render/shader_variant.hpp"

namespace volray {
namespace {

const std::map<std::string, std::string> kFiles = {
    {"main.frag",
     "#version 450 core\n#include \"lib/a.glsl\"\n#include \"lib/b.glsl\"\nvoid main() {}\n"},
    {"lib/a.glsl", "float a() { return 1.0; }\n"},
    {"lib/b.glsl", "#include \"lib/a.glsl\"\nfloat b() { return a(); }\n"},
};

std::optional<std::string_view> files(const std::string& path) {
  auto it = kFiles.find(path);
  if (it == kFiles.end()) return std::nullopt;
  return it->second;
}

TEST(ShaderSource, IncludesOnceAndPutsDefinesAfterVersion) {
  ShaderSource s = assembleShader("main.frag", {{"BLEND", "1"}}, files);
  EXPECT_EQ(s.files, (std::vector<std::string>{"main.frag", "lib/a.glsl", "lib/b.glsl"}));
  EXPECT_EQ(s.text.rfind("#version 450 core\n#define BLEND 1\n#line 2 0\n", 0), 0u) << s.text;
  // a.glsl appears once although b.glsl includes it too.
  EXPECT_EQ(s.text.find("float a()"), s.text.rfind("float a()"));
  EXPECT_NE(s.text.find("#line 1 1\nfloat a()"), std::string::npos) << s.text;
  EXPECT_NE(s.text.find("#line 2 2\nfloat b()"), std::string::npos) << s.text;
}

// A file first met inside an #if is not lost where a later include needs it: each include
// that is not certain adds the file under an include guard, and the GLSL preprocessor keeps
// one copy. Once a file is included outside every #if, later includes add nothing.
TEST(ShaderSource, IncludeOnceDoesNotDependOnTheOrderOfIfs) {
  const std::map<std::string, std::string> sources = {
      {"main.frag",
       "#version 450 core\n#if FEATURE\n#include \"lib/a.glsl\"\n#endif\n"
       "#include \"lib/b.glsl\"\n#if OTHER\n#include \"lib/a.glsl\"\n#endif\nvoid main() {}\n"},
      {"lib/a.glsl", "float a() { return 1.0; }\n"},
      {"lib/b.glsl", "#include \"lib/a.glsl\"\nfloat b() { return a(); }\n"},
  };
  auto lookup = [&](const std::string& path) -> std::optional<std::string_view> {
    auto it = sources.find(path);
    if (it == sources.end()) return std::nullopt;
    return it->second;
  };
  ShaderSource s = assembleShader("main.frag", {{"FEATURE", "0"}}, lookup);
  EXPECT_EQ(s.files, (std::vector<std::string>{"main.frag", "lib/a.glsl", "lib/b.glsl"}));
  // a.glsl twice (inside FEATURE, and for b.glsl, which needs it), each copy guarded; not a
  // third time inside OTHER, as b.glsl's copy was certain.
  std::size_t count = 0;
  for (std::size_t at = s.text.find("float a()"); at != std::string::npos;
       at = s.text.find("float a()", at + 1))
    ++count;
  EXPECT_EQ(count, 2u) << s.text;
  const std::string guarded =
      "#ifndef VOLRAY_INCLUDED_1\n#define VOLRAY_INCLUDED_1\n#line 1 1\nfloat a()";
  EXPECT_NE(s.text.find(guarded), std::string::npos) << s.text;
  EXPECT_NE(s.text.rfind(guarded), s.text.find(guarded)) << s.text;
}

// Files that include each other: the include that closes the cycle adds nothing (the
// file is being added already), as an include of a settled file does.
TEST(ShaderSource, ACycleOfIncludesAddsEachFileOnce) {
  const std::map<std::string, std::string> sources = {
      {"main.frag", "#version 450 core\n#include \"lib/a.glsl\"\nvoid main() {}\n"},
      {"lib/a.glsl", "#include \"lib/b.glsl\"\nfloat a() { return 1.0; }\n"},
      {"lib/b.glsl", "#include \"lib/a.glsl\"\nfloat b() { return 2.0; }\n"},
  };
  auto lookup = [&](const std::string& path) -> std::optional<std::string_view> {
    auto it = sources.find(path);
    if (it == sources.end()) return std::nullopt;
    return it->second;
  };
  ShaderSource s = assembleShader("main.frag", {}, lookup);
  EXPECT_EQ(s.text.find("float a()"), s.text.rfind("float a()")) << s.text;
  EXPECT_EQ(s.text.find("float b()"), s.text.rfind("float b()")) << s.text;
  EXPECT_NE(s.text.find("float b()"), std::string::npos);
}

TEST(ShaderSource, MissingIncludeNamesTheIncludingLine) {
  auto missing = [](const std::string& p) -> std::optional<std::string_view> {
    if (p == "x.frag") return std::string_view("#version 450 core\n\n#include \"lib/nope.glsl\"\n");
    return std::nullopt;
  };
  try {
    assembleShader("x.frag", {}, missing);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "x.frag:3: cannot find shader file \"lib/nope.glsl\"");
  }
}

TEST(ShaderSource, MapsMesaAndNvidiaLogsToFileAndLine) {
  std::vector<std::string> names = {"raycast.frag", "lib/classify.glsl"};
  EXPECT_EQ(mapShaderLog("1:42(7): error: `x' undeclared\n", names),
            "lib/classify.glsl:42: error: `x' undeclared\n");
  EXPECT_EQ(mapShaderLog("0(12) : error C1008: undefined variable \"y\"\n", names),
            "raycast.frag:12: error C1008: undefined variable \"y\"\n");
}

}  // namespace
}  // namespace volray
