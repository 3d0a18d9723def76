#include "arlight/capture/GpuPlateComposite.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string>

#include "arlight/core/Error.h"
#include "arlight/gpu/Context.h"
#include "arlight/gpu/Gl.h"
#include "arlight/gpu/ShaderLibrary.h"

namespace arlight::gpu::embedded {
std::span<const EmbeddedShader> arlight_capture_gpu();
}

namespace arlight::capture {

namespace {

gpu::ShaderLibrary compositeShaders() {
    gpu::ShaderLibrary lib;
    lib.add(gpu::embedded::arlight_capture_gpu());
    lib.define("KERNEL_SIZE", kMaxBlurRadius + 1);
    lib.define("NOISE_BINS", NoiseModel::kBins);
    return lib;
}

// A texture of `format` and its framebuffer.
struct Target {
    gpu::Texture texture;
    gpu::Framebuffer fbo;
    int width = 0, height = 0;
};

void allocate(Target& t, GLenum format, int w, int h) {
    if (t.width == w && t.height == h && t.texture.id()) return;
    t.texture = gpu::createTexture(GL_TEXTURE_2D);
    glTextureStorage2D(t.texture.id(), 1, format, w, h);
    glTextureParameteri(t.texture.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(t.texture.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    t.width = w, t.height = h;
}

struct BlurProgram {
    gpu::Program program;
    gpu::Uniform<int> vertical, radius;
    gpu::Uniform<float> weights;
    explicit BlurProgram(const gpu::ShaderLibrary& lib)
        : program(lib.build({"fullscreen.vert", "plate_blur.frag"})),
          vertical(program.id(), "uVertical"),
          radius(program.id(), "uRadius"),
          weights(program.id(), "uWeights") {}
};

// The look's uniforms (plate_look.glsl) of a program.
struct LookUniforms {
    gpu::Uniform<glm::vec3> gains;
    gpu::Uniform<float> saturation, objectScale;
    explicit LookUniforms(GLuint program)
        : gains(program, "uGains"),
          saturation(program, "uSaturation"),
          objectScale(program, "uObjectScale") {}
    void set(const PlateLook& look, float scale) const {
        gains.set(look.gains);
        saturation.set(look.saturation);
        objectScale.set(scale);
    }
};

struct TouchedProgram {
    gpu::Program program;
    LookUniforms look;
    explicit TouchedProgram(const gpu::ShaderLibrary& lib)
        : program(lib.build({"plate_touched.comp"})), look(program.id()) {}
};

struct CompositeProgram {
    gpu::Program program;
    LookUniforms look;
    gpu::Uniform<glm::vec3> noise;
    gpu::Uniform<glm::vec4> valid;
    gpu::Uniform<int> noiseOn;
    gpu::Uniform<unsigned> seed;
    CompositeProgram(const gpu::ShaderLibrary& lib, bool lens)
        : program(lib.build({"fullscreen.vert", "plate_composite.frag"},
                            lens ? std::vector<std::string>{"LENS"} : std::vector<std::string>{})),
          look(program.id()),
          noise(program.id(), "uNoise"),
          valid(program.id(), "uValid"),
          noiseOn(program.id(), "uNoiseOn"),
          seed(program.id(), "uSeed") {}
};

// A rectangle of pixels, inclusive, (x0, y0) to (x1, y1); empty when x1 < x0.
struct Rect {
    int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
    bool empty() const { return x1 < x0 || y1 < y0; }
    Rect grown(int by, int w, int h) const {
        return {std::max(0, x0 - by), std::max(0, y0 - by), std::min(w - 1, x1 + by),
                std::min(h - 1, y1 + by)};
    }
};

// The passes' state: no blending, depth test, culling or scissor, and their vertex array. The caller's
// framebuffer, vertex array, viewport and those switches are kept and restored when it goes.
class PassState {
  public:
    explicit PassState(GLuint vao) {
        glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &mFbo);
        glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &mVao);
        glGetIntegerv(GL_VIEWPORT, mViewport);
        for (std::size_t i = 0; i < kSwitches.size(); ++i) {
            mOn[i] = glIsEnabled(kSwitches[i]) == GL_TRUE;
            glDisable(kSwitches[i]);
        }
        glBindVertexArray(vao);
    }
    ~PassState() {
        glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(mFbo));
        glBindVertexArray(static_cast<GLuint>(mVao));
        glViewport(mViewport[0], mViewport[1], mViewport[2], mViewport[3]);
        for (std::size_t i = 0; i < kSwitches.size(); ++i)
            if (mOn[i]) glEnable(kSwitches[i]);
    }
    PassState(const PassState&) = delete;
    PassState& operator=(const PassState&) = delete;

