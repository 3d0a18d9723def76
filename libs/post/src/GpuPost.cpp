#include "arlight/post/GpuPost.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "arlight/core/Error.h"
#include "arlight/gpu/Context.h"
#include "arlight/gpu/Gl.h"
#include "arlight/gpu/ShaderLibrary.h"

namespace arlight::gpu::embedded {
std::span<const EmbeddedShader> arlight_post_gpu();
}

namespace arlight::post {

using gpu::setUniform;

namespace {

// An RGBA16F render target.
struct Target {
    gpu::Texture texture;
    gpu::Framebuffer fbo;
    int width = 0, height = 0;
};

Target makeTarget(int w, int h) {
    Target t;
    t.width = w;
    t.height = h;
    t.texture = gpu::createTexture(GL_TEXTURE_2D);
    glTextureStorage2D(t.texture.id(), 1, GL_RGBA16F, w, h);
    glTextureParameteri(t.texture.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(t.texture.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    t.fbo = gpu::createFramebuffer();
    glNamedFramebufferTexture(t.fbo.id(), GL_COLOR_ATTACHMENT0, t.texture.id(), 0);
    gpu::checkFramebuffer(t.fbo.id(), "post target");
    return t;
}

int half(int v) {
    return (v + 1) / 2;
}

constexpr int METER_GROUPS_MAX = 64;
constexpr int MAX_STREAKS = 8;
constexpr float GLARE_KNEE = 0.5f;  // the glare bright pass's soft knee (Post.cpp)

}  // namespace

struct GpuPost::Impl {
    gpu::ShaderLibrary shaders;
    gpu::Program bright, brightDual, down2, blur, down13First, down13, tent, meter, exposure;
    // The streak passes for each direction count: all directions into their own outputs, or summed.
    struct GlarePrograms {
        gpu::Program split, sum;
    };
    std::map<int, GlarePrograms> glare;
    gpu::Framebuffer streakFbo[2], dualFbo;
    gpu::Program final[3][2];  // bloom off / paper / modern, glare off / on
    gpu::VertexArray vao;
    gpu::Buffer state, histogram, partials;
    gpu::Sampler linearClamp, linearZero;  // bilinear taps, edge-clamped / zero outside
    std::map<std::string, Target> targets;
    Target result;
    float brighten = 0.6f, darken = 0.25f;
    bool timing = false;
    gpu::GpuTimer timer;
    double ms = 0.0;

    // A cached target by role and size.
    Target& target(const std::string& role, int w, int h) {
        Target& t = targets[role];
        if (t.width != w || t.height != h) t = makeTarget(w, h);
        return t;
    }
    // The streak programs for n directions, built on first use.
    GlarePrograms& glarePrograms(int n) {
        auto it = glare.find(n);
        if (it != glare.end()) return it->second;
        const std::string def = "STREAKS " + std::to_string(n);
        GlarePrograms p{shaders.build({"fullscreen.vert", "post_glare.frag"}, {def}),
                        shaders.build({"fullscreen.vert", "post_glare.frag"}, {def, "SUM"})};
        return glare.emplace(n, std::move(p)).first->second;
    }
    // Draws `program` over the whole of `out`.
    void draw(GLuint program, const Target& out) {
        glBindFramebuffer(GL_FRAMEBUFFER, out.fbo.id());
        glViewport(0, 0, out.width, out.height);
        glUseProgram(program);
        glDrawArrays(GL_TRIANGLES, 0, 3);
    }
};

GpuPost::GpuPost() : mImpl(std::make_unique<Impl>()) {
    Impl& m = *mImpl;
    m.shaders.add(gpu::embedded::arlight_post_gpu());
    auto frag = [&](const char* f, std::vector<std::string> defines = {}) {
        return m.shaders.build({"fullscreen.vert", f}, defines);
    };
    m.bright = frag("post_bright.frag");
    m.brightDual = frag("post_bright.frag", {"DUAL"});
    m.down2 = frag("post_down2.frag");
    m.blur = frag("post_blur.frag");
    m.down13First = frag("post_down13.frag", {"SCALED", "KARIS"});
    m.down13 = frag("post_down13.frag");
    m.tent = frag("post_tent.frag");
    m.streakFbo[0] = gpu::createFramebuffer();
    m.streakFbo[1] = gpu::createFramebuffer();
    m.dualFbo = gpu::createFramebuffer();
    const GLenum both[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glNamedFramebufferDrawBuffers(m.dualFbo.id(), 2, both);
    for (int b = 0; b < 3; ++b)
        for (int g = 0; g < 2; ++g) {
            std::vector<std::string> d;
            if (b == 1) d.push_back("BLOOM_PAPER");
            if (b == 2) d.push_back("BLOOM_MODERN");
            if (g == 1) d.push_back("GLARE");
            m.final[b][g] = frag("post_final.frag", d);
        }
    m.meter = m.shaders.build({"post_meter.comp"});
    m.exposure = m.shaders.build({"post_exposure.comp"});
    m.vao = gpu::createVertexArray();
    m.linearClamp = gpu::createSampler(GL_LINEAR, GL_CLAMP_TO_EDGE);
    m.linearZero = gpu::createSampler(GL_LINEAR, GL_CLAMP_TO_BORDER);
    const float zeros[8] = {};
    m.state = gpu::createBuffer(sizeof zeros, zeros);
    m.histogram = gpu::createBuffer(256 * sizeof(std::uint32_t), nullptr);
    m.partials = gpu::createBuffer(METER_GROUPS_MAX * sizeof(float), nullptr);
}

GpuPost::~GpuPost() = default;

void GpuPost::setAdaptation(float brighten, float darken) {
    if (!(brighten > 0.0f) || !(darken > 0.0f)) throw Error("adaptation half-lives must be positive seconds");
    mImpl->brighten = brighten;
    mImpl->darken = darken;
}

void GpuPost::resetAdaptation() {
    const float zeros[8] = {};
    glNamedBufferSubData(mImpl->state.id(), 0, sizeof zeros, zeros);
}

void GpuPost::process(unsigned source, int w, int h, const PostSettings& s, float dt, bool flipY) {
    Impl& m = *mImpl;
    if (w <= 0 || h <= 0) throw Error("post: empty frame");
    if (m.timing) m.timer.begin();
    glBindVertexArray(m.vao.id());
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, m.state.id());
    for (GLuint unit = 0; unit < 4; ++unit) glBindSampler(unit, m.linearClamp.id());

    // 1. Metering and exposure (compute), into the state buffer.
    const int count = s.exposure.sampleGrid > 0 ? s.exposure.sampleGrid * s.exposure.sampleGrid : w * h;
    const int groups = std::clamp((count + 255) / 256, 1, METER_GROUPS_MAX);
    const GLuint zero = 0;
    glClearNamedBufferData(m.histogram.id(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, m.histogram.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, m.partials.id());
    glBindTextureUnit(0, source);
    setUniform(m.meter.id(), "uGrid", s.exposure.sampleGrid);
    glUseProgram(m.meter.id());
    glDispatchCompute(static_cast<GLuint>(groups), 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    const GLuint e = m.exposure.id();
    setUniform(e, "uGroups", groups);
    setUniform(e, "uCount", count);
    setUniform(e, "uManual", static_cast<int>(s.exposure.manual));
    setUniform(e, "uEv", s.exposure.ev);
    setUniform(e, "uKey", s.exposure.key ? *s.exposure.key : -1.0f);
    setUniform(e, "uWhite", s.exposure.white ? *s.exposure.white : -1.0f);
    setUniform(e, "uDt", dt);
    setUniform(e, "uBrighten", m.brighten);
    setUniform(e, "uDarken", m.darken);
    glUseProgram(e);
    glDispatchCompute(1, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_UNIFORM_BARRIER_BIT);

    // 2. Bloom.
    GLuint bloomA = 0, bloomB = 0;
    bool glareBrightDone = false;
    float levels = 1.0f;
    if (s.bloom.mode == BloomMode::Paper) {
        const BloomSettings& b = s.bloom;
        // The bright pass fused with the first downsample, further halvings to 1/2^firstLevel, and the
        // next level from it.
        const int r = std::max(1, static_cast<int>(std::ceil(3.0f * b.sigma)));
        if (r > 32) throw Error("post: bloom sigma too large (at most 10.6 pixels)");
        std::vector<float> wts(static_cast<std::size_t>(r + 1));
        float wsum = 0.0f;
        for (int k = -r; k <= r; ++k)
            wsum += std::exp(-0.5f * static_cast<float>(k * k) / (b.sigma * b.sigma));
        for (int k = 0; k <= r; ++k)
            wts[static_cast<std::size_t>(k)] =
                std::exp(-0.5f * static_cast<float>(k * k) / (b.sigma * b.sigma)) / wsum;
        const GLuint bl = m.blur.id();
        setUniform(bl, "uRadius", r);
        glProgramUniform1fv(bl, glGetUniformLocation(bl, "uWeights"), r + 1, wts.data());
        setUniform(m.bright.id(), "uThreshold", b.threshold);
        setUniform(m.bright.id(), "uKnee", b.knee);
        if (b.firstLevel < 1) throw Error("post: bloom firstLevel must be at least 1");
        Target* level0 = &m.target("paperdown0", half(w), half(h));
        glBindTextureUnit(0, source);
        if (s.glare.preset != GlarePreset::Off) {
            // The glare's bright pass from the same reads of the frame: one pass, two outputs.
            const GLuint d = m.brightDual.id();
            setUniform(d, "uThreshold", b.threshold);
            setUniform(d, "uKnee", b.knee);
            setUniform(d, "uThreshold2", s.glare.threshold);
            setUniform(d, "uKnee2", GLARE_KNEE);
            Target& glareHalf = m.target("ghalf", half(w), half(h));
            glNamedFramebufferTexture(m.dualFbo.id(), GL_COLOR_ATTACHMENT0, level0->texture.id(), 0);
            glNamedFramebufferTexture(m.dualFbo.id(), GL_COLOR_ATTACHMENT1, glareHalf.texture.id(), 0);
            gpu::checkFramebuffer(m.dualFbo.id(), "bright passes");
            glBindFramebuffer(GL_FRAMEBUFFER, m.dualFbo.id());
            glViewport(0, 0, level0->width, level0->height);
            glUseProgram(d);
            glDrawArrays(GL_TRIANGLES, 0, 3);
            glareBrightDone = true;
        } else {
            m.draw(m.bright.id(), *level0);
        }
        for (int l = 1; l < b.firstLevel; ++l) {
            Target* next =
                &m.target("paperdown" + std::to_string(l), half(level0->width), half(level0->height));
            glBindTextureUnit(0, level0->texture.id());
            m.draw(m.down2.id(), *next);
            level0 = next;
        }
        Target& half0 = *level0;
        Target& quarter = m.target("paper1", half(half0.width), half(half0.height));
        glBindTextureUnit(0, half0.texture.id());
        m.draw(m.down2.id(), quarter);
        for (int level = 0; level < 2; ++level) {
            Target& t = level == 0 ? half0 : quarter;
            Target& tmp = m.target("paper" + std::to_string(level) + "tmp", t.width, t.height);
            for (int i = 0; i < b.iterations; ++i) {
                glProgramUniform2i(bl, glGetUniformLocation(bl, "uDirection"), 1, 0);
                glBindTextureUnit(0, t.texture.id());
                m.draw(bl, tmp);
                glProgramUniform2i(bl, glGetUniformLocation(bl, "uDirection"), 0, 1);
                glBindTextureUnit(0, tmp.texture.id());
                m.draw(bl, t);
            }
            (level == 0 ? bloomA : bloomB) = t.texture.id();
        }
    } else if (s.bloom.mode == BloomMode::Modern) {
        std::vector<Target*> mips;
        int lw = half(w), lh = half(h);
        mips.push_back(&m.target("mip0", lw, lh));
        glBindTextureUnit(0, source);
        m.draw(m.down13First.id(), *mips.back());
        for (int l = 1; l < s.bloom.levels && (lw > 1 || lh > 1); ++l) {
            lw = half(lw), lh = half(lh);
            Target* t = &m.target("mip" + std::to_string(l), lw, lh);
            glBindTextureUnit(0, mips.back()->texture.id());
            m.draw(m.down13.id(), *t);
            mips.push_back(t);
        }
        GLuint up = mips.back()->texture.id();
        for (int l = static_cast<int>(mips.size()) - 2; l >= 0; --l) {
            Target& t = m.target("up" + std::to_string(l), mips[static_cast<std::size_t>(l)]->width,
                                 mips[static_cast<std::size_t>(l)]->height);
            glBindTextureUnit(0, up);
            glBindTextureUnit(1, mips[static_cast<std::size_t>(l)]->texture.id());
            m.draw(m.tent.id(), t);
            up = t.texture.id();
        }
        bloomA = up;
        levels = static_cast<float>(mips.size());
    }

    // 3. Glare: streaks from the quarter-size bright pass, every direction in each pass's one draw.
    GLuint glareTex = 0;
    const GlareSettings& g = s.glare;
    if (g.preset != GlarePreset::Off) {
        Target& h2 = m.target("ghalf", half(w), half(h));
        if (!glareBrightDone) {
            setUniform(m.bright.id(), "uThreshold", g.threshold);
            setUniform(m.bright.id(), "uKnee", GLARE_KNEE);
            glBindTextureUnit(0, source);
            m.draw(m.bright.id(), h2);
        }
        const int qw = half(half(w)), qh = half(half(h));
        Target& q = m.target("gquarter", qw, qh);
        glBindTextureUnit(0, h2.texture.id());
        m.draw(m.down2.id(), q);
        // The streaks' ping-pong targets (one per direction, drawn together) and the sum.
        const int n = g.streaks;
        if (n < 1 || n > MAX_STREAKS || g.passes < 1)
            throw Error("post: glare needs 1 to 8 streaks and at least one pass");
        Impl::GlarePrograms& prog = m.glarePrograms(n);
        std::array<Target*, 2 * MAX_STREAKS> ping{};
        for (int i = 0; i < 2 * n; ++i)
            ping[static_cast<std::size_t>(i)] = &m.target("gstreak" + std::to_string(i), qw, qh);
        Target& acc = m.target("gacc", qw, qh);
        const std::array<glm::vec3, 4> tints = glareTints(g.chromatic), white = glareTints(false);
        std::vector<glm::vec2> dirs(static_cast<std::size_t>(n));
        for (int st = 0; st < n; ++st) {
            const float angle =
                g.rotation + 2.0f * 3.14159265358979f * static_cast<float>(st) / static_cast<float>(n);
            dirs[static_cast<std::size_t>(st)] =
                glm::vec2(std::cos(angle), flipY ? std::sin(angle) : -std::sin(angle));
        }
        for (int st = 0; st < n; ++st) {
            glBindSampler(static_cast<GLuint>(st), m.linearZero.id());
            glBindTextureUnit(static_cast<GLuint>(st), q.texture.id());
        }
        for (int p = 0; p < g.passes; ++p) {
            const bool last = p + 1 == g.passes;
            const GLuint id = last ? prog.sum.id() : prog.split.id();
            const float step = std::pow(4.0f, static_cast<float>(p));
            float wk[4], wsum = 0.0f;
            for (int k = 0; k < 4; ++k) wsum += wk[k] = std::pow(g.attenuation, step * static_cast<float>(k));
            for (float& v : wk) v /= wsum;
            setUniform(id, "uStep", step);
            glProgramUniform1fv(id, glGetUniformLocation(id, "uWeights"), 4, wk);
            glProgramUniform3fv(id, glGetUniformLocation(id, "uTints"), 4, &(last ? tints : white)[0].x);
            glProgramUniform2fv(id, glGetUniformLocation(id, "uDirs"), n, &dirs[0].x);
            if (last) {
                m.draw(id, acc);
                break;
            }
            // Pass p writes set p % 2, which pass p + 1 reads.
            const int set = p % 2;
            std::array<GLenum, MAX_STREAKS> buffers{};
            for (int st = 0; st < n; ++st) {
                glNamedFramebufferTexture(m.streakFbo[set].id(),
                                          GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(st),
                                          ping[static_cast<std::size_t>(set * n + st)]->texture.id(), 0);
                buffers[static_cast<std::size_t>(st)] = GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(st);
            }
            glNamedFramebufferDrawBuffers(m.streakFbo[set].id(), n, buffers.data());
            gpu::checkFramebuffer(m.streakFbo[set].id(), "glare streaks");
            glBindFramebuffer(GL_FRAMEBUFFER, m.streakFbo[set].id());
            glViewport(0, 0, qw, qh);
            glUseProgram(id);
            glDrawArrays(GL_TRIANGLES, 0, 3);
            for (int st = 0; st < n; ++st)
                glBindTextureUnit(static_cast<GLuint>(st),
                                  ping[static_cast<std::size_t>(set * n + st)]->texture.id());
        }
        for (int st = 0; st < MAX_STREAKS; ++st)
            glBindSampler(static_cast<GLuint>(st), st < 4 ? m.linearClamp.id() : 0);
        glareTex = acc.texture.id();
    }

    // 4. Composite and tone curve.
    if (m.result.width != w || m.result.height != h) m.result = makeTarget(w, h);
    const int bi = s.bloom.mode == BloomMode::Paper ? 1 : (s.bloom.mode == BloomMode::Modern ? 2 : 0);
    const GLuint f = m.final[bi][glareTex ? 1 : 0].id();
    setUniform(f, "uBloomStrength", s.bloom.strength);
    setUniform(f, "uBloomWeight", s.bloom.weight);
    setUniform(f, "uBloomLevels", levels);
    setUniform(f, "uGlareStrength", g.strength / static_cast<float>(std::max(1, g.streaks)));
    setUniform(f, "uOperator", static_cast<int>(s.exposure.op));
    setUniform(f, "uWhiteOverride", -1.0f);
    glBindTextureUnit(0, source);
    glBindTextureUnit(1, bloomA ? bloomA : source);
    glBindTextureUnit(2, bloomB ? bloomB : source);
    glBindTextureUnit(3, glareTex ? glareTex : source);
    m.draw(f, m.result);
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
    const Target& r = mImpl->result;
    ImageRGBA img(r.width, r.height);
    glGetTextureImage(r.texture.id(), 0, GL_RGBA, GL_FLOAT,
                      static_cast<GLsizei>(img.size() * sizeof(glm::vec4)), img.data());
    return img;
}

Exposure GpuPost::readExposure() const {
    float v[8];
    glGetNamedBufferSubData(mImpl->state.id(), 0, sizeof v, v);
    return Exposure{v[0], v[1]};
}

void GpuPost::setTiming(bool on) {
    mImpl->timing = on;
}
double GpuPost::lastMs() const {
    return mImpl->ms;
}

}  // namespace arlight::post
