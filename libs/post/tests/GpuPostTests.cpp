// The GPU post chain against its CPU reference (Post.h), pass by pass through the chain's configurations,
// on a headless context (llvmpipe where there is no GPU).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "arlight/gpu/Gl.h"
#include "arlight/gpu/GlTest.h"
#include "arlight/post/Adaptation.h"
#include "arlight/post/GpuPost.h"
#include "arlight/post/Post.h"

using namespace arlight;
using namespace arlight::post;

namespace {

using GpuPostTest = gpu::testing::GlTest;

// A frame with a sky-like gradient, a few bright lamps and a sun: odd size, so edges are exercised.
ImageRGBA testFrame(int w = 203, int h = 117) {
    ImageRGBA img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float t = static_cast<float>(y) / static_cast<float>(h);
            img.at(x, y) = glm::vec4(0.3f + 0.5f * t, 0.4f + 0.3f * t, 0.9f - 0.6f * t, 1.0f) *
                           (0.2f + 0.01f * (x % 17));
        }
    // A sun and two lamps, placed relative to the size (the frame may be small).
    const int sx = w * 3 / 4, sy = h / 4;
    for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) img.at(sx + dx, sy + dy) = glm::vec4(400.0f, 380.0f, 300.0f, 1.0f);
    img.at(w / 5, h * 2 / 3) = glm::vec4(60.0f, 20.0f, 10.0f, 1.0f);
    img.at(7, 5) = glm::vec4(30.0f, 30.0f, 90.0f, 1.0f);
    return img;
}

gpu::Texture upload(const ImageRGBA& img) {
    gpu::Texture t = gpu::createTexture(GL_TEXTURE_2D);
    glTextureStorage2D(t.id(), 1, GL_RGBA32F, img.width(), img.height());
    glTextureSubImage2D(t.id(), 0, 0, 0, img.width(), img.height(), GL_RGBA, GL_FLOAT, img.data());
    return t;
}

void compare(const ImageRGBA& gpu, const ImageRGBA& cpu, const std::string& what, double maxTol,
             double meanTol) {
    ASSERT_EQ(gpu.width(), cpu.width());
    double maxErr = 0, sum = 0;
    for (std::size_t i = 0; i < gpu.size(); ++i) {
        const glm::vec3 d = glm::abs(glm::vec3(gpu.data()[i] - cpu.data()[i]));
        const double e = std::max({d.r, d.g, d.b});
        ASSERT_TRUE(std::isfinite(e)) << what;
        maxErr = std::max(maxErr, e);
        sum += e;
    }
    const double mean = sum / static_cast<double>(gpu.size());
    std::printf("%-34s max %.2e mean %.2e\n", what.c_str(), maxErr, mean);
    EXPECT_LT(maxErr, maxTol) << what;
    EXPECT_LT(mean, meanTol) << what;
}

}  // namespace

TEST_F(GpuPostTest, ChainMatchesTheCpuReference) {
    const ImageRGBA frame = testFrame();
    const gpu::Texture tex = upload(frame);
    GpuPost gpuPost;
    struct Case {
        std::string name;
        PostSettings s;
    };
    std::vector<Case> cases;
    for (ToneOperator op :
         {ToneOperator::Reinhard, ToneOperator::Aces, ToneOperator::Neutral, ToneOperator::Linear}) {
        PostSettings s;
        s.exposure.op = op;
        cases.push_back({"tone curve", s});
    }
    PostSettings autoKey;
    autoKey.exposure.key.reset();
    autoKey.exposure.white.reset();
    cases.push_back({"automatic key and white", autoKey});
    PostSettings sampled;
    sampled.exposure.sampleGrid = 64;
    cases.push_back({"64 x 64 metering", sampled});
    PostSettings capped;  // (150 columns of the 203, every one of the 117 rows)
    capped.exposure.sampleGrid = 150;
    cases.push_back({"150 x 150 metering, rows capped", capped});
    PostSettings everyPixel;
    everyPixel.exposure.sampleGrid = 0;
    cases.push_back({"metering every pixel", everyPixel});
    PostSettings manual;
    manual.exposure.manual = true;
    manual.exposure.ev = 1.5f;
    cases.push_back({"manual exposure", manual});
    PostSettings paper;
    paper.bloom.mode = BloomMode::Paper;
    cases.push_back({"paper bloom", paper});
    PostSettings modern;
    modern.bloom.mode = BloomMode::Modern;
    cases.push_back({"modern bloom", modern});
    for (GlarePreset g : {GlarePreset::Cross, GlarePreset::Snow, GlarePreset::Sunny}) {
        PostSettings s;
        s.glare = glarePreset(g);
        cases.push_back({"glare", s});
    }
    // The bright pass at half the frame (the first level), at a quarter with a halving after it (the third),
    // each with the glare sharing it.
    for (int level : {1, 3}) {
        PostSettings levels;
        levels.bloom.mode = BloomMode::Paper;
        levels.bloom.firstLevel = level;
        levels.glare = glarePreset(GlarePreset::Cross);
        cases.push_back({"paper bloom from level " + std::to_string(level) + ", glare", levels});
    }
    // Blurs in passes of their own (sigma 10: radius 30, one a pass), and five in one (sigma 1.5).
    PostSettings wide = paper;
    wide.bloom.sigma = 10.0f;
    wide.bloom.iterations = 3;
    cases.push_back({"paper bloom, three blurs of sigma 10", wide});
    PostSettings five = paper;
    five.bloom.sigma = 1.5f;
    five.bloom.iterations = 5;
    cases.push_back({"paper bloom, five blurs of sigma 1.5", five});
    // No blur: the second level added to the first by a pass of its own.
    PostSettings unblurred = paper;
    unblurred.bloom.iterations = 0;
    cases.push_back({"paper bloom, no blur", unblurred});
    PostSettings all;
    all.bloom.mode = BloomMode::Paper;
    all.glare = glarePreset(GlarePreset::Sunny);
    all.exposure.key.reset();
    cases.push_back({"bloom, glare, automatic key", all});
    for (const Case& c : cases) {
        gpuPost.process(tex.id(), frame.width(), frame.height(), c.s);
        const Exposure ge = gpuPost.readExposure();
        const Exposure ce = computeExposure(measureLuminance(frame, c.s.exposure.sampleGrid), c.s.exposure);
        EXPECT_NEAR(ge.scale / ce.scale, 1.0, 1e-4) << c.name;
        if (ce.white < 1e20f) {
            EXPECT_NEAR(ge.white / ce.white, 1.0, 1e-4) << c.name;
        }
        // The intermediates (half floats on a GPU) against float: display values within a few 1e-3.
        compare(gpuPost.readResult(), applyPost(frame, c.s, ce), c.name, 1e-2, 1e-3);
    }
}