  private:
    static constexpr std::array<GLenum, 4> kSwitches = {GL_BLEND, GL_DEPTH_TEST, GL_CULL_FACE,
                                                        GL_SCISSOR_TEST};
    GLint mFbo = 0, mVao = 0, mViewport[4] = {};
    std::array<bool, 4> mOn{};
};

void scissor(const Rect& r) {
    glScissor(r.x0, r.y0, r.x1 - r.x0 + 1, r.y1 - r.y0 + 1);
}

}  // namespace

struct GpuPlateComposite::Impl {
    gpu::ShaderLibrary shaders = compositeShaders();
    BlurProgram blur{shaders};
    TouchedProgram touched{shaders};
    CompositeProgram plain{shaders, false}, lensed{shaders, true};
    gpu::Program encode = shaders.build({"fullscreen.vert", "plate_encode.frag"});
    gpu::Buffer bounds = gpu::createBuffer(4 * sizeof(int), nullptr, GL_DYNAMIC_STORAGE_BIT);
    std::vector<glm::vec2> plateSource;  // the lens map's, per render pixel
    gpu::Texture plate, lens;
    Target codes;  // the plate as 8-bit codes
    int plateWidth = 0, plateHeight = 0, lensWidth = 0, lensHeight = 0, renderWidth = 0, renderHeight = 0;
    bool hasLens = false;
    // The blur's two directions, each both layers (MRT): [0] horizontal, [1] vertical.
    Target blurred[2][2];
    gpu::Framebuffer blurFbo[2];
    Target output;
    gpu::VertexArray vao = gpu::createVertexArray();  // the full-screen triangle needs none, but one bound
    std::vector<unsigned char> bytes;

    // The layers blurred by `kernel` (horizontally into blurred[0], then vertically into blurred[1]),
    // within `where` (GL's texel rows).
    void blurLayers(GLuint object, GLuint shadow, int w, int h, const std::vector<float>& kernel,
                    const Rect& where);
    // The render's pixels the layers touch (GL's texel rows).
    Rect touchedRect(GLuint object, GLuint shadow, int h, const PlateLook& look, float scale);
    // The plate's pixels that read the render's `valid` pixels (rows from the top).
    Rect plateRect(const Rect& valid) const;
    void makeFramebuffer(Target& t, const char* what);
    // The composite into `output`.
    void draw(GLuint object, GLuint shadow, const PlateLook& look, float scale, std::uint32_t seed);
};

GpuPlateComposite::GpuPlateComposite() : mImpl(std::make_unique<Impl>()) {}
GpuPlateComposite::~GpuPlateComposite() = default;

