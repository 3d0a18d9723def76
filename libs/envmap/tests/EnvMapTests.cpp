#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <glm/geometric.hpp>
#include <random>

#include "arlight/core/Error.h"
#include "arlight/core/Math.h"
#include "arlight/envmap/EnvMap.h"
#include "arlight/envmap/Synthetic.h"

namespace fs = std::filesystem;
using namespace arlight;
using namespace arlight::envmap;

namespace {
const Projection kAll[] = {Projection::LatLong, Projection::MirrorBall, Projection::Angular,
                           Projection::HorizontalCross, Projection::VerticalCross};

std::vector<glm::vec3> randomDirections(int n, unsigned seed = 7) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> g;
    std::vector<glm::vec3> out;
    while (static_cast<int>(out.size()) < n) {
        glm::vec3 d(g(rng), g(rng), g(rng));
        if (glm::length(d) > 1e-3f) out.push_back(glm::normalize(d));
    }
    return out;
}

// A smooth, positive test environment.
glm::vec3 smoothRadiance(const glm::vec3& d) {
    return glm::vec3(1.0f + 0.5f * d.x, 1.0f + 0.3f * d.y * d.z, 1.2f + 0.4f * d.y);
}

EnvMap makeEnv(Projection p, int size, glm::vec3 (*f)(const glm::vec3&)) {
    const glm::ivec2 dims = imageSizeFor(p, size);
    ImageRGB img(dims.x, dims.y, glm::vec3(0));
    EnvMap probe(img, p);
    for (int y = 0; y < dims.y; ++y)
        for (int x = 0; x < dims.x; ++x) {
            glm::vec3 d;
            if (probe.texelDirection(x, y, d)) img.at(x, y) = f(d);
        }
    return EnvMap(std::move(img), p);
}
}  // namespace

TEST(LatLong, ConventionHoldsWithOneBrightTexel) {
    // The documented convention: centre faces +X, u = 0.75 faces +Z, row 0 is the zenith.
    EXPECT_NEAR(directionToUv(Projection::LatLong, {1, 0, 0}).x, 0.5f, 1e-6f);
    EXPECT_NEAR(directionToUv(Projection::LatLong, {1, 0, 0}).y, 0.5f, 1e-6f);
    EXPECT_NEAR(directionToUv(Projection::LatLong, {0, 0, 1}).x, 0.75f, 1e-6f);
    EXPECT_NEAR(directionToUv(Projection::LatLong, {0, 0, -1}).x, 0.25f, 1e-6f);
    EXPECT_NEAR(directionToUv(Projection::LatLong, {0, 1, 0}).y, 0.0f, 1e-6f);
    // One bright texel in an 8x4 map at column 6, row 1: light arrives from its centre direction.
    ImageRGB img(8, 4, glm::vec3(0));
    img.at(6, 1) = glm::vec3(100.0f);
    const EnvMap env(img, Projection::LatLong);
    const float u = 6.5f / 8, v = 1.5f / 4;
    const float phi = static_cast<float>(TWO_PI) * (u - 0.5f), theta = PI_F * v;
    const glm::vec3 d(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
    glm::vec3 centre;
    ASSERT_TRUE(env.texelDirection(6, 1, centre));
    EXPECT_NEAR(glm::dot(centre, d), 1.0f, 1e-6f);
    EXPECT_NEAR(env.sample(d).r, 100.0f, 1e-3f);
    EXPECT_GT(d.z, 0.0f);  // column 6 of 8 lies toward +Z
    EXPECT_GT(d.y, 0.0f);  // row 1 of 4 lies above the horizon
    // A one-texel image is a constant environment.
    const EnvMap one(ImageRGB(1, 1, glm::vec3(3.0f)), Projection::LatLong);
    EXPECT_NEAR(one.texelSolidAngle(0, 0), FOUR_PI, 1e-9);
    EXPECT_NEAR(one.sample({0.3f, -0.2f, 0.9f}).g, 3.0f, 1e-6f);
}

TEST(Projections, DirectionUvRoundTrip) {
    for (Projection p : kAll) {
        for (const glm::vec3& d : randomDirections(2000)) {
            const glm::vec2 uv = directionToUv(p, d);
            glm::vec3 back;
            ASSERT_TRUE(uvToDirection(p, uv, back)) << projectionName(p);
            // The mirror ball squeezes the back pole into the rim: looser there.
            const float tol = p == Projection::MirrorBall && d.z < -0.99f ? 1e-2f : 2e-4f;
            EXPECT_NEAR(glm::dot(back, d), 1.0f, tol)
                << projectionName(p) << " " << d.x << "," << d.y << "," << d.z;
        }
    }
}

TEST(Projections, MirrorBallAndAngularCentres) {
    glm::vec3 d;
    ASSERT_TRUE(uvToDirection(Projection::MirrorBall, {0.5f, 0.5f}, d));
    EXPECT_NEAR(d.z, 1.0f, 1e-6f);  // centre reflects back toward the camera on +Z
    ASSERT_TRUE(uvToDirection(Projection::Angular, {0.5f, 0.5f}, d));
    EXPECT_NEAR(d.z, -1.0f, 1e-6f);  // angular map centre faces forward, -Z
    EXPECT_FALSE(uvToDirection(Projection::MirrorBall, {0.01f, 0.01f}, d));
    EXPECT_FALSE(uvToDirection(Projection::HorizontalCross, {0.1f, 0.1f}, d));  // empty cross cell
}

TEST(SolidAngle, EveryProjectionSumsToFourPi) {
    for (Projection p : kAll) {
        for (int size : {4, 17, 64}) {
            const glm::ivec2 dims = imageSizeFor(p, size);
            const EnvMap env(ImageRGB(dims.x, dims.y, glm::vec3(1)), p);
            double sum = 0.0;
            for (int y = 0; y < dims.y; ++y)
                for (int x = 0; x < dims.x; ++x) sum += env.texelSolidAngle(x, y);
            EXPECT_NEAR(sum, FOUR_PI, 1e-6 * FOUR_PI) << projectionName(p) << " size " << size;
        }
    }
}

TEST(SolidAngle, TexelsMatchFineNumericalIntegration) {
    // Independent estimate: count directions of a fine uniform sphere sampling falling in each texel.
    for (Projection p : kAll) {
        const glm::ivec2 dims = imageSizeFor(p, 8);
        const EnvMap env(ImageRGB(dims.x, dims.y, glm::vec3(1)), p);
        std::vector<double> hits(static_cast<std::size_t>(dims.x * dims.y), 0.0);
        const int n = 1000;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const double z = 1.0 - 2.0 * (i + 0.5) / n, phi = TWO_PI * (j + 0.5) / n,
                             r = std::sqrt(1 - z * z);
                const glm::vec3 d(static_cast<float>(r * std::cos(phi)), static_cast<float>(z),
                                  static_cast<float>(r * std::sin(phi)));
                const glm::vec2 uv = directionToUv(p, d);
                const int x = std::min(static_cast<int>(uv.x * dims.x), dims.x - 1),
                          y = std::min(static_cast<int>(uv.y * dims.y), dims.y - 1);
                hits[static_cast<std::size_t>(y * dims.x + x)] += FOUR_PI / (static_cast<double>(n) * n);
            }
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x)
                EXPECT_NEAR(env.texelSolidAngle(x, y), hits[static_cast<std::size_t>(y * dims.x + x)], 2e-3)
                    << projectionName(p) << " texel " << x << "," << y;
    }
}

