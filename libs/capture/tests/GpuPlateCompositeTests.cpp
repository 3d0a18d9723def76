// The plate's composite on the GPU (capture::GpuPlateComposite) against its CPU reference
// (capture::compositeOverPlate, encoded by io::encodeSrgb8): synthetic layers with the plate's whole look
// (colour, blur, noise), with and without a lens; the plate kept bit for bit where the object is off; and
// the renderer's own layers of the street demo.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "arlight/capture/GpuPlateComposite.h"
#include "arlight/capture/Lens.h"
#include "arlight/capture/PlateLook.h"
#include "arlight/core/Color.h"
#include "arlight/gpu/Context.h"
#include "arlight/gpu/Gl.h"
#include "arlight/gpu/GlTest.h"
#include "arlight/io/ImageIO.h"
#include "arlight/render/Renderer.h"
#include "arlight/render/Scene.h"
#include "arlight/render/SceneFile.h"

using namespace arlight;
namespace fs = std::filesystem;

namespace {

using GpuPlateCompositeTest = gpu::testing::GlTest;

// A layer as the renderer leaves it: an RGBA32F texture, row 0 at the bottom.
gpu::Texture layerTexture(const ImageRGBA& img) {
    std::vector<glm::vec4> flipped(img.size());
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x)
            flipped[static_cast<std::size_t>(img.height() - 1 - y) * img.width() + x] = img.at(x, y);
    gpu::Texture t = gpu::createTexture(GL_TEXTURE_2D);
    glTextureStorage2D(t.id(), 1, GL_RGBA32F, img.width(), img.height());
    glTextureSubImage2D(t.id(), 0, 0, 0, img.width(), img.height(), GL_RGBA, GL_FLOAT, flipped.data());
    return t;
}

std::uint32_t hash(std::uint32_t v) {
    v ^= v >> 16, v *= 0x7feb352dU, v ^= v >> 15, v *= 0x846ca68bU, v ^= v >> 16;
    return v;
}

// A plate of 8-bit codes (as a PNG gives it): a gradient with a fine pattern.
ImageRGBA plate8(int w, int h) {
    ImageRGBA p(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint32_t n = hash(static_cast<std::uint32_t>(y * w + x));
            glm::vec4 c(1.0f);
            for (int k = 0; k < 3; ++k)
                c[k] = srgb8ToLinear(
                    static_cast<std::uint8_t>((x * 200 / w + y * 40 / h + (n >> (8 * k)) % 16) % 256));
            p.at(x, y) = c;
        }
    return p;
}

// The object (a soft disc, HDR, premultiplied) and its shadow (a tinted darkening beside it), w x h, the
// disc's centre at `at` (a share of the frame).
void syntheticLayers(int w, int h, ImageRGBA& object, ImageRGBA& shadow, glm::vec2 at = {0.45f, 0.5f}) {
    object = ImageRGBA(w, h, glm::vec4(0.0f));
    shadow = ImageRGBA(w, h, glm::vec4(1.0f));
    const glm::vec2 c(at.x * w, at.y * h), s(c.x + 0.17f * w, c.y + 0.12f * h);
    const float r = 0.18f * h;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const glm::vec2 p(x + 0.5f, y + 0.5f);
            const float a = std::clamp(r - glm::length(p - c), 0.0f, 1.0f);
            if (a > 0.0f)
                object.at(x, y) = glm::vec4(a * glm::vec3(2.5f * x / w, 0.6f, 0.3f + 0.4f * y / h), a);
            const float d = glm::length((p - s) / glm::vec2(1.6f * r, 0.6f * r));
            if (d < 1.0f) shadow.at(x, y) = glm::vec4(glm::vec3(0.35f, 0.38f, 0.45f) + 0.6f * d, 1.0f);
        }
}

capture::PlateLook fullLook() {
    capture::PlateLook look{glm::vec3(1.2f, 0.95f, 0.8f), 0.4f, 1.3f, {}};
    for (int b = 0; b < capture::NoiseModel::kBins; ++b)
        look.noise.sigma[static_cast<std::size_t>(b)] =
            glm::vec3(0.01f + 0.002f * b, 0.012f, 0.02f - 0.001f * b);
    return look;
}

struct Agreement {
    int maxDiff = 0;
    double differing = 0.0;  // share of the touched pixels with any channel off by a code
    int touched = 0;
    int keptWrong = 0;  // pixels the CPU keeps as the plate's that the GPU does not
};

