// The post chain on the GPU: metering, the bloom the settings ask for, glare, then the composite and the
// tone curve (post_final.frag). Each stage is its own file in gpu/ (PostPasses.h).
#include "arlight/post/GpuPost.h"

#include <algorithm>
#include <map>
#include <span>
#include <string>
#include <tuple>

#include "arlight/core/Error.h"
#include "arlight/gpu/Context.h"
#include "arlight/gpu/Gl.h"
#include "arlight/gpu/ShaderLibrary.h"
#include "gpu/PostPasses.h"

namespace arlight::gpu::embedded {
std::span<const EmbeddedShader> arlight_post_gpu();
}

namespace arlight::post {

namespace {

gpu::ShaderLibrary postShaders() {
    gpu::ShaderLibrary lib;
    lib.add(gpu::embedded::arlight_post_gpu());
    return lib;
}

// The composite (post_final.frag): the frame plus the bloom and glare, exposed and tone mapped; one
// variant per bloom mode, glare image or none (the glare added onto the paper bloom's image) and tone
// curve, each built when first used.
struct CompositeProgram {
    gpu::Program program;
    gpu::Uniform<float> bloomStrength, bloomWeight, bloomLevels, whiteOverride;
    CompositeProgram(const gpu::ShaderLibrary& lib, BloomMode bloom, bool glare, ToneOperator op)
        : program(lib.build({"fullscreen.vert", "post_final.frag"}, defines(bloom, glare, op))),
          bloomStrength(program.id(), "uBloomStrength"),
          bloomWeight(program.id(), "uBloomWeight"),
          bloomLevels(program.id(), "uBloomLevels"),
          whiteOverride(program.id(), "uWhiteOverride") {}
    static std::vector<std::string> defines(BloomMode bloom, bool glare, ToneOperator op) {
        std::vector<std::string> d{"TONE_OP " + std::to_string(static_cast<int>(op))};
        if (bloom == BloomMode::Paper) d.push_back("BLOOM_PAPER");
        if (bloom == BloomMode::Modern) d.push_back("BLOOM_MODERN");
        if (glare) d.push_back("GLARE");
        return d;
    }
};

}  // namespace

struct GpuPost::Impl {
    gpu::ShaderLibrary shaders = postShaders();
    gpupost::SharedPrograms common{shaders};
    gpupost::Metering metering{shaders};
    gpupost::PaperBloom paperBloom{shaders, common};
    gpupost::ModernBloom modernBloom{shaders};
    gpupost::Glare glare{shaders, common};
    std::map<std::tuple<BloomMode, bool, ToneOperator>, CompositeProgram> composites;
    gpupost::Targets targets;
    gpupost::Target result;
    gpu::VertexArray vao = gpu::createVertexArray();
    float brighten = 0.6f, darken = 0.25f;
    bool timing = false;
    gpu::GpuTimer timer;
    double ms = 0.0;
    void composite(const gpupost::Frame& f, const PostSettings& s);
};

GpuPost::GpuPost() : mImpl(std::make_unique<Impl>()) {}

GpuPost::~GpuPost() = default;

void GpuPost::setAdaptation(float brighten, float darken) {
    if (!(brighten > 0.0f) || !(darken > 0.0f)) throw Error("adaptation half-lives must be positive seconds");
    mImpl->brighten = brighten;
    mImpl->darken = darken;
}

void GpuPost::resetAdaptation() {
    mImpl->metering.reset();
}

void GpuPost::Impl::composite(const gpupost::Frame& f, const PostSettings& s) {
    if (result.width != f.width || result.height != f.height) result = gpupost::makeTarget(f.width, f.height);
    const auto key = std::make_tuple(s.bloom.mode, f.glare != 0, s.exposure.op);
    auto it = composites.find(key);
    if (it == composites.end())
        it = composites.try_emplace(key, shaders, s.bloom.mode, f.glare != 0, s.exposure.op).first;
    const CompositeProgram& c = it->second;
    c.bloomStrength.set(s.bloom.strength);
    c.bloomWeight.set(s.bloom.weight);
    c.bloomLevels.set(f.bloomLevels);
    c.whiteOverride.set(-1.0f);
    glBindTextureUnit(0, f.source);
    glBindTextureUnit(1, f.bloomA ? f.bloomA : f.source);
    glBindTextureUnit(3, f.glare ? f.glare : f.source);
    gpupost::draw(c.program.id(), result);
}

void GpuPost::process(unsigned source, int w, int h, const PostSettings& s, float dt, bool flipY) {
    Impl& m = *mImpl;
    if (w <= 0 || h <= 0) throw Error("post: empty frame");
    if (m.timing) m.timer.begin();
    glBindVertexArray(m.vao.id());
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    for (GLuint unit = 0; unit < 4; ++unit) glBindSampler(unit, m.common.linearClamp.id());
    gpupost::Frame f;
    f.source = source, f.width = w, f.height = h, f.flipY = flipY, f.targets = &m.targets;
    m.metering.run(f, s.exposure, dt, m.brighten, m.darken);
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, m.metering.state());  // (post_common.glsl: ExposureState)
    if (s.bloom.mode == BloomMode::Paper) m.paperBloom.run(f, s.bloom, s.glare);
    if (s.bloom.mode == BloomMode::Modern) m.modernBloom.run(f, s.bloom);
    if (s.glare.preset != GlarePreset::Off) m.glare.run(f, s.glare);
    m.composite(f, s);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glUseProgram(0);
    if (m.timing) {
        m.timer.end();
        m.ms = m.timer.milliseconds();
    }
    gpu::checkGlError("GpuPost::process");
}

unsigned GpuPost::resultTexture() const {
    return mImpl->result.texture.id();
}

ImageRGBA GpuPost::readResult() const {
    const gpupost::Target& r = mImpl->result;
    ImageRGBA img(r.width, r.height);
    glGetTextureImage(r.texture.id(), 0, GL_RGBA, GL_FLOAT,
                      static_cast<GLsizei>(img.size() * sizeof(glm::vec4)), img.data());
    return img;
}

Exposure GpuPost::readExposure() const {
    float v[8];
    glGetNamedBufferSubData(mImpl->metering.state(), 0, sizeof v, v);
    return Exposure{v[0], v[1]};
}

void GpuPost::setTiming(bool on) {
    mImpl->timing = on;
}
double GpuPost::lastMs() const {
    return mImpl->ms;
}

}  // namespace arlight::post
