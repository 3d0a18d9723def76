// The paper's bloom (Post.h: paperBloom): the bright pass fused with the first downsample (and, with glare
// on, the glare's bright pass from the same reads: one pass, two outputs), further halvings to
// 1/2^firstLevel and the next level from it, each blurred by a separable Gaussian `iterations` times; the
// first level's last pass adds the next level (bilinear), so that what follows reads one image.
#include <cmath>
#include <string>

#include "PostPasses.h"
#include "arlight/core/Error.h"

namespace arlight::post::gpupost {

PaperBloom::PaperBloom(const gpu::ShaderLibrary& lib, const SharedPrograms& shared)
    : mShared(shared), mBrightDual(lib, true), mLib(lib) {
    mDualFbo = gpu::createFramebuffer();
    const GLenum both[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glNamedFramebufferDrawBuffers(mDualFbo.id(), 2, both);
}

const PaperBloom::Blur& PaperBloom::blur(int radius, bool addLower) {
    std::unique_ptr<Blur>& b = mBlurs[{radius, addLower}];
    if (!b) {
        b = std::make_unique<Blur>();
        std::vector<std::string> defines{"RADIUS " + std::to_string(radius)};
        if (addLower) defines.emplace_back("ADD_LOWER");
        b->program = mLib.build({"fullscreen.vert", "post_blur.frag"}, defines);
        b->weights = {b->program.id(), "uWeights"};
        b->direction = glGetUniformLocation(b->program.id(), "uDirection");
    }
    return *b;
}

void PaperBloom::run(Frame& f, const BloomSettings& b, const GlareSettings& glare) {
    const int r = std::max(1, static_cast<int>(std::ceil(3.0f * b.sigma)));
    if (r > 32) throw Error("post: bloom sigma too large (at most 10.6 pixels)");
    if (b.firstLevel < 1) throw Error("post: bloom firstLevel must be at least 1");
    std::vector<float> wts(static_cast<std::size_t>(r + 1));
    float wsum = 0.0f;
    for (int k = -r; k <= r; ++k) wsum += std::exp(-0.5f * static_cast<float>(k * k) / (b.sigma * b.sigma));
    for (int k = 0; k <= r; ++k)
        wts[static_cast<std::size_t>(k)] =
            std::exp(-0.5f * static_cast<float>(k * k) / (b.sigma * b.sigma)) / wsum;
    mShared.bright.threshold.set(b.threshold);
    mShared.bright.knee.set(b.knee);
    Target* level0 = &f.targets->get("paperdown0", half(f.width), half(f.height));
    glBindTextureUnit(0, f.source);
    if (glare.preset != GlarePreset::Off) {
        const BrightProgram& d = mBrightDual;
        d.threshold.set(b.threshold);
        d.knee.set(b.knee);
        d.threshold2.set(glare.threshold);
        d.knee2.set(GLARE_KNEE);
        Target& glareHalf = f.targets->get("ghalf", half(f.width), half(f.height));
        glNamedFramebufferTexture(mDualFbo.id(), GL_COLOR_ATTACHMENT0, level0->texture.id(), 0);
        glNamedFramebufferTexture(mDualFbo.id(), GL_COLOR_ATTACHMENT1, glareHalf.texture.id(), 0);
        gpu::checkFramebuffer(mDualFbo.id(), "bright passes");
        glBindFramebuffer(GL_FRAMEBUFFER, mDualFbo.id());
        glViewport(0, 0, level0->width, level0->height);
        glUseProgram(d.program.id());
        glDrawArrays(GL_TRIANGLES, 0, 3);
        f.glareBrightDone = true;
    } else {
        draw(mShared.bright.program.id(), *level0);
    }
    for (int l = 1; l < b.firstLevel; ++l) {
        Target* next =
            &f.targets->get("paperdown" + std::to_string(l), half(level0->width), half(level0->height));
        glBindTextureUnit(0, level0->texture.id());
        draw(mShared.down2.id(), *next);
        level0 = next;
    }
    Target& next = f.targets->get("paper1", half(level0->width), half(level0->height));
    glBindTextureUnit(0, level0->texture.id());
    draw(mShared.down2.id(), next);
    // One pass of `prog` (its weights w, direction d) from `in` into `out`.
    const auto pass = [&](const Blur& prog, std::span<const float> w, glm::ivec2 d, const Target& in,
                          const Target& out) {
        prog.weights.set(w);
        glProgramUniform2i(prog.program.id(), prog.direction, d.x, d.y);
        glBindTextureUnit(0, in.texture.id());
        draw(prog.program.id(), out);
    };
    // The next level first: the first level's last pass adds it (post_blur.frag ADD_LOWER).
    const Blur &plain = blur(r, false), &adding = blur(r, true);
    for (Target* t : {&next, level0}) {
        Target& tmp = f.targets->get(t == level0 ? "paper0tmp" : "paper1tmp", t->width, t->height);
        for (int i = 0; i < b.iterations; ++i) {
            pass(plain, wts, {1, 0}, *t, tmp);
            const bool last = t == level0 && i + 1 == b.iterations;
            if (last) glBindTextureUnit(1, next.texture.id());
            pass(last ? adding : plain, wts, {0, 1}, tmp, *t);
        }
    }
    if (b.iterations < 1) {  // (no blur to add it in: a pass of radius 0, a copy plus the next level)
        Target& sum = f.targets->get("paper0tmp", level0->width, level0->height);
        const float one = 1.0f;
        glBindTextureUnit(1, next.texture.id());
        pass(blur(0, true), std::span<const float>(&one, 1), {1, 0}, *level0, sum);
        level0 = &sum;
    }
    f.bloomA = level0->texture.id();
    f.paperBloom = level0, f.bloomStrength = b.strength;
}

}  // namespace arlight::post::gpupost