TEST(Convert, RoundTripsThroughEveryProjection) {
    const EnvMap latlong = makeEnv(Projection::LatLong, 256, smoothRadiance);
    for (Projection p : kAll) {
        const EnvMap there = latlong.convert(
            p, p == Projection::LatLong
                   ? 256
                   : (p == Projection::HorizontalCross || p == Projection::VerticalCross ? 64 : 256));
        const EnvMap back = there.convert(Projection::LatLong, 256);
        double err = 0.0, maxErr = 0.0;
        int n = 0;
        for (const glm::vec3& d : randomDirections(4000, 3)) {
            if (p == Projection::MirrorBall && d.z < -0.9f) continue;  // the rim is badly sampled by design
            const glm::vec3 ref = smoothRadiance(d), got = back.sample(d);
            const double e = glm::length(got - ref) / glm::length(ref);
            err += e;
            maxErr = std::max(maxErr, e);
            ++n;
        }
        EXPECT_LT(err / n, 2e-3) << projectionName(p);  // stated tolerance: mean relative error < 0.2%
        EXPECT_LT(maxErr, 2e-2) << projectionName(p);   // and max < 2%
        // Energy is kept: the integral over the sphere matches within 1%.
        const glm::dvec3 a = latlong.integral(), b = there.integral();
        EXPECT_NEAR(b.x / a.x, 1.0, 1e-2) << projectionName(p);
    }
}

TEST(Convert, ShippedProbeKeepsItsEnergy) {
    const EnvMap park = loadEnvMap(fs::path(ARLIGHT_ASSET_DIR) / "hdri" / "park.exr");
    const glm::dvec3 ref = park.integral();
    for (Projection p : {Projection::HorizontalCross, Projection::Angular, Projection::MirrorBall}) {
        const EnvMap other = park.convert(p, p == Projection::HorizontalCross ? 128 : 512);
        const glm::dvec3 got = other.integral();
        // A sun of a few texels resampled bilinearly keeps its energy only to a few percent.
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c] / ref[c], 1.0, 0.04) << projectionName(p);
    }
}

TEST(Rotate, QuarterTurnAboutY) {
    const EnvMap env = makeEnv(Projection::LatLong, 128,
                               [](const glm::vec3& d) { return glm::vec3(std::max(0.0f, d.x) * 10.0f); });
    const EnvMap r = env.rotatedY(static_cast<float>(PI / 2));
    // Light that came from +X now comes from rotateY(+X, pi/2) = -Z.
    EXPECT_NEAR(r.sample({0, 0, -1}).r, 10.0f, 0.1f);
    EXPECT_NEAR(r.sample({1, 0, 0}).r, 0.0f, 0.3f);  // bilinear next to the lobe's edge
}

