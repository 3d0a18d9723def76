// The plate's look: its noise and blur recovered from synthetic plates with known values, and given to the
// object so that a crop of the object and a crop of the plate measure the same.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "arlight/capture/PlateLook.h"
#include "arlight/core/Color.h"

using namespace arlight;

namespace {

// Stored as 8-bit sRGB, as a photograph is.
ImageRGBA quantised(const ImageRGBA& img) {
    ImageRGBA out(img.width(), img.height());
    for (std::size_t i = 0; i < img.size(); ++i) {
        const glm::vec4 p = img.data()[i];
        out.data()[i] = glm::vec4(srgb8ToLinear(linearToSrgb8(p.r)), srgb8ToLinear(linearToSrgb8(p.g)),
                                  srgb8ToLinear(linearToSrgb8(p.b)), 1.0f);
    }
    return out;
}

// A smooth plate (encoded values from 0.1 to 0.9 across, gently varying down) with Gaussian noise of
// `sigma` per channel on the encoded values.
ImageRGBA noisyPlate(int w, int h, const glm::vec3& sigma, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> n(0.0f, 1.0f);
    ImageRGBA plate(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float e = 0.1f + 0.8f * static_cast<float>(x) / static_cast<float>(w - 1) +
                            0.02f * std::sin(static_cast<float>(y) * 0.05f);
            glm::vec4 p(1.0f);
            for (int c = 0; c < 3; ++c) p[c] = srgbToLinear(std::clamp(e + sigma[c] * n(rng), 0.0f, 1.0f));
            plate.at(x, y) = p;
        }
    return quantised(plate);
}

// A chessboard of 24-pixel squares turned by 10 degrees, 4 x 4 supersampled, blurred in linear light.
ImageRGBA blurredBoard(int w, int h, float sigma) {
    ImageRGBA board(w, h);
    const float c = std::cos(0.1745f), s = std::sin(0.1745f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float sum = 0.0f;
            for (int j = 0; j < 4; ++j)
                for (int i = 0; i < 4; ++i) {
                    const float px = static_cast<float>(x) + (static_cast<float>(i) + 0.5f) / 4.0f - 0.5f;
                    const float py = static_cast<float>(y) + (static_cast<float>(j) + 0.5f) / 4.0f - 0.5f;
                    const float u = c * px + s * py, v = -s * px + c * py;
                    const int cell =
                        static_cast<int>(std::floor(u / 24.0f)) + static_cast<int>(std::floor(v / 24.0f));
                    sum += (cell & 1) ? 0.8f : 0.04f;
                }
            board.at(x, y) = glm::vec4(glm::vec3(sum / 16.0f), 1.0f);
        }
    cv::Mat m(h, w, CV_32FC4, board.data());
    if (sigma > 0.0f) cv::GaussianBlur(m, m, cv::Size(0, 0), sigma, sigma, cv::BORDER_REFLECT);
    return quantised(board);
}

ImageRGBA crop(const ImageRGBA& img, int x0, int y0, int w, int h) {
    ImageRGBA out(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) out.at(x, y) = img.at(x0 + x, y0 + y);
    return out;
}

}  // namespace

TEST(PlateLook, NoiseIsRecoveredPerChannelAndBrightness) {
    for (const glm::vec3 sigma : {glm::vec3(0.01f, 0.015f, 0.03f), glm::vec3(0.04f)}) {
        const capture::NoiseModel m = capture::estimateNoise(noisyPlate(640, 360, sigma, 3));
        for (int b = 1; b < capture::NoiseModel::kBins - 1; ++b)
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(m.sigma[static_cast<std::size_t>(b)][c] / sigma[c], 1.0f, 0.1f)
                    << "bin " << b << " channel " << c;
    }
    // A clean plate has (nearly) none: only the 8-bit rounding's 1/sqrt(12) of a code.
    EXPECT_LT(capture::estimateNoise(noisyPlate(640, 360, glm::vec3(0.0f), 3)).peak(), 0.002f);
}