void GpuPlateComposite::setPlate(const ImageRGBA& plate) {
    Impl& m = *mImpl;
    if (plate.empty()) throw Error("composite: the plate is empty");
    if (!m.plate.id() || m.plateWidth != plate.width() || m.plateHeight != plate.height()) {
        m.plate = gpu::createTexture(GL_TEXTURE_2D);
        glTextureStorage2D(m.plate.id(), 1, GL_RGBA32F, plate.width(), plate.height());
        m.plateWidth = plate.width(), m.plateHeight = plate.height();
    }
    glTextureSubImage2D(m.plate.id(), 0, 0, 0, plate.width(), plate.height(), GL_RGBA, GL_FLOAT,
                        plate.data());
    // Its 8-bit codes, once per plate: what the output keeps wherever the layers leave the plate alone.
    if (m.codes.width != plate.width() || m.codes.height != plate.height() || !m.codes.fbo.id()) {
        allocate(m.codes, GL_RGBA8, plate.width(), plate.height());
        m.makeFramebuffer(m.codes, "plate codes");
    }
    const PassState state(m.vao.id());
    glBindFramebuffer(GL_FRAMEBUFFER, m.codes.fbo.id());
    glViewport(0, 0, plate.width(), plate.height());
    glUseProgram(m.encode.id());
    glBindTextureUnit(0, m.plate.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    gpu::checkGlError("GpuPlateComposite::setPlate");
}

void GpuPlateComposite::setLens(const LensMap* lens) {
    Impl& m = *mImpl;
    m.hasLens = lens != nullptr;
    if (!lens) return;
    m.plateSource = lens->plateSource;
    // Where the model has no inverse (NaN): a place outside every render, which the shader leaves alone.
    std::vector<glm::vec2> source(lens->source);
    for (glm::vec2& s : source)
        if (!(std::isfinite(s.x) && std::isfinite(s.y))) s = glm::vec2(-1.0f);
    m.lens = gpu::createTexture(GL_TEXTURE_2D);
    glTextureStorage2D(m.lens.id(), 1, GL_RG32F, lens->width, lens->height);
    glTextureSubImage2D(m.lens.id(), 0, 0, 0, lens->width, lens->height, GL_RG, GL_FLOAT, source.data());
    m.lensWidth = lens->width, m.lensHeight = lens->height;
    m.renderWidth = lens->renderWidth, m.renderHeight = lens->renderHeight;
    gpu::checkGlError("GpuPlateComposite::setLens");
}

void GpuPlateComposite::Impl::makeFramebuffer(Target& t, const char* what) {
    t.fbo = gpu::createFramebuffer();
    glNamedFramebufferTexture(t.fbo.id(), GL_COLOR_ATTACHMENT0, t.texture.id(), 0);
    gpu::checkFramebuffer(t.fbo.id(), what);
}

Rect GpuPlateComposite::Impl::touchedRect(GLuint object, GLuint shadow, int h, const PlateLook& look,
                                          float scale) {
    const int none[4] = {1 << 30, 1 << 30, -1, -1};
    glNamedBufferSubData(bounds.id(), 0, sizeof none, none);
    glUseProgram(touched.program.id());
    touched.look.set(look, scale);
    glBindTextureUnit(0, object);
    glBindTextureUnit(1, shadow);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, bounds.id());
    glDispatchCompute(static_cast<GLuint>((h + 63) / 64), 1, 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    int b[4];
    glGetNamedBufferSubData(bounds.id(), 0, sizeof b, b);
    return {b[0], b[1], b[2], b[3]};
}

Rect GpuPlateComposite::Impl::plateRect(const Rect& valid) const {
    // The render's rectangle seen in the plate: bounded by where its border lands (the lens is smooth
    // and one to one), grown by the bilinear sample's reach.
    Rect out{lensWidth, lensHeight, -1, -1};
    const auto add = [&](int x, int y) {
        const glm::vec2 q = plateSource[static_cast<std::size_t>(y) * renderWidth + x];
        if (!(std::isfinite(q.x) && std::isfinite(q.y))) {
            out = {0, 0, lensWidth - 1, lensHeight - 1};
            return false;
        }
        out.x0 = std::min(out.x0, static_cast<int>(std::floor(q.x))),
        out.y0 = std::min(out.y0, static_cast<int>(std::floor(q.y)));
        out.x1 = std::max(out.x1, static_cast<int>(std::ceil(q.x))),
        out.y1 = std::max(out.y1, static_cast<int>(std::ceil(q.y)));
        return true;
    };
    for (int x = valid.x0; x <= valid.x1; ++x)
        if (!add(x, valid.y0) || !add(x, valid.y1)) return out;
    for (int y = valid.y0; y <= valid.y1; ++y)
        if (!add(valid.x0, y) || !add(valid.x1, y)) return out;
    return out.grown(2, lensWidth, lensHeight);
}

void GpuPlateComposite::Impl::blurLayers(GLuint object, GLuint shadow, int w, int h,
                                         const std::vector<float>& kernel, const Rect& where) {
    if (blurred[0][0].width != w || blurred[0][0].height != h || !blurFbo[0].id()) {
        for (int pass = 0; pass < 2; ++pass) {
            for (Target& t : blurred[pass]) allocate(t, GL_RGBA32F, w, h);
            blurFbo[pass] = gpu::createFramebuffer();
            const GLuint fbo = blurFbo[pass].id();
            glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, blurred[pass][0].texture.id(), 0);
            glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT1, blurred[pass][1].texture.id(), 0);
            const GLenum both[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
            glNamedFramebufferDrawBuffers(fbo, 2, both);
            gpu::checkFramebuffer(fbo, "plate blur");
        }
    }
    const int r = static_cast<int>(kernel.size()) - 1;
    glUseProgram(blur.program.id());
    blur.radius.set(r);
    blur.weights.set(std::span<const float>(kernel));
    glViewport(0, 0, w, h);
    glEnable(GL_SCISSOR_TEST);
    for (int pass = 0; pass < 2; ++pass) {
        // The horizontal pass also covers the rows the vertical one reads.
        scissor(pass == 0 ? Rect{where.x0, std::max(0, where.y0 - r), where.x1, std::min(h - 1, where.y1 + r)}
                          : where);
        glBindFramebuffer(GL_FRAMEBUFFER, blurFbo[pass].id());
        blur.vertical.set(pass);
        glBindTextureUnit(0, pass == 0 ? object : blurred[0][0].texture.id());
        glBindTextureUnit(1, pass == 0 ? shadow : blurred[0][1].texture.id());
        glDrawArrays(GL_TRIANGLES, 0, 3);
    }
    glDisable(GL_SCISSOR_TEST);
}

