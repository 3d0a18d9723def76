#include <gtest/gtest.h>

#include "arlight/core/Error.h"
#include "arlight/gpu/Context.h"
#include "arlight/gpu/ShaderLibrary.h"

using namespace arlight;
using namespace arlight::gpu;

TEST(Gpu, HeadlessContextIsCore45) {
    auto ctx = HeadlessContext::create();
    EXPECT_FALSE(ctx->platform().empty());
    EXPECT_FALSE(ctx->renderer().empty());
    GLint major = 0, minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    EXPECT_GE(major * 10 + minor, 45);
    std::printf("  EGL platform: %s, renderer: %s\n", ctx->platform().c_str(), ctx->renderer().c_str());
}

TEST(Gpu, DebugOutputReportsErrors) {
    auto ctx = HeadlessContext::create();
    glBindTexture(0xDEAD, 1);  // invalid enum
    glGetError();
    EXPECT_FALSE(ctx->takeDebugErrors().empty());
    EXPECT_TRUE(ctx->takeDebugErrors().empty());
}

TEST(Gpu, ComputeShaderWithIncludeRunsAndReadsBack) {
    auto ctx = HeadlessContext::create();
    static const EmbeddedShader files[] = {
        {"twice.glsl", "float twice(float x) { return 2.0 * x; }\n"},
        {"fill.comp",
         "#include \"twice.glsl\"\nlayout(local_size_x = 64) in;\nlayout(std430, binding = 0) buffer B { "
         "float v[]; };\n"
         "void main() { v[gl_GlobalInvocationID.x] = twice(float(gl_GlobalInvocationID.x)) + OFFSET; }\n"},
        {"broken.comp", "layout(local_size_x = 1) in; void main() { undefined(); }\n"}};
    ShaderLibrary lib;
    lib.add(files);
    Program p = lib.build({"fill.comp"}, {"OFFSET=1.0"});
    Buffer buf = createBuffer(256 * sizeof(float), nullptr, GL_DYNAMIC_STORAGE_BIT | GL_MAP_READ_BIT);
    glUseProgram(p.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, buf.id());
    GpuTimer timer;
    timer.begin();
    glDispatchCompute(4, 1, 1);
    timer.end();
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    std::vector<float> out(256);
    glGetNamedBufferSubData(buf.id(), 0, 256 * sizeof(float), out.data());
    for (int i = 0; i < 256; ++i)
        EXPECT_EQ(out[static_cast<std::size_t>(i)], 2.0f * static_cast<float>(i) + 1.0f);
    EXPECT_GE(timer.milliseconds(), 0.0);
    EXPECT_TRUE(ctx->takeDebugErrors().empty());
    EXPECT_THROW(lib.build({"broken.comp"}), Error);
    EXPECT_THROW(lib.build({"missing.comp"}), Error);
    ctx->takeDebugErrors();
}

TEST(Gpu, CompileErrorsNameTheIncludedFileAndLine) {
    auto ctx = HeadlessContext::create();
    // The error is on line 3 of bad.glsl, which main.frag includes after a file that is itself included
    // twice (the guard pastes it once, or `one()` would be defined twice).
    static const EmbeddedShader files[] = {
        {"one.glsl", "float one() { return 1.0; }\n"},
        {"ok.glsl", "#include \"one.glsl\"\nfloat two() { return one() + one(); }\n"},
        {"bad.glsl", "float three() {\n    return 3.0;\n}\nfloat broken() { return undefinedName; }\n"},
        {"main.frag",
         "#include \"one.glsl\"\n#include \"ok.glsl\"\nout vec4 c;\n#include \"bad.glsl\"\n"
         "void main() { c = vec4(two() + broken()); }\n"},
        {"good.frag",
         "#include \"one.glsl\"\n#include \"ok.glsl\"\nout vec4 c;\nvoid main() { c = vec4(two() + SHARED); "
         "}\n"}};
    ShaderLibrary lib;
    lib.add(files);
    lib.define("SHARED", 4);
    EXPECT_NO_THROW(lib.build({"fullscreen.vert", "good.frag"}));
    try {
        lib.build({"fullscreen.vert", "main.frag"});
        FAIL() << "an undefined name compiled";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("bad.glsl:4"), std::string::npos) << what;
    }
    const ExpandedSource expanded = lib.expand("main.frag");
    EXPECT_EQ(expanded.files, (std::vector<std::string>{"main.frag", "one.glsl", "ok.glsl", "bad.glsl"}));
    ctx->takeDebugErrors();
}

