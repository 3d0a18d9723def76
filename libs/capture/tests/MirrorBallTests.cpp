// Mirror balls rendered by arlight's own renderer (an ideal mirror sphere in a known environment), cropped,
// detected and unwrapped back to that environment; two balls merged without their cameras.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>

#include "arlight/capture/MirrorBall.h"
#include "arlight/core/Color.h"
#include "arlight/core/Error.h"
#include "arlight/core/Math.h"
#include "arlight/gpu/GlTest.h"
#include "arlight/io/ImageIO.h"
#include "arlight/io/Shapes.h"
#include "arlight/render/Renderer.h"

namespace fs = std::filesystem;
using namespace arlight;

namespace {

using MirrorBallTest = gpu::testing::GlTest;

constexpr int kSize = 400;
constexpr float kDistance = 60.0f;

// The unit mirror sphere seen from a distant camera at `yaw`, framed so that its outline has radius
// `radius` pixels; returns the photo.
ImageRGB photographBall(const envmap::EnvMap& env, float yaw, double& radius) {
    render::Renderer r;
    r.resize(kSize, kSize, 4);
    render::EnvironmentSettings settings;
    settings.specularSize = 256;
    settings.specularLevels = 2;
    settings.specularSamples = 16;
    settings.lights.maxLights = 0;
    r.setEnvironment(env, settings);
    r.setMesh(io::uvSphere(1.0f, 192, 384), glm::mat4(1.0f));
    r.setMaterialOverride(render::MaterialOverride{glm::vec3(1.0f), 1.0f, 0.0f, 0.5f});
    render::AoOptions ao;
    ao.enabled = false;
    r.setAmbientOcclusion(ao);
    r.setShProjection(render::ShMethod::Exact, 1);
    const float halfFov = std::asin(1.0f / kDistance) * 1.15f;  // the ball fills 87% of the frame
    const render::Camera cam = render::Camera::orbit(glm::vec3(0.0f), yaw, 0.0f, kDistance, 2.0f * halfFov);
    r.render(cam);
    radius = std::tan(std::asin(1.0 / kDistance)) / std::tan(halfFov) * kSize / 2.0;
    const ImageRGBA hdr = r.readHdr();
    ImageRGB photo(kSize, kSize);
    for (std::size_t i = 0; i < photo.size(); ++i) photo.data()[i] = glm::vec3(hdr.data()[i]);
    return photo;
}

// Mean relative luminance error of `got` against `want` (both lat-long, same size) over the texels whose
// direction passes `use`; relative to at least a tenth of the probe's mean, so that near-black texels do
// not dominate.
template <class F>
double meanError(const envmap::EnvMap& got, const envmap::EnvMap& want, F&& use, int& count) {
    double sum = 0.0, mean = 0.0;
    for (const glm::vec3& p : want.image().pixels()) mean += luminance(p);
    mean /= static_cast<double>(want.image().size());
    count = 0;
    for (int y = 0; y < got.height(); ++y)
        for (int x = 0; x < got.width(); ++x) {
            glm::vec3 d;
            got.texelDirection(x, y, d);
            if (!use(d)) continue;
            const double a = luminance(got.image().at(x, y)), b = luminance(want.image().at(x, y));
            sum += std::abs(a - b) / std::max(b, 0.1 * mean);
            ++count;
        }
    return count ? sum / count : 1e9;
}

}  // namespace

