#include "arlight/sh/GpuProjection.h"

#include <algorithm>
#include <span>

#include "arlight/core/Error.h"
#include "arlight/gpu/Context.h"
#include "arlight/gpu/Gl.h"
#include "arlight/gpu/ShaderLibrary.h"

namespace arlight::gpu::embedded {
std::span<const EmbeddedShader> arlight_envmap_gpu();
std::span<const EmbeddedShader> arlight_sh_gpu();
}  // namespace arlight::gpu::embedded

namespace arlight::sh {

namespace {
// Bindings of the two programs (injected into the shaders).
constexpr int UNIT_ENV = 0, SSBO_PARTIALS = 0, SSBO_COEFFS = 1;
constexpr int kMaxGroups = 128;  // partial sums of the first pass

// Pass 1: partial sums per work group.
struct ProjectProgram {
    gpu::Program program;
    gpu::Uniform<int> count, n;
    ProjectProgram(const gpu::ShaderLibrary& lib, bool uniform)
        : program(lib.build({"sh_project.comp"},
                            uniform ? std::vector<std::string>{"UNIFORM"} : std::vector<std::string>{})),
          count(program.id(), "uCount"),
          n(program.id(), "uN") {}
};

// Pass 2: the sums reduced, convolved, windowed and blended into the coefficient buffer.
struct ReduceProgram {
    gpu::Program program;
    gpu::Uniform<int> groups;
    gpu::Uniform<float> window, blend;
    gpu::Uniform<glm::vec3> offset;
    explicit ReduceProgram(const gpu::ShaderLibrary& lib)
        : program(lib.build({"sh_reduce.comp"})),
          groups(program.id(), "uGroups"),
          window(program.id(), "uWindow"),
          blend(program.id(), "uBlend"),
          offset(program.id(), "uOffset") {}
};

gpu::ShaderLibrary library() {
    gpu::ShaderLibrary lib;
    lib.add(gpu::embedded::arlight_envmap_gpu());
    lib.add(gpu::embedded::arlight_sh_gpu());
    lib.define("SH_UNIT_ENV", UNIT_ENV);
    lib.define("SH_SSBO_PARTIALS", SSBO_PARTIALS);
    lib.define("SH_SSBO_COEFFS", SSBO_COEFFS);
    return lib;
}
}  // namespace

struct GpuProjection::Impl {
    gpu::ShaderLibrary shaders = library();
    ProjectProgram exact{shaders, false}, uniform{shaders, true};
    ReduceProgram reduce{shaders};
    gpu::Buffer partials = gpu::createBuffer(sizeof(float) * 4 * 9 * kMaxGroups, nullptr, 0);
    gpu::Buffer coeffs = gpu::createBuffer(sizeof(float) * 4 * 18, nullptr, GL_DYNAMIC_STORAGE_BIT);
};

GpuProjection::GpuProjection() : mImpl(std::make_unique<Impl>()) {
    gpu::checkGlError("sh::GpuProjection setup");
}

GpuProjection::~GpuProjection() = default;

void GpuProjection::project(unsigned texture, int width, int height, GpuMethod method, int uniformN,
                            const ShCoeffs& offset, glm::vec3 window, float blend) {
    Impl& m = *mImpl;
    if (uniformN < 1) throw Error("SH uniform sampling needs N >= 1");
    const bool isUniform = method == GpuMethod::Uniform;
    const ProjectProgram& p = isUniform ? m.uniform : m.exact;
    const int count = isUniform ? uniformN * uniformN : width * height;
    // Enough groups to fill the GPU, few enough for a cheap second pass.
    const int groups = std::clamp((count + 1023) / 1024, 1, kMaxGroups);
    glUseProgram(p.program.id());
    p.count.set(count);
    p.n.set(isUniform ? uniformN : width);
    glBindTextureUnit(UNIT_ENV, texture);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, SSBO_PARTIALS, m.partials.id());
    glDispatchCompute(static_cast<GLuint>(groups), 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    glUseProgram(m.reduce.program.id());
    m.reduce.groups.set(groups);
    const float w[3] = {window.x, window.y, window.z};
    m.reduce.window.set(std::span<const float>(w));
    m.reduce.blend.set(blend);
    m.reduce.offset.set(std::span<const glm::vec3>(offset));
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, SSBO_COEFFS, m.coeffs.id());
    glDispatchCompute(1, 1, 1);
    // (The renderer reads the coefficients as a uniform block.)
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT | GL_UNIFORM_BARRIER_BIT);
}

unsigned GpuProjection::coefficientBuffer() const {
    return mImpl->coeffs.id();
}

void GpuProjection::read(ShCoeffs& radiance, ShCoeffs& irradiance) const {
    float raw[18 * 4];
    glGetNamedBufferSubData(mImpl->coeffs.id(), 0, sizeof raw, raw);
    for (int i = 0; i < 9; ++i) {
        radiance[static_cast<std::size_t>(i)] = glm::vec3(raw[4 * i], raw[4 * i + 1], raw[4 * i + 2]);
        irradiance[static_cast<std::size_t>(i)] =
            glm::vec3(raw[36 + 4 * i], raw[36 + 4 * i + 1], raw[36 + 4 * i + 2]);
    }
}

}  // namespace arlight::sh
