// The post chain's CPU reference against analytic results: Gaussian spread of a point, energy of the modern
// bloom, the bright pass's threshold, Reinhard's key, adaptation half-lives, glare directions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <glm/common.hpp>
#include <numeric>
#include <string>
#include <tuple>

#include "arlight/core/Error.h"
#include "arlight/io/ImageIO.h"
#include "arlight/post/Adaptation.h"
#include "arlight/post/Post.h"

using namespace arlight;
using namespace arlight::post;

namespace {

double total(const ImageRGBA& img) {
    double s = 0;
    for (const glm::vec4& p : img.pixels()) s += p.g;
    return s;
}

ImageRGBA point(int w, int h, int x, int y, float value) {
    ImageRGBA img(w, h, glm::vec4(0, 0, 0, 1));
    img.at(x, y) = glm::vec4(value, value, value, 1);
    return img;
}

}  // namespace

TEST(Bloom, GaussianBlurOfAPointIsTheGaussian) {
    // Horizontal then vertical: the 2D kernel is the product of the 1D normalised Gaussians, and blurring
    // twice with sigma gives sigma * sqrt(2) (up to the kernel's truncation at 3 sigma).
    const float sigma = 2.0f;
    const ImageRGBA once = gaussianBlur(point(41, 41, 20, 20, 1.0f), sigma);
    const int r = 6;
    double norm = 0;
    for (int k = -r; k <= r; ++k) norm += std::exp(-0.5 * k * k / (sigma * sigma));
    for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
            const double want = std::exp(-0.5 * (dx * dx + dy * dy) / (sigma * sigma)) / (norm * norm);
            ASSERT_NEAR(once.at(20 + dx, 20 + dy).g, want, 1e-6) << dx << "," << dy;
        }
    EXPECT_NEAR(total(once), 1.0, 1e-5);
    // Repeating adds variances: twice the (truncated) kernel's variance.
    double kernelVar = 0;
    for (int k = -r; k <= r; ++k) kernelVar += k * k * std::exp(-0.5 * k * k / (sigma * sigma)) / norm;
    const ImageRGBA twice = gaussianBlur(once, sigma);
    double var = 0;
    for (int y = 0; y < 41; ++y)
        for (int x = 0; x < 41; ++x) var += twice.at(x, y).g * (x - 20) * (x - 20);
    EXPECT_NEAR(var, 2.0 * kernelVar, 1e-4);
    EXPECT_NEAR(kernelVar, sigma * sigma, 0.03 * sigma * sigma);
}

TEST(Bloom, RepeatedBlursInOnePassAreTheBlurRepeated) {
    // A pass standing for m blurs applies the kernel convolved with itself m times, cut at 3 sigma sqrt(m):
    // against blurring m times, the point's spread differs by the tails beyond the cut alone, and its
    // variance is m times the kernel's.
    const float sigma = 2.0f;
    const std::vector<std::vector<float>> two = repeatedGaussian(sigma, 2);
    ASSERT_EQ(two.size(), 1u);
    EXPECT_EQ(two[0].size(), 10u);  // radius ceil(6 sqrt(2)) = 9, where two blurs reach 12
    const ImageRGBA p = point(61, 61, 30, 30, 1.0f);
    const ImageRGBA once = separableBlur(p, two[0]), twice = gaussianBlur(gaussianBlur(p, sigma), sigma);
    double peak = 0, worst = 0, var = 0, kernelVar = 0;
    for (int y = 0; y < 61; ++y)
        for (int x = 0; x < 61; ++x) {
            peak = std::max(peak, double(twice.at(x, y).g));
            worst = std::max(worst, std::abs(double(once.at(x, y).g) - twice.at(x, y).g));
            var += once.at(x, y).g * (x - 30) * (x - 30);
        }
    EXPECT_LT(worst, 2e-3 * peak);
    EXPECT_NEAR(total(once), 1.0, 1e-5);
    const std::vector<float> base = repeatedGaussian(sigma, 1)[0];
    ASSERT_EQ(base.size(), 7u);
    for (int k = -6; k <= 6; ++k) kernelVar += k * k * base[static_cast<std::size_t>(std::abs(k))];
    EXPECT_NEAR(var, 2.0 * kernelVar, 0.01 * 2.0 * kernelVar);  // (the tails cut carry 0.6% of it)
    // As many blurs a pass as the widest pass allows: sigma 10 (radius 30) is one a pass; sigma 3, five
    // blurs, one pass of radius ceil(9 sqrt(5)) = 21.
    EXPECT_EQ(repeatedGaussian(10.0f, 3).size(), 3u);
    const std::vector<std::vector<float>> five = repeatedGaussian(3.0f, 5);
    ASSERT_EQ(five.size(), 1u);
    EXPECT_EQ(five[0].size(), 22u);
    EXPECT_TRUE(repeatedGaussian(2.0f, 0).empty());
    EXPECT_THROW(repeatedGaussian(11.0f, 1), Error);
}

