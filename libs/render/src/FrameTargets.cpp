#include "FrameTargets.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <glm/gtc/packing.hpp>
#include <string>
#include <utility>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#include <immintrin.h>
#endif

#include "arlight/core/Error.h"
#include "arlight/core/Parallel.h"
#include "arlight/gpu/Context.h"
#include "arlight/io/ImageIO.h"

namespace arlight::render {

namespace {

gpu::Renderbuffer makeRenderbuffer(GLenum format, int width, int height, int samples) {
    GLuint id = 0;
    glCreateRenderbuffers(1, &id);
    if (samples > 0)
        glNamedRenderbufferStorageMultisample(id, samples > 1 ? samples : 0, format, width, height);
    else
        glNamedRenderbufferStorage(id, format, width, height);
    return gpu::Renderbuffer(id);
}

void makeTarget(GLenum format, int width, int height, gpu::Texture& tex, gpu::Framebuffer& fbo,
                const char* name) {
    tex = gpu::createTexture(GL_TEXTURE_2D);
    glTextureStorage2D(tex.id(), 1, format, width, height);
    glTextureParameteri(tex.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(tex.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    fbo = gpu::createFramebuffer();
    glNamedFramebufferTexture(fbo.id(), GL_COLOR_ATTACHMENT0, tex.id(), 0);
    gpu::checkFramebuffer(fbo.id(), name);
}

}  // namespace

void FrameTargets::resize(int width, int height, int samples) {
    GLint maxSize = 0, maxSamples = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
    glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    if (width < 1 || height < 1) throw Error("frame size " + size + " is empty");
    if (width > maxSize || height > maxSize)
        throw Error("frame size " + size + " exceeds the GPU's limit of " + std::to_string(maxSize));
    const std::int64_t budget = io::pixelBudget();
    if (static_cast<std::int64_t>(width) * height > budget)
        throw Error("frame size " + size + " is beyond the pixel budget of " + std::to_string(budget) +
                    " (ARLIGHT_MAX_PIXELS)");
    samples = std::clamp(samples, 1, std::max(1, maxSamples));
    if (width == mWidth && height == mHeight && samples == mSamples && mMsaaFbo.id()) return;
    mWidth = width, mHeight = height, mSamples = samples;
    try {
        allocate(width, height, samples);
    } catch (const Error& e) {
        // What the frame asks of the GPU: half-float colour and depth per sample, then the resolved copies
        // (two half-float colours, a depth, the 8-bit display).
        const double gb = static_cast<double>(width) * height * (12.0 * samples + 24.0) / 1e9;
        char need[32];
        std::snprintf(need, sizeof need, "%.1f GB", gb);
        mWidth = mHeight = mSamples = 0;
        throw Error("frame size " + size + " with " + std::to_string(samples) + " samples (about " + need +
                    " of GPU memory): " + e.what());
    }
}

void FrameTargets::allocate(int width, int height, int samples) {
    mMsaaColor = makeRenderbuffer(GL_RGBA16F, width, height, samples);
    mMsaaDepth = makeRenderbuffer(GL_DEPTH_COMPONENT24, width, height, samples);
    mMsaaFbo = gpu::createFramebuffer();
    glNamedFramebufferRenderbuffer(mMsaaFbo.id(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, mMsaaColor.id());
    glNamedFramebufferRenderbuffer(mMsaaFbo.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, mMsaaDepth.id());
    gpu::checkFramebuffer(mMsaaFbo.id(), "multisampled HDR");
    makeTarget(GL_RGBA16F, width, height, mResolveTex, mResolveFbo, "resolved HDR");
    makeTarget(GL_RGBA16F, width, height, mKeptTex, mKeptFbo, "kept HDR");
    // One-sample depth for the depth pass, and the depth of both one-sample colours.
    mDepthResolved = makeRenderbuffer(GL_DEPTH_COMPONENT24, width, height, 0);
    for (const gpu::Framebuffer* fbo : {&mResolveFbo, &mKeptFbo}) {
        glNamedFramebufferRenderbuffer(fbo->id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, mDepthResolved.id());
        gpu::checkFramebuffer(fbo->id(), "one-sample HDR");
    }
    mDepthFbo = gpu::createFramebuffer();
    glNamedFramebufferRenderbuffer(mDepthFbo.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, mDepthResolved.id());
    glNamedFramebufferDrawBuffer(mDepthFbo.id(), GL_NONE);
    glNamedFramebufferReadBuffer(mDepthFbo.id(), GL_NONE);
    gpu::checkFramebuffer(mDepthFbo.id(), "resolved depth");
    makeTarget(GL_RGBA8, width, height, mDisplayTex, mDisplayFbo, "display");
    mBackground = gpu::Renderbuffer();  // (allocated by the first keepBackground at this size)
    mBackgroundFbo = gpu::Framebuffer();
    mVisibilityTex = gpu::Texture();  // (allocated by the first visibilityFramebuffer at this size)
    mVisibilityFbo = gpu::Framebuffer();
    ++mGeneration;
    gpu::checkGlError("Renderer::resize");
}

GLuint FrameTargets::visibilityFramebuffer() {
    if (mSamples != 1) throw Error("FrameTargets: the visibility kept on screen needs one sample a pixel");
    if (!mVisibilityFbo.id()) {
        mVisibilityTex = gpu::createTexture(GL_TEXTURE_2D);
        glTextureStorage2D(mVisibilityTex.id(), 1, GL_RGBA8, mWidth, mHeight);
        glTextureParameteri(mVisibilityTex.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTextureParameteri(mVisibilityTex.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        mVisibilityFbo = gpu::createFramebuffer();
        glNamedFramebufferRenderbuffer(mVisibilityFbo.id(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                       mMsaaColor.id());
        glNamedFramebufferTexture(mVisibilityFbo.id(), GL_COLOR_ATTACHMENT1, mVisibilityTex.id(), 0);
        glNamedFramebufferRenderbuffer(mVisibilityFbo.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                       mMsaaDepth.id());
        const GLenum both[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
        glNamedFramebufferDrawBuffers(mVisibilityFbo.id(), 2, both);
        gpu::checkFramebuffer(mVisibilityFbo.id(), "visibility kept on screen");
    }
    return mVisibilityFbo.id();
}

void FrameTargets::keepBackground() {
    if (!mBackgroundFbo.id()) {
        mBackground = makeRenderbuffer(GL_RGBA16F, mWidth, mHeight, mSamples);
        mBackgroundFbo = gpu::createFramebuffer();
        glNamedFramebufferRenderbuffer(mBackgroundFbo.id(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                       mBackground.id());
        gpu::checkFramebuffer(mBackgroundFbo.id(), "background copy");
    }
    // (Equal sample counts: a copy, allowed between multisampled targets.)
    glBlitNamedFramebuffer(mMsaaFbo.id(), mBackgroundFbo.id(), 0, 0, mWidth, mHeight, 0, 0, mWidth, mHeight,
                           GL_COLOR_BUFFER_BIT, GL_NEAREST);
}

bool FrameTargets::restoreBackground() const {
    if (!mBackgroundFbo.id()) return false;
    glBlitNamedFramebuffer(mBackgroundFbo.id(), mMsaaFbo.id(), 0, 0, mWidth, mHeight, 0, 0, mWidth, mHeight,
                           GL_COLOR_BUFFER_BIT, GL_NEAREST);
    return true;
}

void FrameTargets::resolve() const {
    glBlitNamedFramebuffer(mMsaaFbo.id(), mResolveFbo.id(), 0, 0, mWidth, mHeight, 0, 0, mWidth, mHeight,
                           GL_COLOR_BUFFER_BIT, GL_NEAREST);
}

void FrameTargets::keepResolved() {
    std::swap(mResolveTex, mKeptTex);
    std::swap(mResolveFbo, mKeptFbo);
}

namespace {

// n half floats to floats: F16C where the CPU has it (one instruction for 8), glm's conversion elsewhere.
#if defined(__x86_64__) || defined(__i386__)
__attribute__((target("avx,f16c"))) void halfToFloatF16c(const std::uint16_t* in, float* out, std::size_t n) {
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8)
        _mm256_storeu_ps(out + i, _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(in + i))));
    for (; i < n; ++i) out[i] = glm::unpackHalf1x16(in[i]);
}
#endif

void halfToFloat(const std::uint16_t* in, float* out, std::size_t n) {
#if defined(__x86_64__) || defined(__i386__)
    // (F16C from CPUID leaf 1, ECX bit 29: clang's __builtin_cpu_supports does not know "f16c".)
    static const bool f16c = [] {
        unsigned a = 0, b = 0, c = 0, d = 0;
        return __builtin_cpu_supports("avx") && __get_cpuid(1, &a, &b, &c, &d) && (c & (1u << 29)) != 0;
    }();
    if (f16c) return halfToFloatF16c(in, out, n);
#endif
    for (std::size_t i = 0; i < n; ++i) out[i] = glm::unpackHalf1x16(in[i]);
}

}  // namespace

// Read as half floats, the targets' own format (a copy on llvmpipe, where asking for floats makes the
// driver convert every texel on one thread), converted and flipped on every thread.
ImageRGBA FrameTargets::read(GLuint texture) const {
    ImageRGBA img(mWidth, mHeight);
    std::vector<std::uint16_t> raw(img.size() * 4);
    glGetTextureImage(texture, 0, GL_RGBA, GL_HALF_FLOAT,
                      static_cast<GLsizei>(raw.size() * sizeof(std::uint16_t)), raw.data());
    const std::size_t row = static_cast<std::size_t>(mWidth) * 4;
    parallelFor(
        mHeight,
        [&](std::int64_t y) {
            halfToFloat(&raw[static_cast<std::size_t>(mHeight - 1 - y) * row],
                        &img.at(0, static_cast<int>(y)).x, row);
        },
        16);
    return img;
}

void FrameTargets::resolveDepth() const {
    glBlitNamedFramebuffer(mMsaaFbo.id(), mDepthFbo.id(), 0, 0, mWidth, mHeight, 0, 0, mWidth, mHeight,
                           GL_DEPTH_BUFFER_BIT, GL_NEAREST);
}

Image<float> FrameTargets::readDepth(const Camera& camera) const {
    std::vector<float> d(static_cast<std::size_t>(mWidth) * mHeight);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, mDepthFbo.id());
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, mWidth, mHeight, GL_DEPTH_COMPONENT, GL_FLOAT, d.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    Image<float> out(mWidth, mHeight);
    const double n = camera.nearPlane, f = camera.farPlane;
    for (int y = 0; y < mHeight; ++y)
        for (int x = 0; x < mWidth; ++x) {
            const double z = d[static_cast<std::size_t>(mHeight - 1 - y) * mWidth + x];
            out.at(x, y) =
                z >= 1.0 ? 1e10f : static_cast<float>(2.0 * n * f / ((f + n) - (2.0 * z - 1.0) * (f - n)));
        }
    return out;
}

std::vector<unsigned char> FrameTargets::readDisplay() const {
    std::vector<unsigned char> raw(static_cast<std::size_t>(mWidth) * mHeight * 4), out(raw.size());
    glGetTextureImage(mDisplayTex.id(), 0, GL_RGBA, GL_UNSIGNED_BYTE, static_cast<GLsizei>(raw.size()),
                      raw.data());
    const std::size_t row = static_cast<std::size_t>(mWidth) * 4;
    for (int y = 0; y < mHeight; ++y)
        std::memcpy(&out[static_cast<std::size_t>(y) * row],
                    &raw[static_cast<std::size_t>(mHeight - 1 - y) * row], row);
    return out;
}

}  // namespace arlight::render
