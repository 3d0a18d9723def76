// Glare streaks (Post.h: glareStreaks; Kawase 2003): from the quarter-size bright pass, `passes` passes of
// 4 taps along each direction at step 4^pass, every direction in one draw with one output each (the last
// pass sums them, tinted when chromatic, onto the paper bloom's image or into one of their own). Each pass
// draws only the box of the source's non-zero texels grown by the streaks' reach so far: a glare source is
// small (on llvmpipe at 1280x720, the three passes over the whole image took about 9 ms).
#include <array>
#include <cmath>
#include <string>

#include "PostPasses.h"
#include "arlight/core/Error.h"

namespace arlight::post::gpupost {

namespace {
// A group of post_bounds.comp: this many columns, this many rows in each.
constexpr int BOX_COLUMNS = 64, BOX_ROWS = 16;
}  // namespace

Glare::Streaks::Streaks(const gpu::ShaderLibrary& lib, int n, bool sum)
    : program(lib.build({"post_rect.vert", "post_glare.frag"},
                        [&] {
                            std::vector<std::string> d{"STREAKS " + std::to_string(n)};
                            if (sum) d.push_back("SUM");
                            return d;
                        }())),
      step(program.id(), "uStep"),
      weights(program.id(), "uWeights"),
      glareScale(program.id(), "uGlareScale"),
      tints(program.id(), "uTints"),
      dirs(program.id(), "uDirs"),
      grow(program.id(), "uGrow"),
      size(program.id(), "uSize") {}

Glare::Glare(const gpu::ShaderLibrary& lib, const SharedPrograms& shared)
    : mLib(lib),
      mShared(shared),
      mBoxProgram(lib.build({"post_bounds.comp"},
                            {"COLUMNS " + std::to_string(BOX_COLUMNS), "ROWS " + std::to_string(BOX_ROWS)})) {
    mBox = gpu::createBuffer(4 * sizeof(GLint), nullptr);
    mStreakFbo[0] = gpu::createFramebuffer();
    mStreakFbo[1] = gpu::createFramebuffer();
    mLinearZero = gpu::createSampler(GL_LINEAR, GL_CLAMP_TO_BORDER);
}

Glare::Programs& Glare::programs(int n) {
    auto& p = mPrograms[n];
    if (!p) p = std::make_unique<Programs>(Programs{Streaks(mLib, n, false), Streaks(mLib, n, true)});
    return *p;
}

void Glare::findSourceBox(const Target& source) {
    const GLint empty[4] = {source.width, source.height, -1, -1};
    glNamedBufferSubData(mBox.id(), 0, sizeof empty, empty);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, mBox.id());
    glBindTextureUnit(0, source.texture.id());
    glUseProgram(mBoxProgram.id());
    glDispatchCompute(static_cast<GLuint>((source.width + BOX_COLUMNS - 1) / BOX_COLUMNS),
                      static_cast<GLuint>((source.height + BOX_ROWS - 1) / BOX_ROWS), 1);
    glMemoryBarrier(GL_UNIFORM_BARRIER_BIT);
    glBindBufferBase(GL_UNIFORM_BUFFER, 1, mBox.id());  // (post_rect.vert)
}

void Glare::drawStreaks(const Streaks& s, std::span<Target* const> out, const gpu::Framebuffer& fbo) {
    const int n = static_cast<int>(out.size());
    std::array<GLenum, MAX_STREAKS> buffers{};
    for (int st = 0; st < n; ++st) {
        glNamedFramebufferTexture(fbo.id(), GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(st),
                                  out[static_cast<std::size_t>(st)]->texture.id(), 0);
        buffers[static_cast<std::size_t>(st)] = GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(st);
    }
    glNamedFramebufferDrawBuffers(fbo.id(), n, buffers.data());
    gpu::checkFramebuffer(fbo.id(), "glare streaks");
    const float zero[4] = {};
    for (int st = 0; st < n; ++st) glClearNamedFramebufferfv(fbo.id(), GL_COLOR, st, zero);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo.id());
    glViewport(0, 0, out[0]->width, out[0]->height);
    glUseProgram(s.program.id());
    glDrawArrays(GL_TRIANGLES, 0, 6);  // (post_rect.vert: the box)
    for (int st = 0; st < n; ++st)
        glBindTextureUnit(static_cast<GLuint>(st), out[static_cast<std::size_t>(st)]->texture.id());
}