TEST(PlateLook, BlurIsRecoveredFromTheEdges) {
    // From a sharp photograph's 0.8 pixels to a soft 3 (below, the sampled edge is too short to say; above,
    // the board's 24-pixel squares start to blur into each other).
    for (const float sigma : {0.8f, 1.5f, 2.0f, 3.0f}) {
        SCOPED_TRACE(sigma);
        // The board's pixels integrate over their area (the 4 x 4 supersampling): a box of variance 1/12.
        const float expected = std::sqrt(sigma * sigma + 1.0f / 12.0f);
        EXPECT_NEAR(capture::estimateBlur(blurredBoard(480, 360, sigma)) / expected, 1.0f, 0.1f);
    }
    EXPECT_EQ(capture::estimateBlur(ImageRGBA(200, 200, glm::vec4(0.5f))), 0.0f) << "no edges: no estimate";
}

// With nothing rendered, the plate comes out bit for bit, whatever the look.
TEST(PlateLook, AnEmptyRenderLeavesThePlateAsItWas) {
    const ImageRGBA plate = noisyPlate(160, 120, glm::vec3(0.02f), 5);
    capture::PlateLook look;
    look.gains = {1.2f, 1.0f, 0.7f}, look.saturation = 0.3f, look.blurSigma = 2.0f;
    look.noise.sigma.fill(glm::vec3(0.03f));
    const ImageRGBA out =
        capture::compositeOverPlate(ImageRGBA(160, 120, glm::vec4(0.0f)),
                                    ImageRGBA(160, 120, glm::vec4(1.0f)), plate, nullptr, look, 1.0f, 9);
    for (std::size_t i = 0; i < plate.size(); ++i) ASSERT_EQ(out.data()[i], plate.data()[i]) << i;
}

// The object gets the plate's noise and blur: measured on the composite, a crop of the object reads as a
// crop of the plate (within 10%).
TEST(PlateLook, TheObjectTakesThePlatesNoiseAndBlur) {
    const int w = 480, h = 360;
    // A noisy plate: its noise measured, then given to a clean grey object covering the right half.
    const ImageRGBA plate = noisyPlate(w, h, glm::vec3(0.025f), 11);
    capture::PlateLook look;
    look.noise = capture::estimateNoise(plate);
    ImageRGBA object(w, h, glm::vec4(0.0f));
    for (int y = 0; y < h; ++y)
        for (int x = w / 2; x < w; ++x) object.at(x, y) = glm::vec4(glm::vec3(srgbToLinear(0.5f)), 1.0f);
    const ImageRGBA out =
        capture::compositeOverPlate(object, ImageRGBA(w, h, glm::vec4(1.0f)), plate, nullptr, look, 1.0f, 1);
    const float inObject =
        capture::estimateNoise(quantised(crop(out, w / 2 + 10, 10, w / 2 - 20, h - 20))).at(0.5f).g;
    const float inPlate = capture::estimateNoise(crop(plate, 10, 10, w / 2 - 20, h - 20)).at(0.5f).g;
    EXPECT_NEAR(inObject / inPlate, 1.0f, 0.1f) << inObject << " vs " << inPlate;

    // A blurred plate: a sharp object (a board drawn with its pixels' box filter, like 4x MSAA) over it
    // ends up as blurred as the plate.
    const ImageRGBA blurred = blurredBoard(w, h, 2.0f);
    capture::PlateLook soft;
    soft.blurSigma = capture::estimateBlur(blurred);
    const ImageRGBA sharp = blurredBoard(w, h, 0.0f);
    ImageRGBA board(w, h);
    for (std::size_t i = 0; i < board.size(); ++i)
        board.data()[i] = glm::vec4(glm::vec3(sharp.data()[i]), 1.0f);
    const ImageRGBA composite = capture::compositeOverPlate(
        board, ImageRGBA(w, h, glm::vec4(1.0f)), ImageRGBA(w, h, glm::vec4(0.3f)), nullptr, soft, 1.0f, 1);
    EXPECT_NEAR(capture::estimateBlur(composite) / soft.blurSigma, 1.0f, 0.1f);
}