TEST(Bloom, PaperBloomLeavesAFrameBelowThresholdUnchanged) {
    ImageRGBA frame(64, 48);
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x) frame.at(x, y) = glm::vec4(0.01f * (x % 40), 0.3f, 0.004f * y, 1.0f);
    PostSettings s;
    s.bloom.mode = BloomMode::Paper;
    s.bloom.threshold = 1.0f;
    s.bloom.knee = 0.2f;  // the knee starts at 0.8: every value here is below
    s.exposure.manual = true;
    s.exposure.op = ToneOperator::Linear;
    const ImageRGBA with = applyPost(frame, s);
    s.bloom.mode = BloomMode::Off;
    const ImageRGBA without = applyPost(frame, s);
    for (std::size_t i = 0; i < with.size(); ++i) ASSERT_EQ(with.data()[i], without.data()[i]);
}

TEST(Bloom, PaperBloomSpreadsABrightPixelSymmetrically) {
    BloomSettings b;
    b.mode = BloomMode::Paper;
    const ImageRGBA add = bloom(point(64, 64, 31, 31, 100.0f), b);
    // Around the pixel centre (31.5, 31.5) in a 2x2-aligned grid the spread is symmetric about 31.5/32.
    EXPECT_GT(add.at(31, 31).g, add.at(31, 40).g);
    EXPECT_GT(add.at(31, 40).g, add.at(31, 50).g);
    EXPECT_NEAR(add.at(31 - 6, 31).g, add.at(31, 31 - 6).g, 1e-4 * add.at(31, 31).g);
}

TEST(Bloom, ModernChainConservesEnergy) {
    // A gradient with a patch at display white, near the middle and near a corner, on a frame whose mip
    // sizes stay even and on a 1280 x 720 one (where the 45- and 23-pixel levels clamp an edge texel
    // twice: the bias is at most 1 / size per odd level).
    for (auto [x, y, w, h] :
         {std::tuple{100, 60, 256, 128}, std::tuple{7, 5, 256, 128}, std::tuple{600, 300, 1280, 720}}) {
        ImageRGBA frame(w, h);
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i)
                frame.at(i, j) = glm::vec4(glm::vec3(0.02f + 0.3f * i / static_cast<float>(w)), 1);
        for (int dy = -4; dy <= 4; ++dy)
            for (int dx = -4; dx <= 4; ++dx) frame.at(x + dx, y + dy) = glm::vec4(1.0f, 1.0f, 1.0f, 1);
        BloomSettings b;
        b.mode = BloomMode::Modern;
        const ImageRGBA out = bloom(frame, b);
        EXPECT_NEAR(total(out) / total(frame), 1.0, 0.01) << "bright patch at " << x << "," << y;
    }
    // Karis' average damps a lone firefly on purpose: the chain keeps less of its energy.
    ImageRGBA firefly(203, 121, glm::vec4(0.05f, 0.05f, 0.05f, 1));
    firefly.at(100, 60) = glm::vec4(500.0f, 500.0f, 500.0f, 1);
    BloomSettings b;
    b.mode = BloomMode::Modern;
    EXPECT_LT(total(bloom(firefly, b)) / total(firefly), 0.8);
}