Agreement agree(const std::vector<unsigned char>& gpu, const ImageRGBA& cpu, const ImageRGBA& plate) {
    const std::vector<unsigned char> want = io::encodeSrgb8(cpu), kept = io::encodeSrgb8(plate);
    Agreement a;
    int differing = 0;
    for (std::size_t i = 0; i < cpu.size(); ++i) {
        bool asPlate = true, same = true;
        for (int k = 0; k < 4; ++k) {
            const std::size_t j = 4 * i + static_cast<std::size_t>(k);
            asPlate = asPlate && want[j] == kept[j] && cpu.data()[i][k] == plate.data()[i][k];
            a.maxDiff = std::max(a.maxDiff, std::abs(int(gpu[j]) - int(want[j])));
            same = same && gpu[j] == want[j];
        }
        if (asPlate) {
            a.keptWrong += same ? 0 : 1;
            continue;
        }
        ++a.touched;
        differing += same ? 0 : 1;
    }
    a.differing = a.touched ? static_cast<double>(differing) / a.touched : 0.0;
    std::printf(
        "GPU against CPU: %d pixels touched, %.4f%% off by a code, at most %d; %d kept pixels wrong\n",
        a.touched, 100.0 * a.differing, a.maxDiff, a.keptWrong);
    return a;
}

}  // namespace

TEST(PlateBlur, TheKernelIsOpenCvsGaussian) {
    for (float sigma : {0.3f, 0.53f, 1.2f, 3.7f}) {
        const std::vector<float> k = capture::blurKernel(sigma);
        const int r = static_cast<int>(k.size()) - 1;
        ASSERT_EQ(2 * r + 1, static_cast<int>(std::lround(8.0 * sigma + 1.0)) | 1) << sigma;
        double sum = k[0];
        for (int i = 1; i <= r; ++i) sum += 2.0 * k[static_cast<std::size_t>(i)];
        EXPECT_NEAR(sum, 1.0, 1e-6) << sigma;
        for (int i = 0; i <= r; ++i) {
            // The Gaussian's own shape, normalised (OpenCV's getGaussianKernel for these sizes).
            double norm = 0.0;
            for (int j = -r; j <= r; ++j) norm += std::exp(-0.5 * j * j / (double(sigma) * sigma));
            EXPECT_NEAR(k[static_cast<std::size_t>(i)],
                        std::exp(-0.5 * i * i / (double(sigma) * sigma)) / norm, 1e-6)
                << sigma << " offset " << i;
        }
    }
    EXPECT_TRUE(capture::blurKernel(0.01f).empty());
    EXPECT_EQ(capture::blurKernel(100.0f).size(), static_cast<std::size_t>(capture::kMaxBlurRadius) + 1);
}

TEST_F(GpuPlateCompositeTest, MatchesItsCpuReferenceWithTheWholeLook) {
    const int w = 320, h = 240;
    const ImageRGBA plate = plate8(w, h);
    const capture::PlateLook look = fullLook();
    capture::GpuPlateComposite gpu;
    gpu.setPlate(plate);
    gpu.setLens(nullptr);
    // Two frames: the object in the middle, then moved over the top left corner (the frame's edge, and
    // nothing of the last frame left behind).
    for (std::uint32_t seed : {1u, 7u}) {
        ImageRGBA object, shadow;
        syntheticLayers(w, h, object, shadow, seed == 1u ? glm::vec2(0.45f, 0.5f) : glm::vec2(0.05f, 0.1f));
        const gpu::Texture o = layerTexture(object), s = layerTexture(shadow);
        const std::vector<unsigned char>& got = gpu.composite(o.id(), s.id(), w, h, look, 1.5f, seed);
        const ImageRGBA want = capture::compositeOverPlate(object, shadow, plate, nullptr, look, 1.5f, seed);
        const Agreement a = agree(got, want, plate);
        EXPECT_GT(a.touched, 3000);
        EXPECT_LE(a.maxDiff, 1) << "seed " << seed;
        EXPECT_LT(a.differing, 0.002) << "seed " << seed;
        EXPECT_EQ(a.keptWrong, 0) << "the plate's own pixels, exactly";
    }
}

