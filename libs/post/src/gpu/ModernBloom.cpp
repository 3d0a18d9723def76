// The modern bloom (Post.h: modernBloom; Jimenez 2014): a 13-tap downsampled mip chain (the first level
// scaled and Karis-averaged against fireflies), then tent upsampling back up, each level added.
#include <string>
#include <vector>

#include "PostPasses.h"

namespace arlight::post::gpupost {

ModernBloom::ModernBloom(const gpu::ShaderLibrary& lib)
    : mDownFirst(lib.build({"fullscreen.vert", "post_down13.frag"}, {"SCALED", "KARIS"})),
      mDown(lib.build({"fullscreen.vert", "post_down13.frag"})),
      mTent(lib.build({"fullscreen.vert", "post_tent.frag"})) {}

void ModernBloom::run(Frame& f, const BloomSettings& b) {
    std::vector<Target*> mips;
    int lw = half(f.width), lh = half(f.height);
    mips.push_back(&f.targets->get("mip0", lw, lh));
    glBindTextureUnit(0, f.source);
    draw(mDownFirst.id(), *mips.back());
    for (int l = 1; l < b.levels && (lw > 1 || lh > 1); ++l) {
        lw = half(lw), lh = half(lh);
        Target* t = &f.targets->get("mip" + std::to_string(l), lw, lh);
        glBindTextureUnit(0, mips.back()->texture.id());
        draw(mDown.id(), *t);
        mips.push_back(t);
    }
    GLuint up = mips.back()->texture.id();
    for (int l = static_cast<int>(mips.size()) - 2; l >= 0; --l) {
        const Target& below = *mips[static_cast<std::size_t>(l)];
        Target& t = f.targets->get("up" + std::to_string(l), below.width, below.height);
        glBindTextureUnit(0, up);
        glBindTextureUnit(1, below.texture.id());
        draw(mTent.id(), t);
        up = t.texture.id();
    }
    f.bloomA = up;
    f.bloomLevels = static_cast<float>(mips.size());
}

}  // namespace arlight::post::gpupost