TEST(Exposure, UniformImageMapsItsLogAverageToTheKey) {
    for (float l : {1e-4f, 0.02f, 1.0f, 50.0f, 3e4f}) {
        const ImageRGBA img(16, 8, glm::vec4(l, l, l, 1));
        const LuminanceStats st = measureLuminance(img, 0);
        EXPECT_NEAR(st.logAverage / l, 1.0, 1e-5);  // luminance is floored at 1e-6 only
        ExposureSettings e;
        e.key = 0.25f;
        const Exposure x = computeExposure(st, e);
        EXPECT_NEAR(x.scale * l, 0.25f, 1e-5f) << l;
        // The 64 x 64 sampling of a uniform image is exact too.
        EXPECT_NEAR(measureLuminance(img, 64).logAverage, st.logAverage, 1e-9 * st.logAverage);
    }
}

TEST(Exposure, AGridWiderThanTheFrameReadsEachPixelOnceOnThatAxis) {
    // Luminance 2^(x + 7y) / 1000 at (x, y): every pixel's value is its own, so the statistics say which
    // pixels were read and how often.
    ImageRGBA img(5, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            const float l = std::exp2(static_cast<float>(x + 7 * y)) / 1000.0f;
            img.at(x, y) = glm::vec4(l, l, l, 1);
        }
    const LuminanceStats all = measureLuminance(img, 0);
    for (int grid : {5, 6, 64, 256}) {
        const LuminanceStats g = measureLuminance(img, grid);
        EXPECT_EQ(g.count, 15u) << grid;
        EXPECT_NEAR(g.logAverage, all.logAverage, 1e-6 * all.logAverage) << grid;
        EXPECT_EQ(g.low, all.low) << grid;
        EXPECT_EQ(g.high, all.high) << grid;
    }
    // Narrower on one axis only: 4 of the 5 columns (the cell centres 0.625, 1.875, 3.125, 4.375 fall in
    // columns 0, 1, 3, 4), every row.
    const LuminanceStats four = measureLuminance(img, 4);
    EXPECT_EQ(four.count, 12u);
    double logSum = 0.0;
    for (int y = 0; y < 3; ++y)
        for (int x : {0, 1, 3, 4}) logSum += x + 7 * y - std::log2(1000.0);
    EXPECT_NEAR(std::log2(four.logAverage), logSum / 12.0, 1e-4);
}

TEST(Exposure, AutomaticKeyAndWhite) {
    // A frame of two halves, 2^-4 and 2^4: log-average 1, percentiles 2^-4 and 2^4 (bin centres), so the
    // key is 0.18 (a centred histogram) and the white 1.5 * 2^(8 - 5) = 12.
    ImageRGBA img(64, 64);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const float l = x < 32 ? 0.0625f : 16.0f;
            img.at(x, y) = glm::vec4(l, l, l, 1);
        }
    const LuminanceStats st = measureLuminance(img, 0);
    EXPECT_NEAR(std::log2(st.low), -4.0, 0.16);
    EXPECT_NEAR(std::log2(st.high), 4.0, 0.16);
    EXPECT_NEAR(autoKey(st), 0.18f, 0.01f);
    EXPECT_NEAR(autoWhite(st, 1.0f), 16.0f, 0.5f);  // the guard: not below the exposed 99th percentile
    ExposureSettings e;
    e.key.reset();
    EXPECT_NEAR(computeExposure(st, e).scale, 0.18f, 0.01f);
}

