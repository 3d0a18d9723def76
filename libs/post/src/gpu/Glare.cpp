// Glare streaks (Post.h: glareStreaks; Kawase 2003): from the quarter-size bright pass, `passes` passes of
// 4 taps along each direction at step 4^pass, every direction in one draw with one output each (the last
// pass sums them, tinted when chromatic).
#include <array>
#include <cmath>
#include <string>

#include "PostPasses.h"
#include "arlight/core/Error.h"

namespace arlight::post::gpupost {

Glare::Streaks::Streaks(const gpu::ShaderLibrary& lib, int n, bool sum, bool bloomA)
    : program(lib.build({"fullscreen.vert", "post_glare.frag"},
                        [&] {
                            std::vector<std::string> d{"STREAKS " + std::to_string(n)};
                            if (sum) d.push_back("SUM");
                            if (bloomA) d.push_back("BLOOM_A");
                            return d;
                        }())),
      step(program.id(), "uStep"),
      weights(program.id(), "uWeights"),
      glareScale(program.id(), "uGlareScale"),
      bloomScale(program.id(), "uBloomScale"),
      tints(program.id(), "uTints"),
      dirs(program.id(), "uDirs") {}

Glare::Glare(const gpu::ShaderLibrary& lib, const SharedPrograms& shared) : mLib(lib), mShared(shared) {
    mStreakFbo[0] = gpu::createFramebuffer();
    mStreakFbo[1] = gpu::createFramebuffer();
    mLinearZero = gpu::createSampler(GL_LINEAR, GL_CLAMP_TO_BORDER);
}

Glare::Programs& Glare::programs(int n) {
    auto& p = mPrograms[n];
    if (!p)
        p = std::make_unique<Programs>(
            Programs{Streaks(mLib, n, false), Streaks(mLib, n, true), Streaks(mLib, n, true, true)});
    return *p;
}

void Glare::run(Frame& f, const GlareSettings& g) {
    Target& h2 = f.targets->get("ghalf", half(f.width), half(f.height));
    if (!f.glareBrightDone) {
        mShared.bright.threshold.set(g.threshold);
        mShared.bright.knee.set(GLARE_KNEE);
        glBindTextureUnit(0, f.source);
        draw(mShared.bright.program.id(), h2);
    }
    const int qw = half(half(f.width)), qh = half(half(f.height));
    Target& q = f.targets->get("gquarter", qw, qh);
    glBindTextureUnit(0, h2.texture.id());
    draw(mShared.down2.id(), q);
    // The streaks' ping-pong targets (one per direction, drawn together) and the sum.
    const int n = g.streaks;
    if (n < 1 || n > MAX_STREAKS || g.passes < 1)
        throw Error("post: glare needs 1 to 8 streaks and at least one pass");
    Programs& prog = programs(n);
    std::array<Target*, 2 * MAX_STREAKS> ping{};
    for (int i = 0; i < 2 * n; ++i)
        ping[static_cast<std::size_t>(i)] = &f.targets->get("gstreak" + std::to_string(i), qw, qh);
    Target& acc = f.targets->get("gacc", qw, qh);
    const std::array<glm::vec3, 4> tints = glareTints(g.chromatic), white = glareTints(false);
    std::vector<glm::vec2> dirs(static_cast<std::size_t>(n));
    for (int st = 0; st < n; ++st) {
        const float angle =
            g.rotation + 2.0f * 3.14159265358979f * static_cast<float>(st) / static_cast<float>(n);
        dirs[static_cast<std::size_t>(st)] =
            glm::vec2(std::cos(angle), f.flipY ? std::sin(angle) : -std::sin(angle));
    }
    for (int st = 0; st < n; ++st) {
        glBindSampler(static_cast<GLuint>(st), mLinearZero.id());
        glBindTextureUnit(static_cast<GLuint>(st), q.texture.id());
    }
    // The paper bloom's image (its two levels summed), the streaks' size: added by the last pass (one tap
    // less in the composite).
    const bool addBloom = f.bloomA != 0 && f.bloomAWidth == qw && f.bloomAHeight == qh;
    for (int p = 0; p < g.passes; ++p) {
        const bool last = p + 1 == g.passes;
        const Streaks& s = last ? (addBloom ? prog.sumBloom : prog.sum) : prog.split;
        const float step = std::pow(4.0f, static_cast<float>(p));
        float wk[4], wsum = 0.0f;
        for (int k = 0; k < 4; ++k) wsum += wk[k] = std::pow(g.attenuation, step * static_cast<float>(k));
        for (float& v : wk) v /= wsum;
        s.step.set(step);
        s.weights.set(std::span<const float>(wk));
        s.tints.set(std::span<const glm::vec3>(last ? tints : white));
        s.dirs.set(std::span<const glm::vec2>(dirs));
        if (last) {
            if (addBloom) {
                s.glareScale.set(g.strength / static_cast<float>(n));
                s.bloomScale.set(f.bloomStrength);
                glBindTextureUnit(static_cast<GLuint>(n), f.bloomA);
            }
            draw(s.program.id(), acc);
            break;
        }
        // Pass p writes set p % 2, which pass p + 1 reads.
        const int set = p % 2;
        std::array<GLenum, MAX_STREAKS> buffers{};
        for (int st = 0; st < n; ++st) {
            glNamedFramebufferTexture(mStreakFbo[set].id(), GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(st),
                                      ping[static_cast<std::size_t>(set * n + st)]->texture.id(), 0);
            buffers[static_cast<std::size_t>(st)] = GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(st);
        }
        glNamedFramebufferDrawBuffers(mStreakFbo[set].id(), n, buffers.data());
        gpu::checkFramebuffer(mStreakFbo[set].id(), "glare streaks");
        glBindFramebuffer(GL_FRAMEBUFFER, mStreakFbo[set].id());
        glViewport(0, 0, qw, qh);
        glUseProgram(s.program.id());
        glDrawArrays(GL_TRIANGLES, 0, 3);
        for (int st = 0; st < n; ++st)
            glBindTextureUnit(static_cast<GLuint>(st),
                              ping[static_cast<std::size_t>(set * n + st)]->texture.id());
    }
    for (int st = 0; st < MAX_STREAKS; ++st)
        glBindSampler(static_cast<GLuint>(st), st < 4 ? mShared.linearClamp.id() : 0);
    f.glare = acc.texture.id();
    f.bloomAInGlare = addBloom;
}

}  // namespace arlight::post::gpupost
