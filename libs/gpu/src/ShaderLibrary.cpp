#include "arlight/gpu/ShaderLibrary.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "arlight/core/Error.h"
#include "arlight/gpu/Gl.h"

namespace arlight::gpu {

namespace embedded {
std::span<const EmbeddedShader> arlight_gpu();
}

namespace {

// Reads the decimal number at s[pos], advancing pos; false when there is none.
bool readNumber(const std::string& s, std::size_t& pos, std::size_t& value) {
    const std::size_t start = pos;
    value = 0;
    while (pos < s.size() && std::isdigit(static_cast<unsigned char>(s[pos])))
        value = value * 10 + static_cast<std::size_t>(s[pos++] - '0');
    return pos > start;
}

// Writes a built stage's text to ARLIGHT_SHADER_DUMP (named by stage and a hash of the text), if set.
void dumpStage(const std::string& name, const std::string& text) {
    const char* dir = std::getenv("ARLIGHT_SHADER_DUMP");
    if (!dir || !*dir) return;
    std::filesystem::create_directories(dir);
    const std::filesystem::path path =
        std::filesystem::path(dir) / (std::filesystem::path(name).stem().string() + "-" +
                                      std::to_string(std::hash<std::string>{}(text) % 1000000007u) +
                                      std::filesystem::path(name).extension().string());
    std::ofstream(path) << text;
}

}  // namespace

std::string nameFilesInLog(const std::string& log, const std::vector<std::string>& files) {
    std::istringstream in(log);
    std::string line, out;
    while (std::getline(in, line)) {
        // The source-string number sits at the line's start, or after glslang's "ERROR: "/"WARNING: ".
        std::size_t pos = 0;
        for (const char* prefix : {"ERROR: ", "WARNING: "})
            if (line.rfind(prefix, 0) == 0) pos = std::string(prefix).size();
        std::size_t end = pos, number = 0, lineNo = 0;
        if (readNumber(line, end, number) && end < line.size() && (line[end] == ':' || line[end] == '(')) {
            std::size_t after = end + 1;
            if (readNumber(line, after, lineNo) && number >= 1 && number <= files.size())
                line = line.substr(0, pos) + files[number - 1] + line.substr(end);
        }
        out += line + '\n';
    }
    return out;
}

ShaderLibrary::ShaderLibrary() {
    add(embedded::arlight_gpu());
}

void ShaderLibrary::add(std::span<const EmbeddedShader> files) {
    for (const EmbeddedShader& f : files) mFiles[f.name] = f.source;
}

void ShaderLibrary::define(const std::string& name, const std::string& value) {
    auto it = std::find_if(mDefines.begin(), mDefines.end(), [&](const auto& d) { return d.first == name; });
    if (it != mDefines.end())
        it->second = value;
    else
        mDefines.emplace_back(name, value);
}

void ShaderLibrary::expandInto(const std::string& name, ExpandedSource& out,
                               std::vector<std::string>& stack) const {
    auto it = mFiles.find(name);
    if (it == mFiles.end())
        throw Error("shader '" + name + "' is not embedded" +
                    (stack.empty() ? std::string() : " (included by '" + stack.back() + "')"));
    if (std::find(stack.begin(), stack.end(), name) != stack.end())
        throw Error("shader '" + name + "' includes itself (through '" + stack.back() + "')");
    // An include guard: a file already in this stage is not pasted again.
    if (std::find(out.files.begin(), out.files.end(), name) != out.files.end()) return;
    out.files.push_back(name);
    const std::string id = std::to_string(out.files.size());
    stack.push_back(name);
    std::istringstream in(it->second);
    std::string line;
    out.text += "#line 1 " + id + "\n";
    for (int number = 1; std::getline(in, line); ++number) {
        if (line.rfind("#include \"", 0) == 0) {
            const auto end = line.find('"', 10);
            if (end == std::string::npos) throw Error("shader '" + name + "': unterminated #include");
            expandInto(line.substr(10, end - 10), out, stack);
            out.text += "#line " + std::to_string(number + 1) + " " + id + "\n";
        } else {
            out.text += line + '\n';
        }
    }
    stack.pop_back();
}

ExpandedSource ShaderLibrary::expand(const std::string& name) const {
    ExpandedSource out;
    std::vector<std::string> stack;
    expandInto(name, out, stack);
    return out;
}

Program ShaderLibrary::build(const std::vector<std::string>& stages,
                             const std::vector<std::string>& defines) const {
    std::string header = "#version 450 core\n";
    for (const auto& [name, value] : mDefines) header += "#define " + name + " " + value + "\n";
    for (const std::string& d : defines) {
        std::string def = d;
        const auto eq = def.find('=');
        if (eq != std::string::npos) def[eq] = ' ';
        header += "#define " + def + "\n";
    }
    Program program(glCreateProgram());
    std::vector<GLuint> shaders;
    for (const std::string& name : stages) {
        GLenum type = 0;
        if (name.ends_with(".vert"))
            type = GL_VERTEX_SHADER;
        else if (name.ends_with(".frag"))
            type = GL_FRAGMENT_SHADER;
        else if (name.ends_with(".comp"))
            type = GL_COMPUTE_SHADER;
        else
            throw Error("shader '" + name + "': unknown stage");
        const ExpandedSource expanded = expand(name);
        const std::string text = header + expanded.text;
        dumpStage(name, text);
        const GLuint s = glCreateShader(type);
        const char* ptr = text.c_str();
        glShaderSource(s, 1, &ptr, nullptr);
        glCompileShader(s);
        GLint ok = 0;
        glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
        if (!ok) {
            char log[4096];
            glGetShaderInfoLog(s, sizeof log, nullptr, log);
            glDeleteShader(s);
            for (GLuint t : shaders) glDeleteShader(t);
            throw Error("shader '" + name + "' does not compile: " + nameFilesInLog(log, expanded.files));
        }
        glAttachShader(program.id(), s);
        shaders.push_back(s);
    }
    glLinkProgram(program.id());
    for (GLuint s : shaders) glDeleteShader(s);
    GLint ok = 0;
    glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[4096];
        glGetProgramInfoLog(program.id(), sizeof log, nullptr, log);
        throw Error("program (" + stages.front() + ", ...) does not link: " + log);
    }
    return program;
}

}  // namespace arlight::gpu