TEST(Exposure, ToneCurves) {
    // Reinhard: L / (1 + L) with an infinite white, 1 at the white point; colour ratios kept.
    EXPECT_NEAR(toneMap(glm::vec3(1.0f), ToneOperator::Reinhard, 1e30f).g, 0.5f, 1e-6f);
    EXPECT_NEAR(toneMap(glm::vec3(4.0f), ToneOperator::Reinhard, 4.0f).g, 1.0f, 1e-6f);
    const glm::vec3 c = toneMap(glm::vec3(0.2f, 0.1f, 0.05f), ToneOperator::Reinhard, 1e30f);
    EXPECT_NEAR(c.r / c.g, 2.0f, 1e-5f);
    for (ToneOperator op :
         {ToneOperator::Reinhard, ToneOperator::Aces, ToneOperator::Neutral, ToneOperator::Linear}) {
        float previous = -1.0f;
        for (float v = 0.0f; v < 100.0f; v = v * 1.5f + 0.01f) {
            const float o = toneMap(glm::vec3(v), op, 10.0f).g;
            ASSERT_GE(o, previous) << "monotone";
            ASSERT_LE(o, 1.0f);
            previous = o;
        }
        EXPECT_EQ(toneMap(glm::vec3(0.0f), op, 10.0f), glm::vec3(0.0f));
    }
    // PBR Neutral leaves low values untouched (below its compression start, minus its toe offset 0.04).
    EXPECT_NEAR(toneMap(glm::vec3(0.5f), ToneOperator::Neutral, 1.0f).g, 0.46f, 1e-5f);
}

TEST(Adaptation, StepConvergesWithTheHalfLifeAtAnyFrameRate) {
    for (float fps : {30.0f, 120.0f}) {
        EyeAdaptation a(0.5f, 0.25f);
        a.update(1.0f, 0.0f);
        // Scene 8 times darker: the exposure must rise 3 stops, half of it after one brighten half-life.
        const int frames = static_cast<int>(std::round(0.5f * fps));
        for (int i = 0; i < frames; ++i) a.update(8.0f, 1.0f / fps);
        EXPECT_NEAR(std::log2(a.scale()), 1.5f, 1e-3f) << fps << " FPS";
        for (int i = 0; i < frames; ++i) a.update(8.0f, 1.0f / fps);
        EXPECT_NEAR(std::log2(a.scale()), 2.25f, 1e-3f) << fps << " FPS";
        // Back to bright: darkening uses its own (shorter) half-life; 3 stops times 2^(-t / 0.25).
        EyeAdaptation b(0.5f, 0.25f);
        b.update(8.0f, 0.0f);
        const int n = static_cast<int>(std::round(0.3f * fps));
        for (int i = 0; i < n; ++i) b.update(1.0f, 1.0f / fps);
        EXPECT_NEAR(std::log2(b.scale()), 3.0f * std::exp2(-(n / fps) / 0.25f), 1e-3f) << fps << " FPS";
    }
}

TEST(Glare, StreaksGoInExactlyTheConfiguredDirections) {
    for (GlarePreset preset : {GlarePreset::Cross, GlarePreset::Snow, GlarePreset::Sunny}) {
        GlareSettings g = glarePreset(preset);
        g.chromatic = false;
        const int n = 129, c = 64;
        const ImageRGBA out = glareStreaks(point(n, n, c, c, 1.0f), g);
        // Energy along each configured ray at distance 20..40 against rays half-way between them.
        auto along = [&](float angle) {
            double s = 0;
            for (int r = 20; r <= 40; ++r) {
                const int x = static_cast<int>(std::lround(c + r * std::cos(angle)));
                const int y = static_cast<int>(std::lround(c - r * std::sin(angle)));
                s += out.at(x, y).g;
            }
            return s;
        };
        for (int k = 0; k < g.streaks; ++k) {
            const float on = g.rotation + 2.0f * 3.14159265f * k / g.streaks;
            const float off = on + 3.14159265f / g.streaks;
            EXPECT_GT(along(on), 50.0 * along(off) + 1e-12)
                << "streak " << k << " of preset " << static_cast<int>(preset);
            EXPECT_GT(along(on), 0.0);
        }
    }
}