TEST(Faces, SixFaceFilesRoundTrip) {
    const fs::path dir = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "envmap";
    fs::create_directories(dir);
    const EnvMap cross = makeEnv(Projection::HorizontalCross, 16, smoothRadiance);
    saveEnvMap(dir / "sky_{face}.exr", cross);
    for (const char* tag : {"px", "nx", "py", "ny", "pz", "nz"})
        EXPECT_TRUE(fs::exists(dir / (std::string("sky_") + tag + ".exr")));
    const EnvMap back = loadEnvMap(dir / "sky_{face}.exr");
    ASSERT_EQ(back.projection(), Projection::HorizontalCross);
    for (const glm::vec3& d : randomDirections(200))
        EXPECT_NEAR(glm::length(back.sample(d) - cross.sample(d)), 0.0f, 1e-5f);
    // The +X face file holds what lies toward +X.
    const EnvMap vertical = cross.convert(Projection::VerticalCross, 16);
    for (const glm::vec3& d : randomDirections(200))
        EXPECT_NEAR(glm::length(vertical.sample(d) - smoothRadiance(d)), 0.0f, 2e-2f);
}

TEST(Load, RejectsWrongAspect) {
    const fs::path dir = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "envmap";
    fs::create_directories(dir);
    saveEnvMap(dir / "odd.exr", EnvMap(ImageRGB(5, 3, glm::vec3(1)), Projection::LatLong));
    EXPECT_THROW(loadEnvMap(dir / "odd.exr"), Error);
    EXPECT_THROW(loadEnvMap(dir / "odd.exr", Projection::LatLong), Error);
}

TEST(Synthetic, SunAndSkyIntegratesToItsParts) {
    // Sky and ground each fill a hemisphere (2 pi sr); each sun replaces them over its cap of 2 pi (1 - cos
    // s).
    const glm::vec3 up(0.0f, 1.0f, 0.0f), down = glm::normalize(glm::vec3(-0.5f, -0.4f, 0.6f));
    const double s1 = 0.05, s2 = 0.1;
    const envmap::SunAndSky desc{512,
                                 {{up, s1, glm::vec3(500.0f, 400.0f, 300.0f)}, {down, s2, glm::vec3(50.0f)}},
                                 glm::vec3(0.5f, 0.6f, 0.9f),
                                 glm::vec3(0.2f),
                                 8};
    const envmap::EnvMap env = envmap::sunAndSky(desc);
    glm::dvec3 sum(0.0);
    for (int y = 0; y < env.height(); ++y)
        for (int x = 0; x < env.width(); ++x)
            sum += glm::dvec3(env.image().at(x, y)) * env.texelSolidAngle(x, y);
    const double c1 = TWO_PI * (1 - std::cos(s1)), c2 = TWO_PI * (1 - std::cos(s2));
    const glm::dvec3 want = TWO_PI * glm::dvec3(desc.skyRadiance) + TWO_PI * glm::dvec3(desc.groundRadiance) +
                            c1 * (glm::dvec3(desc.suns[0].radiance) - glm::dvec3(desc.skyRadiance)) +
                            c2 * (glm::dvec3(desc.suns[1].radiance) - glm::dvec3(desc.groundRadiance));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[c] / want[c], 1.0, 1e-3) << "channel " << c;
    EXPECT_THROW(envmap::sunAndSky({7, {}, glm::vec3(1.0f), glm::vec3(1.0f), 8}), Error);
    EXPECT_THROW(
        envmap::sunAndSky(
            {64, {{glm::vec3(0.0f, 2.0f, 0.0f), 0.1, glm::vec3(1.0f)}}, glm::vec3(1.0f), glm::vec3(1.0f), 8}),
        Error);
}
TEST(Synthetic, SunDiscAreaHoldsAtThePoleAndElsewhere) {
    // A unit-radiance disc on black integrates to its cap's solid angle: exactly for a disc on the pole
    // (rows are circles about it), within 0.3% off it, and 1% for a disc under three texels across.
    for (double s : {0.02, 0.05, 0.1})
        for (int w : {256, 512, 1024})
            for (float up : {1.0f, 0.9f, 0.3f}) {
                const glm::vec3 d = glm::normalize(glm::vec3(std::sqrt(1.0f - up * up), up, 0.0f));
                const envmap::EnvMap env =
                    envmap::sunAndSky({w, {{d, s, glm::vec3(1.0f)}}, glm::vec3(0.0f), glm::vec3(0.0f), 8});
                const double ratio = env.integral().g / (TWO_PI * (1 - std::cos(s)));
                const double texels = 2.0 * s / (PI / (w / 2));
                EXPECT_NEAR(ratio, 1.0, up == 1.0f ? 1e-5 : (texels < 3.0 ? 1e-2 : 3e-3))
                    << "half-angle " << s << " width " << w << " y " << up;
            }
}