const std::vector<unsigned char>& GpuPlateComposite::composite(unsigned objectTexture, unsigned shadowTexture,
                                                               int renderWidth, int renderHeight,
                                                               const PlateLook& look, float objectScale,
                                                               std::uint32_t seed) {
    Impl& m = *mImpl;
    if (!m.plate.id()) throw Error("composite: no plate (setPlate first)");
    const int rw = m.hasLens ? m.renderWidth : m.plateWidth, rh = m.hasLens ? m.renderHeight : m.plateHeight;
    if (renderWidth != rw || renderHeight != rh)
        throw Error("composite: the layers are " + std::to_string(renderWidth) + "x" +
                    std::to_string(renderHeight) + " but the render is " + std::to_string(rw) + "x" +
                    std::to_string(rh));
    if (m.hasLens && (m.plateWidth != m.lensWidth || m.plateHeight != m.lensHeight))
        throw Error("composite: the plate's size is not the lens map's");
    const PassState state(m.vao.id());
    m.draw(objectTexture, shadowTexture, look, objectScale, seed);
    // The target holds the picture row 0 first: read as it is.
    m.bytes.resize(static_cast<std::size_t>(m.plateWidth) * m.plateHeight * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glGetTextureImage(m.output.texture.id(), 0, GL_RGBA, GL_UNSIGNED_BYTE,
                      static_cast<GLsizei>(m.bytes.size()), m.bytes.data());
    gpu::checkGlError("GpuPlateComposite::composite");
    return m.bytes;
}

void GpuPlateComposite::Impl::draw(GLuint object, GLuint shadow, const PlateLook& look, float scale,
                                   std::uint32_t seed) {
    const int rw = hasLens ? renderWidth : plateWidth, rh = hasLens ? renderHeight : plateHeight;
    if (output.width != plateWidth || output.height != plateHeight || !output.fbo.id()) {
        allocate(output, GL_RGBA8, plateWidth, plateHeight);
        makeFramebuffer(output, "plate composite");
    }
    // The plate's codes everywhere, then the composite where the layers touch it.
    glCopyImageSubData(codes.texture.id(), GL_TEXTURE_2D, 0, 0, 0, 0, output.texture.id(), GL_TEXTURE_2D, 0,
                       0, 0, 0, plateWidth, plateHeight, 1);
    const Rect touchedGl = touchedRect(object, shadow, rh, look, scale);
    if (touchedGl.empty()) return;
    const std::vector<float> kernel = blurKernel(blurToApply(look.blurSigma));
    const int r = static_cast<int>(kernel.size()) - 1;
    // The blur spreads the layers by its radius; the bilinear warp reads one pixel further.
    if (!kernel.empty()) {
        blurLayers(object, shadow, rw, rh, kernel, touchedGl.grown(r + 2, rw, rh));
        object = blurred[1][0].texture.id(), shadow = blurred[1][1].texture.id();
    }
    const Rect v = touchedGl.grown(std::max(r, 0) + 1, rw, rh);
    const Rect valid{v.x0, rh - 1 - v.y1, v.x1, rh - 1 - v.y0};  // rows from the top
    const Rect where = hasLens ? plateRect(valid) : valid;
    if (where.empty()) return;
    const CompositeProgram& p = hasLens ? lensed : plain;
    glUseProgram(p.program.id());
    p.look.set(look, scale);
    p.valid.set(glm::vec4(valid.x0, valid.y0, valid.x1, valid.y1));
    p.noiseOn.set(look.noise.peak() > 0.0f ? 1 : 0);
    p.noise.set(std::span<const glm::vec3>(look.noise.sigma));
    p.seed.set(seed);
    glBindTextureUnit(0, object);
    glBindTextureUnit(1, shadow);
    glBindTextureUnit(2, plate.id());
    glBindTextureUnit(4, codes.texture.id());
    if (hasLens) glBindTextureUnit(3, lens.id());
    glBindFramebuffer(GL_FRAMEBUFFER, output.fbo.id());
    glViewport(0, 0, plateWidth, plateHeight);
    glEnable(GL_SCISSOR_TEST);
    scissor(where);  // (the output's rows are the picture's, from the top)
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDisable(GL_SCISSOR_TEST);
}

}  // namespace arlight::capture
