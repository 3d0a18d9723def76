#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>

#include "arlight/core/Math.h"
#include "arlight/envmap/Prefilter.h"

using namespace arlight;
using namespace arlight::envmap;

TEST(Prefilter, WhiteFurnaceStaysWhiteAtEveryRoughness) {
    const EnvMap white(ImageRGB(64, 32, glm::vec3(1.0f)), Projection::LatLong);
    const PrefilteredCube cube = prefilterGgx(white, 32, 6, 64);
    ASSERT_EQ(cube.levels.size(), 6u);
    for (const CubeLevel& level : cube.levels)
        for (const ImageRGB& face : level)
            for (const glm::vec3& p : face.pixels()) ASSERT_NEAR(p.g, 1.0f, 1e-4f);
}

TEST(Prefilter, RoughLevelMatchesBruteForceLobeIntegral) {
    // Environment: a smooth lobe toward +X. Reference: the n.l-weighted GGX lobe (v = n) integrated over
    // every texel of a fine lat-long map, an independent quadrature of the same definition.
    auto radiance = [](const glm::vec3& d) {
        return glm::vec3(std::pow(std::max(0.0f, d.x), 4.0f) * 5.0f + 0.1f);
    };
    const int W = 512, H = 256;
    ImageRGB img(W, H);
    EnvMap probe(ImageRGB(W, H), Projection::LatLong);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            glm::vec3 d;
            probe.texelDirection(x, y, d);
            img.at(x, y) = radiance(d);
        }
    const EnvMap env(img, Projection::LatLong);
    const PrefilteredCube cube = prefilterGgx(env, 128, 5, 512);
    for (int level : {2, 3}) {
        const float roughness = cube.roughnessOf(level), alpha = roughness * roughness;
        for (const glm::vec3 n : {glm::normalize(glm::vec3(1, 0.3f, 0.2f)), glm::vec3(0, 1, 0)}) {
            double sum = 0.0, wsum = 0.0;
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W; ++x) {
                    glm::vec3 l;
                    env.texelDirection(x, y, l);
                    const double NoL = glm::dot(n, l);
                    if (NoL <= 0) continue;
                    const glm::vec3 h = glm::normalize(n + l);
                    // Distribution of l for v = n: D(h) NoH / (4 VoH) = D / 4 (VoH = NoH).
                    const double w = ggxD(glm::dot(n, h), alpha) / 4.0 * NoL * env.texelSolidAngle(x, y);
                    sum += w * img.at(x, y).r;
                    wsum += w;
                }
            const double ref = sum / wsum;
            const double got = sampleCube(cube.levels[static_cast<std::size_t>(level)], n).r;
            EXPECT_NEAR(got / ref, 1.0, 0.03) << "level " << level << " n.y " << n.y;
        }
    }
}

TEST(Dfg, MatchesHemisphereQuadrature) {
    // A + B is the directional albedo of GGX with F = 1; B alone weights by Schlick's (1 - VoH)^5.
    // Reference: midpoint quadrature of f cos over the hemisphere (no importance sampling).
    for (float roughness : {0.25f, 0.5f, 0.8f, 1.0f}) {
        for (float NoV : {0.2f, 0.5f, 0.9f}) {
            const double alpha = roughness * roughness;
            const glm::dvec3 v(std::sqrt(1.0 - NoV * NoV), 0.0, NoV);
            double a = 0.0, b = 0.0;
            const int nt = 800, np = 400;
            for (int i = 0; i < nt; ++i) {
                const double theta = (i + 0.5) / nt * PI / 2;
                for (int j = 0; j < np; ++j) {
                    const double phi = (j + 0.5) / np * TWO_PI;
                    const glm::dvec3 l(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                       std::cos(theta));
                    const glm::dvec3 h = glm::normalize(l + v);
                    const double f = ggxD(h.z, alpha) * smithGgxCorrelatedV(NoV, l.z, alpha);
                    const double dw = std::sin(theta) * (PI / 2 / nt) * (TWO_PI / np);
                    const double fc = std::pow(1.0 - glm::dot(v, h), 5.0);
                    a += f * l.z * dw * (1 - fc);
                    b += f * l.z * dw * fc;
                }
            }
            const glm::vec2 got = integrateDfg(NoV, roughness, 4096);
            EXPECT_NEAR(got.x, a, 0.01) << "roughness " << roughness << " NoV " << NoV;
            EXPECT_NEAR(got.y, b, 0.01) << "roughness " << roughness << " NoV " << NoV;
        }
    }
}

TEST(Dfg, SmoothSurfaceReflectsEverything) {
    const glm::vec2 ab = integrateDfg(1.0f, 0.0f, 64);
    EXPECT_NEAR(ab.x + ab.y, 1.0f, 0.01f);
}