TEST(Post, NoNanFromBlackNanOrEmptyFrames) {
    for (float v : {0.0f, NAN, INFINITY}) {
        const ImageRGBA img(9, 7, glm::vec4(v, v, v, 1));
        PostSettings s;
        s.bloom.mode = BloomMode::Modern;
        s.glare = glarePreset(GlarePreset::Cross);
        s.exposure.key.reset();
        s.exposure.white.reset();
        const ImageRGBA out = applyPost(img, s);
        for (const glm::vec4& p : out.pixels()) ASSERT_TRUE(std::isfinite(p.r) && p.r >= 0 && p.r <= 1) << v;
    }
}

TEST(Exposure, ReinhardMatchesPfstmoOnShippedProbes) {
    // Debian's pfstmo (pfstmo_reinhard02, global operator, key 0.18; its white point is the largest
    // scaled luminance): the luminance of our curve with the same key and white, PSNR >= 40 dB.
    if (std::system("command -v pfsinexr >/dev/null && command -v pfstmo_reinhard02 >/dev/null && command -v "
                    "pfsoutexr >/dev/null") != 0)
        GTEST_FAIL() << "pfstools and pfstmo are not installed (scripts/install-deps.sh installs them)";
    const std::filesystem::path dir = std::filesystem::path(ARLIGHT_TEST_OUTPUT_DIR) / "post";
    std::filesystem::create_directories(dir);
    for (const char* name : {"apartment", "park", "studio", "sunset"}) {
        // The probe as we read it (NaN and negative texels already 0) with a floor of 1e-4, since pfstmo
        // takes the log of zero pixels; both operators see the same input.
        ImageRGBA hdr =
            io::readImage(std::filesystem::path(ARLIGHT_ASSET_DIR) / "hdri" / (std::string(name) + ".exr"));
        for (glm::vec4& p : hdr.pixels()) p = glm::vec4(glm::max(glm::vec3(p), glm::vec3(1e-4f)), 1.0f);
        const std::filesystem::path in = dir / (std::string(name) + "-in.exr"),
                                    out = dir / (std::string(name) + "-pfstmo.exr");
        io::writeImage(in, hdr, io::ExrPixelType::Float);
        hdr = io::readImage(in);
        const std::string cmd = "pfsinexr '" + in.string() +
                                "' | pfstmo_reinhard02 --key 0.18 | pfsoutexr '" + out.string() + "'";
        ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
        const ImageRGBA ref = io::readImage(out);
        ASSERT_EQ(ref.width(), hdr.width());
        ExposureSettings e;
        e.key = 0.18f;
        const Exposure x = computeExposure(measureLuminance(hdr, 0), e);
        float lmax = 0.0f;
        for (const glm::vec4& p : hdr.pixels()) lmax = std::max(lmax, luminance(glm::vec3(p)));
        const float white = x.scale * lmax;
        double se = 0;
        for (std::size_t i = 0; i < hdr.size(); ++i) {
            // The luminance curve (toneMap then scales the colour by Ld / L and clamps each channel to the
            // display, which pfstmo leaves to its output stage).
            const double ours = reinhardCurve(x.scale * luminance(glm::vec3(hdr.data()[i])), white);
            const double d = ours - luminance(glm::vec3(ref.data()[i]));
            se += d * d;
        }
        const double psnr = 10.0 * std::log10(1.0 / (se / static_cast<double>(hdr.size())));
        std::printf("%s: luminance PSNR against pfstmo_reinhard02 %.1f dB\n", name, psnr);
        EXPECT_GE(psnr, 40.0) << name;
    }
}