TEST_F(GpuPostTest, AdaptationFollowsTheCpu) {
    // Frames alternating between two brightnesses: the GPU state follows EyeAdaptation step by step.
    const ImageRGBA bright = testFrame(64, 32);
    ImageRGBA dark = bright;
    for (glm::vec4& p : dark.pixels()) p = glm::vec4(glm::vec3(p) * 0.05f, 1.0f);
    const gpu::Texture tb = upload(bright), td = upload(dark);
    GpuPost gpuPost;
    gpuPost.setAdaptation(0.5f, 0.2f);
    EyeAdaptation cpu(0.5f, 0.2f);
    PostSettings s;
    for (int frame = 0; frame < 40; ++frame) {
        const bool isDark = (frame / 10) % 2 == 1;
        const ImageRGBA& img = isDark ? dark : bright;
        gpuPost.process((isDark ? td : tb).id(), img.width(), img.height(), s, 1.0f / 30.0f);
        const float target = computeExposure(measureLuminance(img, 0), s.exposure).scale;
        const float want = cpu.update(target, 1.0f / 30.0f);
        ASSERT_NEAR(gpuPost.readExposure().scale / want, 1.0, 1e-4) << "frame " << frame;
    }
}

TEST_F(GpuPostTest, GlareIsDrawnNearItsSourcesAloneAndKeepsNothingOfTheFrameBefore) {
    // The streak passes draw only the box of the bright pass's non-zero texels, grown by their reach: the
    // frame with a sun, then one with no texel above the glare's threshold (no streak may be left of the
    // sun's), then two lamps in opposite corners (the box the whole frame, the streaks leaving it), with the
    // streaks in an image of their own and added onto the paper bloom's.
    const ImageRGBA sun = testFrame();
    ImageRGBA dim = sun;
    for (glm::vec4& p : dim.pixels()) p = glm::vec4(glm::min(glm::vec3(p), glm::vec3(0.5f)), 1.0f);
    ImageRGBA corners = dim;
    corners.at(0, 0) = glm::vec4(500.0f, 400.0f, 300.0f, 1.0f);
    corners.at(corners.width() - 1, corners.height() - 2) = glm::vec4(200.0f, 300.0f, 500.0f, 1.0f);
    struct Frame {
        const char* name;
        const ImageRGBA* image;
        gpu::Texture texture;
    };
    const Frame frames[] = {
        {"sun", &sun, upload(sun)}, {"no glare", &dim, upload(dim)}, {"corners", &corners, upload(corners)}};
    for (BloomMode bloom : {BloomMode::Off, BloomMode::Paper}) {
        PostSettings s;
        s.bloom.mode = bloom;
        s.glare = glarePreset(GlarePreset::Cross);
        GpuPost gpuPost;
        for (const Frame& f : frames) {
            gpuPost.process(f.texture.id(), f.image->width(), f.image->height(), s);
            const Exposure e = computeExposure(measureLuminance(*f.image, s.exposure.sampleGrid), s.exposure);
            compare(gpuPost.readResult(), applyPost(*f.image, s, e),
                    std::string(f.name) + (bloom == BloomMode::Off ? "" : ", bloom"), 1e-2, 1e-3);
        }
    }
}
