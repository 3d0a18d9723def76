#include "PostPasses.h"

#include "arlight/gpu/Context.h"

namespace arlight::post::gpupost {

GLenum targetFormat() {
    static const GLenum format = gpu::softwareRenderer() ? GL_RGBA32F : GL_RGBA16F;
    return format;
}

Target makeTarget(int w, int h) {
    Target t;
    t.width = w;
    t.height = h;
    t.texture = gpu::createTexture(GL_TEXTURE_2D);
    glTextureStorage2D(t.texture.id(), 1, targetFormat(), w, h);
    glTextureParameteri(t.texture.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(t.texture.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    t.fbo = gpu::createFramebuffer();
    glNamedFramebufferTexture(t.fbo.id(), GL_COLOR_ATTACHMENT0, t.texture.id(), 0);
    gpu::checkFramebuffer(t.fbo.id(), "post target");
    return t;
}

Target& Targets::get(const std::string& role, int w, int h) {
    Target& t = mTargets[role];
    if (t.width != w || t.height != h) t = makeTarget(w, h);
    return t;
}

void draw(GLuint program, const Target& out) {
    glBindFramebuffer(GL_FRAMEBUFFER, out.fbo.id());
    glViewport(0, 0, out.width, out.height);
    glUseProgram(program);
    glDrawArrays(GL_TRIANGLES, 0, 3);
}

void drawBox(GLuint program, const Target& out, bool add) {
    glBindFramebuffer(GL_FRAMEBUFFER, out.fbo.id());
    glViewport(0, 0, out.width, out.height);
    if (add) {
        glEnable(GL_BLEND);
        glBlendFunc(GL_ONE, GL_ONE);
        glBlendEquation(GL_FUNC_ADD);
    } else {
        const float zero[4] = {};
        glClearNamedFramebufferfv(out.fbo.id(), GL_COLOR, 0, zero);
    }
    glUseProgram(program);
    glDrawArrays(GL_TRIANGLES, 0, 6);
    glDisable(GL_BLEND);
}

BrightProgram::BrightProgram(const gpu::ShaderLibrary& lib, bool dual, int levels)
    : program(lib.build({"fullscreen.vert", "post_bright.frag"},
                        [&] {
                            std::vector<std::string> d{"LEVELS " + std::to_string(levels)};
                            if (dual) d.emplace_back("DUAL");
                            return d;
                        }())),
      threshold(program.id(), "uThreshold"),
      knee(program.id(), "uKnee"),
      threshold2(program.id(), "uThreshold2"),
      knee2(program.id(), "uKnee2") {}

const BrightProgram& SharedPrograms::bright(bool dual, int levels) const {
    std::unique_ptr<BrightProgram>& b = mBright[{dual, levels}];
    if (!b) b = std::make_unique<BrightProgram>(mLib, dual, levels);
    return *b;
}

}  // namespace arlight::post::gpupost
