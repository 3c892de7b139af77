#include "gl/shader_source.hpp"

#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "core/error.hpp"

namespace volray {

namespace {

// Includes each file once where that is certain, whatever #if it is first met in. A file
// included where no #if of the sources encloses it is "settled": later includes of it add
// nothing. An include inside an #if (or while the file is not yet settled) adds the file's
// text under an include guard, so that the GLSL preprocessor, which knows which branches
// are live, keeps exactly one copy; a file first met in a disabled branch is then still
// there where a later include needs it. (The guards do not count as #ifs: a guarded copy
// that is skipped had its file included before.)
struct Assembler {
  const ShaderFiles& files;
  ShaderSource out;
  std::map<std::string, int> index;  // path -> source-string number
  std::set<std::string> settled;
  std::set<std::string> open;  // being appended: an include of one of them is a cycle, skipped
  int depth = 0;               // #if nesting of the sources at the line being read

  static constexpr int kMaxIncludeDepth = 64;  // a bound on nesting (cycles are skipped)

  void append(const std::string& path, const Defines* defines, const std::string& from,
              int nesting) {
    if (nesting > kMaxIncludeDepth)
      throw Error(from, "includes nest deeper than " + std::to_string(kMaxIncludeDepth) +
                            " files (a cycle?)");
    auto text = files(path);
    if (!text) throw Error(from, "cannot find shader file \"" + path + "\"");
    auto [it, added] = index.emplace(path, int(out.files.size()));
    if (added) out.files.push_back(path);
    const int number = it->second;
    const bool guarded = !defines;
    if (guarded) {
      std::string guard = "VOLRAY_INCLUDED_" + std::to_string(number);
      out.text += "#ifndef " + guard + "\n#define " + guard + "\n";
      out.text += "#line 1 " + std::to_string(number) + "\n";
    }
    const bool unconditional = depth == 0;
    open.insert(path);
    std::istringstream in{std::string(*text)};
    std::string line;
    int lineNumber = 0;
    static const std::regex include(R"(^\s*#\s*include\s+\"([^\"]+)\"\s*$)");
    static const std::regex opens(R"(^\s*#\s*(if|ifdef|ifndef)\b.*)");
    static const std::regex closes(R"(^\s*#\s*endif\b.*)");
    while (std::getline(in, line)) {
      ++lineNumber;
      std::smatch m;
      if (defines && lineNumber == 1) {
        if (line.rfind("#version", 0) != 0)
          throw Error(path + ":1", "the entry file must start with #version");
        out.text += line + "\n";
        for (const auto& [name, value] : *defines)
          out.text += "#define " + name + " " + value + "\n";
        out.text += "#line 2 " + std::to_string(number) + "\n";
      } else if (std::regex_match(line, m, include)) {
        std::string child = m[1];
        if (!settled.count(child) && !open.count(child)) {
          append(child, nullptr, path + ":" + std::to_string(lineNumber), nesting + 1);
          if (depth == 0) settled.insert(child);
        }
        out.text += "#line " + std::to_string(lineNumber + 1) + " " + std::to_string(number) + "\n";
      } else {
        if (std::regex_match(line, opens)) ++depth;
        if (std::regex_match(line, closes)) --depth;
        out.text += line + "\n";
      }
    }
    open.erase(path);
    if (guarded) out.text += "#endif\n";
    if (unconditional) settled.insert(path);
  }
};

std::string compileLog(GLuint shader) {
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::string log(std::size_t(std::max(length, 1)), '\0');
  glGetShaderInfoLog(shader, length, nullptr, log.data());
  return log.c_str();
}

}  // namespace

ShaderSource assembleShader(const std::string& entry, const Defines& defines,
                            const ShaderFiles& files) {
  Assembler a{files, {}, {}, {}};
  a.append(entry, &defines, entry, 0);
  return a.out;
}

std::string mapShaderLog(const std::string& log, const std::vector<std::string>& files) {
  static const std::regex mesa(R"(^(\d+):(\d+)\((\d+)\): (.*)$)");
  static const std::regex nvidia(R"(^(\d+)\((\d+)\) : (.*)$)");
  std::istringstream in(log);
  std::string line, out;
  auto name = [&](const std::string& n) {
    std::size_t k = std::stoul(n);
    return k < files.size() ? files[k] : "source " + n;
  };
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, mesa))
      out += name(m[1]) + ":" + m[2].str() + ": " + m[4].str() + "\n";
    else if (std::regex_match(line, m, nvidia))
      out += name(m[1]) + ":" + m[2].str() + ": " + m[3].str() + "\n";
    else if (!line.empty())
      out += line + "\n";
  }
  return out;
}

namespace {

gl::Program link(std::initializer_list<const gl::Shader*> shaders, const ShaderSource& main) {
  gl::Program program(glCreateProgram());
  for (const gl::Shader* s : shaders) glAttachShader(program.id(), s->id());
  glLinkProgram(program.id());
  GLint ok = 0;
  glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetProgramiv(program.id(), GL_INFO_LOG_LENGTH, &length);
    std::string log(std::size_t(std::max(length, 1)), '\0');
    glGetProgramInfoLog(program.id(), length, nullptr, log.data());
    throw Error(main.files.front(), "does not link:\n" + mapShaderLog(log.c_str(), main.files));
  }
  return program;
}

}  // namespace

gl::Shader compileShader(GLenum stage, const ShaderSource& source) {
  gl::Shader shader(glCreateShader(stage));
  const char* text = source.text.c_str();
  glShaderSource(shader.id(), 1, &text, nullptr);
  glCompileShader(shader.id());
  GLint ok = 0;
  glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
  if (!ok)
    throw Error(source.files.front(),
                "does not compile:\n" + mapShaderLog(compileLog(shader.id()), source.files));
  return shader;
}

gl::Program compileProgram(const ShaderSource& vertex, const ShaderSource& fragment) {
  gl::Shader vs = compileShader(GL_VERTEX_SHADER, vertex);
  gl::Shader fs = compileShader(GL_FRAGMENT_SHADER, fragment);
  return link({&vs, &fs}, fragment);
}

gl::Program compileComputeProgram(const ShaderSource& compute) {
  gl::Shader cs = compileShader(GL_COMPUTE_SHADER, compute);
  return link({&cs}, compute);
}

}  // namespace volray
