#pragma once
// Shaders are plain .vert/.frag/.comp/.glsl files beside the C++ that drives them, embedded at build
// time (cmake/EmbedShaders.cmake). A ShaderLibrary resolves `#include "name.glsl"` lines (each file at
// most once per stage, like an include guard) and builds programs; variants are chosen by prepending
// #defines (Magnum's way), and constants that C++ and GLSL share are injected the same way (define()).
// Every file of a stage gets a GLSL source-string number in `#line` directives, and compiler logs are
// rewritten to name the file and line ("shading.glsl:12"). With ARLIGHT_SHADER_DUMP set to a folder,
// every stage built is also written there as compiled (for glslangValidator in the tests).

#include <map>
#include <span>
#include <string>
#include <vector>

#include "arlight/gpu/Gl.h"

namespace arlight::gpu {

/// A stage's text with its includes expanded, and the files its `#line` source-string numbers name.
struct ExpandedSource {
    std::string text;
    std::vector<std::string> files;  ///< files[i]: the file of source-string number i + 1 (0: the header)
};

/// Rewrites the source-string numbers of a compiler log (Mesa "3:12(5): error", NVIDIA "3(12) : error",
/// glslang "ERROR: 3:12:") to the names in `files` ("shading.glsl:12(5): error").
std::string nameFilesInLog(const std::string& log, const std::vector<std::string>& files);

/// One embedded file: its name and text.
struct EmbeddedShader {
    const char* name;
    const char* source;
};

class ShaderLibrary {
  public:
    /// A library holding the gpu module's shared files (fullscreen.vert: one triangle over the viewport;
    /// srgb.glsl: the sRGB transfer function).
    ShaderLibrary();
    /// Adds embedded files (later files with the same name replace earlier ones).
    void add(std::span<const EmbeddedShader> files);
    /// Injects `#define NAME VALUE` into every program built afterwards (constants shared with C++).
    void define(const std::string& name, const std::string& value);
    /// Injects `#define NAME VALUE` for an integer constant.
    void define(const std::string& name, int value) { define(name, std::to_string(value)); }
    /// The text of `name` with includes expanded and `#line` directives; throws Error if a file is missing.
    ExpandedSource expand(const std::string& name) const;
    /// expand(name).text.
    std::string source(const std::string& name) const { return expand(name).text; }
    /// Compiles and links a program from stage files (by extension: .vert, .frag, .comp), each prefixed
    /// with `#version 450 core`, the injected constants and the given defines ("NAME", "NAME VALUE" or
    /// "NAME=VALUE"). Throws Error with the compiler log, files and lines named, on failure.
    Program build(const std::vector<std::string>& stages, const std::vector<std::string>& defines = {}) const;

  private:
    void expandInto(const std::string& name, ExpandedSource& out, std::vector<std::string>& stack) const;
    std::map<std::string, std::string> mFiles;
    std::vector<std::pair<std::string, std::string>> mDefines;
};

}  // namespace arlight::gpu
