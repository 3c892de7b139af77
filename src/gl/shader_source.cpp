#include "gl/shader_source.hpp"

#include <regex>
#include <set>
#include <sstream>

#include "core/error.hpp"

namespace volray {

namespace {

struct Assembler {
  const ShaderFiles& files;
  ShaderSource out;
  std::set<std::string> included;

  void append(const std::string& path, const Defines* defines, const std::string& from) {
    auto text = files(path);
    if (!text) throw Error(from, "cannot find shader file \"" + path + "\"");
    int index = int(out.files.size());
    out.files.push_back(path);
    included.insert(path);
    if (!defines) out.text += "#line 1 " + std::to_string(index) + "\n";
    std::istringstream in{std::string(*text)};
    std::string line;
    int number = 0;
    static const std::regex include(R"(^\s*#\s*include\s+\"([^\"]+)\"\s*$)");
    while (std::getline(in, line)) {
      ++number;
      std::smatch m;
      if (defines && number == 1) {
        if (line.rfind("#version", 0) != 0)
          throw Error(path + ":1", "the entry file must start with #version");
        out.text += line + "\n";
        for (const auto& [name, value] : *defines)
          out.text += "#define " + name + " " + value + "\n";
        out.text += "#line 2 " + std::to_string(index) + "\n";
      } else if (std::regex_match(line, m, include)) {
        std::string child = m[1];
        if (!included.count(child)) append(child, nullptr, path + ":" + std::to_string(number));
        out.text += "#line " + std::to_string(number + 1) + " " + std::to_string(index) + "\n";
      } else {
        out.text += line + "\n";
      }
    }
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
  Assembler a{files, {}, {}};
  a.append(entry, &defines, entry);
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