TEST_F(MirrorBallTest, RenderedBallUnwrapsToItsEnvironment) {
    const envmap::EnvMap env = envmap::loadEnvMap(fs::path(ARLIGHT_ASSET_DIR) / "hdri" / "apartment.exr");
    double radius = 0.0;
    const ImageRGB photo = photographBall(env, 0.0f, radius);
    const capture::Circle truth{kSize / 2.0, kSize / 2.0, radius};

    // Detection finds the outline within a pixel, for a ball in front of a plain backdrop. (In front of its
    // own environment an ideal ball's rim reflects what is just behind it, and its outline all but
    // vanishes: then the circle is given.)
    ImageRGB backdrop = photo;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const double r = std::hypot(x + 0.5 - truth.cx, y + 0.5 - truth.cy);
            const float inside = static_cast<float>(std::clamp(truth.radius - r + 0.5, 0.0, 1.0));
            backdrop.at(x, y) = inside * photo.at(x, y) + (1.0f - inside) * glm::vec3(0.03f);
        }
    const capture::Circle found = capture::detectBall(backdrop);
    std::printf("ball: true centre (%.2f, %.2f) radius %.2f; detected (%.2f, %.2f) radius %.2f\n", truth.cx,
                truth.cy, truth.radius, found.cx, found.cy, found.radius);
    EXPECT_NEAR(found.cx, truth.cx, 1.0);
    EXPECT_NEAR(found.cy, truth.cy, 1.0);
    EXPECT_NEAR(found.radius, truth.radius, 1.0);

    // Unwrapped at the probe's width, both compared at a quarter of it (the same box filter on each).
    const capture::Unwrapped u = capture::unwrapBalls({{capture::cropBall(photo, truth), 0.0f}}, 512);
    const envmap::EnvMap got = u.env.convert(envmap::Projection::LatLong, 128),
                         want = env.convert(envmap::Projection::LatLong, 128);
    // Away from the rim (within 130 degrees of the camera's direction +Z).
    int count = 0;
    const double err = meanError(
        got, want, [](const glm::vec3& d) { return d.z > std::cos(130.0 * PI / 180.0); }, count);
    std::printf("one ball: mean relative error %.2f%% over %d texels within 130 degrees of the camera\n",
                100.0 * err, count);
    EXPECT_LT(err, 0.05);
    // The weight marks the camera's cap and the rim.
    const envmap::EnvMap grid(ImageRGB(512, 256), envmap::Projection::LatLong);
    int cap = 0, capZero = 0;
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 512; ++x) {
            glm::vec3 d;
            grid.texelDirection(x, y, d);
            if (d.z > std::cos(10.0 * PI / 180.0) || d.z < std::cos(175.0 * PI / 180.0)) {
                ++cap;
                capZero += u.weight.at(x, y) == 0.0f;
            }
        }
    EXPECT_GT(cap, 0);
    EXPECT_EQ(capZero, cap) << "the camera's cap and the rim have no confidence";
    if (HasFailure()) {
        const fs::path dir = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "capture";
        fs::create_directories(dir);
        envmap::saveEnvMap(dir / "unwrapped.exr", u.env);
    }
}

TEST_F(MirrorBallTest, TwoBallsNinetyDegreesApartMergeWithoutTheCamera) {
    const envmap::EnvMap env = envmap::loadEnvMap(fs::path(ARLIGHT_ASSET_DIR) / "hdri" / "apartment.exr");
    std::vector<capture::BallView> clean, withCamera;
    for (float yaw : {0.0f, static_cast<float>(PI / 2)}) {
        double radius = 0.0;
        ImageRGB photo = photographBall(env, yaw, radius);
        clean.push_back({capture::cropBall(photo, {kSize / 2.0, kSize / 2.0, radius}), yaw});
        // The camera's own reflection: a dark blob at the ball's centre (14 degrees: inside the 15-degree
        // cap).
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x)
                if (std::hypot(x + 0.5 - kSize / 2.0, y + 0.5 - kSize / 2.0) < 0.12 * radius)
                    photo.at(x, y) = glm::vec3(0.002f);
        withCamera.push_back({capture::cropBall(photo, {kSize / 2.0, kSize / 2.0, radius}), yaw});
    }
    const envmap::EnvMap merged =
        capture::unwrapBalls(withCamera, 512).env.convert(envmap::Projection::LatLong, 128);
    const envmap::EnvMap mergedClean =
        capture::unwrapBalls(clean, 512).env.convert(envmap::Projection::LatLong, 128);
    const envmap::EnvMap want = env.convert(envmap::Projection::LatLong, 128);
    int count = 0;
    // Everywhere except where both balls are near their rims, against the environment.
    const double all = meanError(
        merged, want, [](const glm::vec3& d) { return !(d.z < -0.77f && d.x < -0.77f); }, count);
    // Where the cameras were (+Z for the first, +X for the second): no trace of them.
    int camCount = 0;
    const double cams = meanError(
        merged, mergedClean, [](const glm::vec3& d) { return d.z > 0.9f || d.x > 0.9f; }, camCount);
    std::printf(
        "two balls: mean relative error %.2f%% over %d texels; the cameras' reflections change %.3f%% of the "
        "%d texels where they were\n",
        100.0 * all, count, 100.0 * cams, camCount);
    EXPECT_LT(all, 0.05);
    EXPECT_LT(cams, 0.002);
}

TEST(MirrorBall, BadCirclesAndImagesAreErrors) {
    const ImageRGB photo(64, 48, glm::vec3(0.5f));
    EXPECT_THROW(capture::cropBall(photo, {30, 20, 30}), Error);
    EXPECT_THROW(capture::cropBall(photo, {30, 20, 1}), Error);
    EXPECT_THROW(capture::detectBall(photo), Error);  // a flat grey image has no ball
    EXPECT_THROW(capture::unwrapBalls({}, 64), Error);
    EXPECT_THROW(
        capture::unwrapBalls({{envmap::EnvMap(ImageRGB(8, 4), envmap::Projection::LatLong), 0.0f}}, 64),
        Error);
}