void Glare::run(Frame& f, const GlareSettings& g) {
    // The quarter-size bright pass: the paper bloom's pass wrote it, or wrote it at half size (its first
    // level 1), or this pass writes it.
    const int qw = half(half(f.width)), qh = half(half(f.height));
    const Target* source = f.glareBright;
    if (!source || source->width != qw || source->height != qh) {
        Target& quarter = f.targets->get("gquarter", qw, qh);
        if (source) {
            glBindTextureUnit(0, source->texture.id());
            draw(mShared.down2.id(), quarter);
        } else {
            const BrightProgram& bright = mShared.bright(false, 2);
            bright.threshold.set(g.threshold);
            bright.knee.set(GLARE_KNEE);
            glBindTextureUnit(0, f.source);
            draw(bright.program.id(), quarter);
        }
        source = &quarter;
    }
    const Target& q = *source;
    // The streaks are zero but near the source's non-zero texels (a sun, a lamp, a highlight): each pass
    // draws their box, grown by the reach of every pass so far, into targets cleared to zero.
    findSourceBox(q);
    const int n = g.streaks;
    if (n < 1 || n > MAX_STREAKS || g.passes < 1)
        throw Error("post: glare needs 1 to 8 streaks and at least one pass");
    Programs& prog = programs(n);
    std::array<Target*, 2 * MAX_STREAKS> ping{};
    for (int i = 0; i < 2 * n; ++i)
        ping[static_cast<std::size_t>(i)] = &f.targets->get("gstreak" + std::to_string(i), qw, qh);
    const std::array<glm::vec3, 4> tints = glareTints(g.chromatic), white = glareTints(false);
    std::vector<glm::vec2> dirs(static_cast<std::size_t>(n));
    glm::vec2 widest(0.0f);  // the largest |component| of a direction, per axis
    for (int st = 0; st < n; ++st) {
        const float angle =
            g.rotation + 2.0f * 3.14159265358979f * static_cast<float>(st) / static_cast<float>(n);
        dirs[static_cast<std::size_t>(st)] =
            glm::vec2(std::cos(angle), f.flipY ? std::sin(angle) : -std::sin(angle));
        widest = glm::max(widest, glm::abs(dirs[static_cast<std::size_t>(st)]));
    }
    for (int st = 0; st < n; ++st) {
        glBindSampler(static_cast<GLuint>(st), mLinearZero.id());
        glBindTextureUnit(static_cast<GLuint>(st), q.texture.id());
    }
    // The last pass adds the streaks onto the paper bloom's image when it has their size, so that the
    // composite reads one image; else into an image of their own.
    const Target* onto = f.paperBloom;
    const bool intoBloom = onto && onto->width == qw && onto->height == qh && f.bloomStrength > 0.0f;
    glm::vec2 grow(0.0f);
    for (int p = 0; p < g.passes; ++p) {
        const bool last = p + 1 == g.passes;
        const Streaks& s = last ? prog.sum : prog.split;
        const float step = std::pow(4.0f, static_cast<float>(p));
        // A tap 3 step |d| texels away at most, bilinear: a texel more.
        grow += glm::ceil(3.0f * step * widest) + 1.0f;
        float wk[4], wsum = 0.0f;
        for (int k = 0; k < 4; ++k) wsum += wk[k] = std::pow(g.attenuation, step * static_cast<float>(k));
        for (float& v : wk) v /= wsum;
        s.step.set(step);
        s.weights.set(std::span<const float>(wk));
        s.tints.set(std::span<const glm::vec3>(last ? tints : white));
        s.dirs.set(std::span<const glm::vec2>(dirs));
        s.grow.set(grow);
        s.size.set(glm::vec2(qw, qh));
        if (last) {
            const float scale = g.strength / static_cast<float>(n);
            s.glareScale.set(intoBloom ? scale / f.bloomStrength : scale);
            const Target& out = intoBloom ? *onto : f.targets->get("gacc", qw, qh);
            drawBox(s.program.id(), out, intoBloom);
            f.glare = intoBloom ? 0 : out.texture.id();
            break;
        }
        // Pass p writes set p % 2, which pass p + 1 reads.
        drawStreaks(s,
                    std::span<Target* const>(ping).subspan(static_cast<std::size_t>(p % 2 * n),
                                                           static_cast<std::size_t>(n)),
                    mStreakFbo[p % 2]);
    }
    for (int st = 0; st < MAX_STREAKS; ++st)
        glBindSampler(static_cast<GLuint>(st), st < 4 ? mShared.linearClamp.id() : 0);
}

}  // namespace arlight::post::gpupost