TEST(Gpu, IncludeErrorsNameTheIncluder) {
    static const EmbeddedShader files[] = {{"loop.glsl", "#include \"loop.glsl\"\n"},
                                           {"gone.frag", "#include \"nowhere.glsl\"\n"}};
    ShaderLibrary lib;
    lib.add(files);
    EXPECT_THROW(lib.expand("loop.glsl"), Error);
    try {
        lib.expand("gone.frag");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("included by 'gone.frag'"), std::string::npos) << e.what();
    }
}

TEST(Gpu, CompilerLogsOfEachVendorGetFileNames) {
    const std::vector<std::string> files = {"mesh.frag", "shading.glsl"};
    EXPECT_EQ(nameFilesInLog("2:12(5): error: `x' undeclared\n", files),
              "shading.glsl:12(5): error: `x' undeclared\n");
    EXPECT_EQ(nameFilesInLog("2(12) : error C1008: undefined variable\n", files),
              "shading.glsl(12) : error C1008: undefined variable\n");
    EXPECT_EQ(nameFilesInLog("ERROR: 1:7: 'y' : undeclared identifier\n", files),
              "ERROR: mesh.frag:7: 'y' : undeclared identifier\n");
    // Source string 0 (the injected header) and text without a location stay as they are.
    EXPECT_EQ(nameFilesInLog("0:1(1): error: x\nlink failed\n", files), "0:1(1): error: x\nlink failed\n");
}

// The EGL device platform is the one an NVIDIA machine takes (no surfaceless platform there); Mesa offers a
// software device too, so the same path runs here and draws the same thing.
TEST(Gpu, EglDevicePlatformGivesTheSameCore45Context) {
    auto ctx = HeadlessContext::create(true, "device");
    EXPECT_EQ(ctx->platform(), "device");
    GLint major = 0, minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    EXPECT_GE(major * 10 + minor, 45);
    std::printf("  EGL device platform renderer: %s\n", ctx->renderer().c_str());
    EXPECT_THROW(HeadlessContext::create(true, "wayland"), Error);
}

TEST(Gpu, TypedUniformsSetByTheirCachedLocation) {
    auto ctx = HeadlessContext::create();
    static const EmbeddedShader files[] = {
        {"scale.comp",
         "layout(local_size_x = 4) in;\nlayout(std430, binding = 0) buffer B { float v[]; };\nuniform float "
         "uScale;\n"
         "uniform vec2 uPair[2];\nvoid main() { uint i = gl_GlobalInvocationID.x; v[i] = uScale * uPair[i / "
         "2u][i % 2u]; }\n"}};
    ShaderLibrary lib;
    lib.add(files);
    Program p = lib.build({"scale.comp"});
    const Uniform<float> scale(p.id(), "uScale");
    const Uniform<glm::vec2> pair(p.id(), "uPair");
    const Uniform<float> removed(p.id(), "uNotInTheShader");
    EXPECT_TRUE(scale.active());
    EXPECT_FALSE(removed.active());
    scale.set(3.0f);
    const glm::vec2 values[2] = {{1.0f, 2.0f}, {3.0f, 4.0f}};
    pair.set(std::span<const glm::vec2>(values));
    removed.set(1.0f);  // a uniform the linker removed sets nothing, and no GL error
    Buffer buf = createBuffer(4 * sizeof(float), nullptr, GL_DYNAMIC_STORAGE_BIT);
    glUseProgram(p.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, buf.id());
    glDispatchCompute(1, 1, 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    float out[4] = {};
    glGetNamedBufferSubData(buf.id(), 0, sizeof out, out);
    EXPECT_EQ(out[0], 3.0f);
    EXPECT_EQ(out[3], 12.0f);
    EXPECT_TRUE(ctx->takeDebugErrors().empty());
}