TEST_F(GpuPlateCompositeTest, MatchesItsCpuReferenceThroughALens) {
    // OpenCV's sample camera at a third of its size: the layers are the lens map's larger render.
    const capture::Calibration cal{
        178.69, 178.67, 114.12, 78.51, 213, 160, {-0.2651, -0.0467, 0.00183, -0.00031, 0.2523}};
    const capture::LensMap lens = capture::lensMap(cal);
    const ImageRGBA plate = plate8(lens.width, lens.height);
    ImageRGBA object, shadow;
    syntheticLayers(lens.renderWidth, lens.renderHeight, object, shadow);
    const capture::PlateLook look = fullLook();
    const gpu::Texture o = layerTexture(object), s = layerTexture(shadow);
    capture::GpuPlateComposite gpu;
    gpu.setPlate(plate);
    gpu.setLens(&lens);
    const std::vector<unsigned char>& got =
        gpu.composite(o.id(), s.id(), lens.renderWidth, lens.renderHeight, look, 1.0f, 3);
    const ImageRGBA want = capture::compositeOverPlate(object, shadow, plate, &lens, look, 1.0f, 3);
    const Agreement a = agree(got, want, plate);
    EXPECT_GT(a.touched, 3000);
    EXPECT_LE(a.maxDiff, 1);
    EXPECT_LT(a.differing, 0.002);
    EXPECT_EQ(a.keptWrong, 0);
    // Layers of the plate's size are not the lens map's render.
    EXPECT_THROW(gpu.composite(o.id(), s.id(), lens.width, lens.height, look, 1.0f, 3), Error);
}

TEST_F(GpuPlateCompositeTest, WithTheObjectOffThePlateIsKeptBitForBit) {
    const capture::Calibration cal{
        178.69, 178.67, 114.12, 78.51, 213, 160, {-0.2651, -0.0467, 0.00183, -0.00031, 0.2523}};
    const capture::LensMap lens = capture::lensMap(cal);
    const ImageRGBA plate = plate8(lens.width, lens.height);
    const std::vector<unsigned char> codes = io::encodeSrgb8(plate);
    capture::GpuPlateComposite gpu;
    gpu.setPlate(plate);
    for (const capture::LensMap* l : {static_cast<const capture::LensMap*>(nullptr), &lens}) {
        const int rw = l ? l->renderWidth : plate.width(), rh = l ? l->renderHeight : plate.height();
        const gpu::Texture o = layerTexture(ImageRGBA(rw, rh, glm::vec4(0.0f)));
        const gpu::Texture s = layerTexture(ImageRGBA(rw, rh, glm::vec4(1.0f)));
        gpu.setLens(l);
        EXPECT_EQ(gpu.composite(o.id(), s.id(), rw, rh, fullLook(), 4.0f, 9), codes) << (l ? "lens" : "none");
    }
}

TEST_F(GpuPlateCompositeTest, TheRenderersLayersCompositeAsOnTheCpu) {
    // The street demo: the bunny's layers, drawn once, composited on the GPU and, read back, on the CPU.
    const render::SceneDesc desc =
        render::readSceneFile(fs::path(ARLIGHT_ASSET_DIR) / "scenes" / "street.json");
    const render::Scene scene = render::loadScene(desc);
    render::Renderer r;
    render::applyScene(r, scene);
    r.projectSh();
    r.computeAo();
    const render::ArPasses layers = r.renderLayers(scene.camera, false);
    const render::LayerTextures t = r.layerTextures();
    ASSERT_EQ(t.width, scene.plate->width());
    capture::PlateLook look = fullLook();
    look.blurSigma = 0.8f;
    capture::GpuPlateComposite gpu;
    gpu.setPlate(*scene.plate);
    gpu.setLens(nullptr);
    const std::vector<unsigned char>& got =
        gpu.composite(t.object, t.shadow, t.width, t.height, look, 1.0f, 2);
    const ImageRGBA want =
        capture::compositeOverPlate(layers.object, layers.shadow, *scene.plate, nullptr, look, 1.0f, 2);
    const Agreement a = agree(got, want, *scene.plate);
    EXPECT_GT(a.touched, 5000) << "the bunny and its shadow";
    EXPECT_LE(a.maxDiff, 1);
    EXPECT_LT(a.differing, 0.002);
    EXPECT_EQ(a.keptWrong, 0);
    // A draw after the layers leaves no layers to composite.
    r.drawFrame(scene.camera);
    EXPECT_THROW((void)r.layerTextures(), Error);
}
