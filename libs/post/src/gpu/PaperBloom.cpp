// The paper's bloom (Post.h: bloom): the bright pass fused with the first two downsamples (and, with glare
// on, the glare's bright pass from the same reads: one pass, two outputs), further halvings to
// 1/2^firstLevel and the next level from it, each blurred by a separable Gaussian `iterations` times (in
// as few passes: Post.h repeatedGaussian); the first level's last pass adds the next level (bilinear), so
// that what follows reads one image.
#include <string>

#include "PostPasses.h"
#include "arlight/core/Error.h"

namespace arlight::post::gpupost {

PaperBloom::PaperBloom(const gpu::ShaderLibrary& lib, const SharedPrograms& shared)
    : mShared(shared), mLib(lib) {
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

Target& PaperBloom::brightPass(Frame& f, const BloomSettings& b, const GlareSettings& glare) {
    // Into level min(firstLevel, 2) at once (post_bright.frag), with the glare's bright pass from the
    // same reads when glare is on (the glare's source is at level 2).
    const int levels = std::min(b.firstLevel, 2);
    int w = f.width, h = f.height;
    for (int l = 0; l < levels; ++l) w = half(w), h = half(h);
    Target& out = f.targets->get("paperdown" + std::to_string(levels - 1), w, h);
    const bool dual = glare.preset != GlarePreset::Off;
    const BrightProgram& bright = mShared.bright(dual, levels);
    bright.threshold.set(b.threshold);
    bright.knee.set(b.knee);
    glBindTextureUnit(0, f.source);
    if (!dual) {
        draw(bright.program.id(), out);
        return out;
    }
    bright.threshold2.set(glare.threshold);
    bright.knee2.set(GLARE_KNEE);
    Target& glareOut = f.targets->get(levels == 2 ? "gquarter" : "ghalf", w, h);
    glNamedFramebufferTexture(mDualFbo.id(), GL_COLOR_ATTACHMENT0, out.texture.id(), 0);
    glNamedFramebufferTexture(mDualFbo.id(), GL_COLOR_ATTACHMENT1, glareOut.texture.id(), 0);
    gpu::checkFramebuffer(mDualFbo.id(), "bright passes");
    glBindFramebuffer(GL_FRAMEBUFFER, mDualFbo.id());
    glViewport(0, 0, w, h);
    glUseProgram(bright.program.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    f.glareBright = &glareOut;
    return out;
}

void PaperBloom::run(Frame& f, const BloomSettings& b, const GlareSettings& glare) {
    if (b.firstLevel < 1) throw Error("post: bloom firstLevel must be at least 1");
    const std::vector<std::vector<float>> blurs = repeatedGaussian(b.sigma, std::max(b.iterations, 0));
    Target* level0 = &brightPass(f, b, glare);
    for (int l = std::min(b.firstLevel, 2); l < b.firstLevel; ++l) {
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
    for (Target* t : {&next, level0}) {
        Target& tmp = f.targets->get(t == level0 ? "paper0tmp" : "paper1tmp", t->width, t->height);
        for (std::size_t i = 0; i < blurs.size(); ++i) {
            const std::vector<float>& w = blurs[i];
            const int r = static_cast<int>(w.size()) - 1;
            pass(blur(r, false), w, {1, 0}, *t, tmp);
            const bool last = t == level0 && i + 1 == blurs.size();
            if (last) glBindTextureUnit(1, next.texture.id());
            pass(blur(r, last), w, {0, 1}, tmp, *t);
        }
    }
    if (blurs.empty()) {  // (no blur to add it in: a pass of radius 0, a copy plus the next level)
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
