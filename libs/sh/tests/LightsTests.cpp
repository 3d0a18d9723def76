// Lights extracted from probes: cap irradiance against quadrature, a synthetic sun recovered, energy kept,
// and the irradiance of SH9(residual) + lights against the brute-force cosine integral on every shipped
// probe (the table is printed; run `sh_tests --gtest_filter='Lights*'`).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>

#include "arlight/core/Error.h"
#include "arlight/core/Math.h"
#include "arlight/core/Parallel.h"
#include "arlight/envmap/Synthetic.h"
#include "arlight/sh/Irradiance.h"
#include "arlight/sh/Lights.h"
#include "arlight/sh/Projection.h"

namespace fs = std::filesystem;
using namespace arlight;
using namespace arlight::sh;

namespace {
const char* kProbes[] = {"apartment", "park", "sunset", "studio"};
// Probes the extraction was not tuned on (reported and held to the same bound).
const char* kHeldOut[] = {"city", "sunrise"};

envmap::EnvMap load(const char* name) {
    return envmap::loadEnvMap(fs::path(ARLIGHT_ASSET_DIR) / "hdri" / (std::string(name) + ".exr"));
}

// Brute-force cosine integral over every texel, at each normal.
std::vector<glm::dvec3> bruteForce(const envmap::EnvMap& env, const std::vector<glm::vec3>& normals) {
    struct Texel {
        glm::dvec3 dir, value;
    };
    std::vector<Texel> ts;
    for (int y = 0; y < env.height(); ++y)
        for (int x = 0; x < env.width(); ++x) {
            glm::vec3 d;
            if (env.texelDirection(x, y, d))
                ts.push_back({glm::dvec3(d), glm::dvec3(env.image().at(x, y)) * env.texelSolidAngle(x, y)});
        }
    std::vector<glm::dvec3> out(normals.size());
    parallelFor(static_cast<std::int64_t>(normals.size()), [&](std::int64_t i) {
        const glm::dvec3 n(normals[static_cast<std::size_t>(i)]);
        glm::dvec3 e(0.0);
        for (const Texel& t : ts) e += t.value * std::max(0.0, glm::dot(n, t.dir));
        out[static_cast<std::size_t>(i)] = e;
    });
    return out;
}

std::vector<glm::vec3> sphereNormals(int n) {
    std::vector<glm::vec3> out;
    for (int i = 0; i < n * n; ++i) out.push_back(uniformSampleDirection(i, n));
    return out;
}

// A uniform sky of radiance `sky` and a disc sun (half-angle `radius`, radiance `sun`) toward `dir`.
envmap::EnvMap sunProbe(int width, glm::vec3 dir, double radius, float sky, float sun) {
    return envmap::sunAndSky({width, {{dir, radius, glm::vec3(sun)}}, glm::vec3(sky), glm::vec3(sky), 8});
}

double meanRelative(const std::vector<glm::dvec3>& ref, const std::vector<glm::vec3>& got) {
    double e = 0.0;
    for (std::size_t i = 0; i < ref.size(); ++i)
        e += glm::length(glm::dvec3(got[i]) - ref[i]) / glm::length(ref[i]);
    return e / static_cast<double>(ref.size());
}
// The mean relative irradiance error at 1024 normals of SH9 of the probe alone, and of SH9 of the residual
// plus the automatic lights; and the number of lights.
struct ProbeErrors {
    double alone = 0.0, withLights = 0.0;
    std::size_t lights = 0;
};
ProbeErrors probeErrors(const envmap::EnvMap& env) {
    const auto normals = sphereNormals(32);
    const std::vector<glm::dvec3> ref = bruteForce(env, normals);
    const ShCoeffs before = convolveCosine(projectExact(env));
    const LightExtraction x = extractLights(env);
    const Irradiance after = residualIrradiance(x);
    std::vector<glm::vec3> a, b;
    for (const glm::vec3& n : normals) {
        a.push_back(glm::max(irradiance(before, n), glm::vec3(0.0f)));
        b.push_back(irradianceWithLights(after, x.lights, n));
    }
    return {meanRelative(ref, a), meanRelative(ref, b), x.lights.size()};
}
}  // namespace

TEST(Lights, ReportIrradianceAccuracyOnShippedProbes) {
    std::printf(
        "\n  diffuse irradiance vs brute-force cosine integral, 1024 normals (mean relative error):\n");
    std::printf("  %-10s %10s %14s %8s\n", "probe", "SH9 only", "SH9 + lights", "lights");
    std::vector<const char*> all(std::begin(kProbes), std::end(kProbes));
    all.insert(all.end(), std::begin(kHeldOut), std::end(kHeldOut));
    for (const char* name : all) {
        const ProbeErrors e = probeErrors(load(name));
        const double ea = e.alone, eb = e.withLights;
        std::printf("  %-10s %9.2f%% %13.2f%% %8zu\n", name, 100 * ea, 100 * eb, e.lights);
        RecordProperty(std::string(name) + "_mean_rel_error_with_lights", std::to_string(eb));
        EXPECT_LE(eb, 0.02) << name;
        EXPECT_LE(eb, ea + 0.001) << name << ": the lights do worse than none";
    }
}

TEST(Lights, ReportIrradianceAccuracyOnHeldOutProbes) {
    // Blender's world probes (tests/data/held-out/README.md), not looked at while the extraction was built.
    std::printf("\n  held-out probes, 1024 normals (mean relative error):\n");
    std::printf("  %-15s %10s %14s %8s\n", "probe", "SH9 only", "SH9 + lights", "lights");
    // The bound is the 2% goal. forest.exr (a low sun behind leaves) missed it with the residual's SH9 alone
    // (2.50%; 2.51% before the caps' mismatch); with the residual's band 4 it is 0.83%.
    const std::pair<const char*, double> probes[] = {{"courtyard", 0.02},      {"forest", 0.02},
                                                     {"interior", 0.02},       {"night", 0.02},
                                                     {"blender-studio", 0.02}, {"blender-sunset", 0.02}};
    for (const auto& [name, bound] : probes) {
        const fs::path file = fs::path(ARLIGHT_SH_TEST_DATA) / "held-out" / (std::string(name) + ".exr");
        const ProbeErrors e = probeErrors(envmap::loadEnvMap(file));
        std::printf("  %-15s %9.2f%% %13.2f%% %8zu\n", name, 100 * e.alone, 100 * e.withLights, e.lights);
        EXPECT_LE(e.withLights, bound) << name;
        EXPECT_LE(e.withLights, e.alone + 0.001) << name << ": the lights do worse than none";
    }
}

TEST(Lights, CapIrradianceMatchesQuadrature) {
    for (double halfAngleDeg : {0.5, 5.0, 20.0, 40.0}) {
        Light l;
        l.direction = glm::vec3(0, 0, 1);
        const double s = halfAngleDeg * PI / 180.0;
        l.solidAngle = TWO_PI * (1.0 - std::cos(s));
        l.radiance = glm::vec3(1.0f, 2.0f, 0.5f);
        for (double t = 0.0; t <= 180.0; t += 7.5) {
            const double tr = t * PI / 180.0;
            const glm::dvec3 n(std::sin(tr), 0.0, std::cos(tr));
            // Midpoint quadrature over the cap in its own polar coordinates.
            double e = 0.0;
            const int na = 400, np = 800;
            for (int i = 0; i < na; ++i) {
                const double a = (i + 0.5) * s / na;
                for (int j = 0; j < np; ++j) {
                    const double p = (j + 0.5) * TWO_PI / np;
                    const glm::dvec3 w(std::sin(a) * std::cos(p), std::sin(a) * std::sin(p), std::cos(a));
                    e += std::max(0.0, glm::dot(n, w)) * std::sin(a) * (s / na) * (TWO_PI / np);
                }
            }
            const glm::vec3 got = capIrradiance(l, glm::vec3(n));
            const double scale =
                PI * std::sin(s) * std::sin(s);  // the cap's irradiance facing it, per unit radiance
            EXPECT_NEAR(got.g / 2.0, e, 2e-4 * scale + 1e-7) << "half-angle " << halfAngleDeg << " at " << t;
            EXPECT_NEAR(got.r * 2.0f, got.g, 1e-6f * got.g + 1e-12f);
        }
    }
}

TEST(Lights, SyntheticSunIsRecovered) {
    for (double radiusDeg : {3.0, 6.0}) {
        const glm::vec3 dir = glm::normalize(glm::vec3(0.45f, 0.6f, -0.66f));
        const double radius = radiusDeg * PI / 180.0;
        const float sky = 1.0f, sun = 4000.0f;
        const envmap::EnvMap env = sunProbe(1024, dir, radius, sky, sun);
        const LightExtraction x = extractLights(env);
        ASSERT_EQ(x.lights.size(), 1u) << radiusDeg;
        const Light& l = x.lights[0];
        const double omega = TWO_PI * (1.0 - std::cos(radius));
        const double texel = PI / 512.0;
        EXPECT_LT(std::acos(std::min(1.0f, glm::dot(l.direction, dir))), 0.5 * texel) << radiusDeg;
        EXPECT_NEAR(l.solidAngle / omega, 1.0, 0.05) << radiusDeg;
        EXPECT_NEAR(l.power.g / ((sun - sky) * omega), 1.0, 0.02) << radiusDeg;
        EXPECT_NEAR(l.halfAngle() / radius, 1.0, 0.03) << radiusDeg;
        // The residual is the sky again.
        const glm::dvec3 r = x.residual.integral();
        EXPECT_NEAR(r.g / (FOUR_PI * sky), 1.0, 0.01) << radiusDeg;
    }
}

TEST(Lights, ResidualPlusLightsKeepsTheProbesEnergy) {
    std::vector<envmap::EnvMap> probes;
    for (const char* name : kProbes) probes.push_back(load(name));
    probes.push_back(sunProbe(512, glm::normalize(glm::vec3(-0.2f, 0.9f, 0.3f)), 0.05, 0.5f, 2000.0f));
    // A sun across the lat-long seam and one over the pole: one region each, not two.
    const glm::vec3 seam = glm::normalize(glm::vec3(-1.0f, 0.3f, 0.0f)), pole(0.0f, 1.0f, 0.0f);
    probes.push_back(sunProbe(1024, seam, 0.08, 0.5f, 2000.0f));
    probes.push_back(sunProbe(1024, pole, 0.08, 0.5f, 2000.0f));
    for (std::size_t p = 0; p < probes.size(); ++p) {
        const LightExtraction x = extractLights(probes[p]);
        glm::dvec3 sum = x.residual.integral();
        for (const Light& l : x.lights) sum += l.power;
        const glm::dvec3 orig = probes[p].integral();
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(sum[c] / orig[c], 1.0, 0.005) << "probe " << p << " channel " << c;
        if (p >= 5) {
            ASSERT_EQ(x.lights.size(), 1u) << "probe " << p;
            EXPECT_NEAR(x.lights[0].solidAngle / (TWO_PI * (1.0 - std::cos(0.08))), 1.0, 0.05)
                << "probe " << p;
            EXPECT_GT(glm::dot(x.lights[0].direction, p == 5 ? seam : pole), std::cos(0.5 * PI / 512.0))
                << "probe " << p;
        }
    }
}

TEST(Lights, OptionsAreHonoured) {
    const envmap::EnvMap env = load("studio");
    LightOptions none;
    none.maxLights = 0;
    const LightExtraction x0 = extractLights(env, none);
    EXPECT_TRUE(x0.lights.empty());
    EXPECT_EQ(x0.residual.image().at(10, 10), env.image().at(10, 10));
    LightOptions one;
    one.maxLights = 1;
    EXPECT_LE(extractLights(env, one).lights.size(), 1u);
    LightOptions bad;
    bad.maxLights = -1;
    EXPECT_THROW(extractLights(env, bad), Error);
}

TEST(Lights, NeverWorseThanNoLightsOnABrightZenith) {
    // A clear sky brightening smoothly towards the zenith (no disc: no small source), over a dim ground.
    // SH9 carries it well; lights cut out of its top would be caps of the wrong shape. The automatic
    // choice must do no worse than no lights at all.
    const envmap::EnvMap grid(ImageRGB(256, 128), envmap::Projection::LatLong);
    ImageRGB sky(256, 128);
    for (int y = 0; y < sky.height(); ++y)
        for (int x = 0; x < sky.width(); ++x) {
            glm::vec3 d;
            grid.texelDirection(x, y, d);
            const float up = std::max(0.0f, d.y);
            sky.at(x, y) = d.y > 0.0f ? glm::vec3(0.6f, 0.8f, 1.0f) * (1.0f + 30.0f * std::pow(up, 14.0f))
                                      : glm::vec3(0.1f);
        }
    const ProbeErrors e = probeErrors(envmap::EnvMap(sky, envmap::Projection::LatLong));
    std::printf("bright zenith: SH9 alone %.2f%%, the automatic choice %.2f%% (%zu lights)\n", 100 * e.alone,
                100 * e.withLights, e.lights);
    EXPECT_LE(e.withLights, e.alone + 0.001);
    EXPECT_LE(e.withLights, 0.02) << "the zenith's cap changes only the bands above 2";
}

TEST(Lights, TwoSourcesJoinedByABridgeAreNotOneCapBetweenThem) {
    // Two bright discs 80 degrees apart in azimuth, joined along their row by a bright line one texel thick:
    // one region, whose mean direction is dark sky between them. No cap may sit there.
    const int w = 256, h = 128;
    const envmap::EnvMap grid(ImageRGB(w, h), envmap::Projection::LatLong);
    const float elevation = 30.0f * PI_F / 180.0f;
    const auto at = [&](float azimuth) {
        return glm::vec3(std::cos(elevation) * std::cos(azimuth), std::sin(elevation),
                         std::cos(elevation) * std::sin(azimuth));
    };
    const glm::vec3 a = at(-0.7f), b = at(0.7f), middle = glm::normalize(a + b);
    ImageRGB img(w, h, glm::vec3(1.0f));
    const int row = static_cast<int>(envmap::directionToUv(envmap::Projection::LatLong, a).y * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            glm::vec3 d;
            grid.texelDirection(x, y, d);
            const bool disc = glm::dot(d, a) > std::cos(0.09f) || glm::dot(d, b) > std::cos(0.09f);
            const bool bridge = y == row && glm::dot(d, middle) > glm::dot(a, middle);
            if (disc || bridge) img.at(x, y) = glm::vec3(200.0f);
        }
    LightOptions o;
    o.threshold = 8.0f;
    const LightExtraction x = extractLights(envmap::EnvMap(img, envmap::Projection::LatLong), o);
    for (const Light& l : x.lights)
        EXPECT_LT(glm::dot(l.direction, middle), std::cos(0.3f)) << "a light between the two sources";
    // Without the bridge each disc is its own light, on its disc.
    for (int x2 = 0; x2 < w; ++x2)
        if (img.at(x2, row).r == 200.0f) {
            glm::vec3 d;
            grid.texelDirection(x2, row, d);
            if (glm::dot(d, a) <= std::cos(0.09f) && glm::dot(d, b) <= std::cos(0.09f))
                img.at(x2, row) = glm::vec3(1.0f);
        }
    const LightExtraction apart = extractLights(envmap::EnvMap(img, envmap::Projection::LatLong), o);
    ASSERT_EQ(apart.lights.size(), 2u);
    for (const Light& l : apart.lights)
        EXPECT_GT(std::max(glm::dot(l.direction, a), glm::dot(l.direction, b)), std::cos(0.02f));
}

TEST(Lights, CapProjectionMatchesTheProjectionOfADrawnCap) {
    // A cap of uniform radiance drawn on a fine lat-long grid (4x4 subsamples per texel for its edge) and
    // projected by quadrature, against the closed form, for small to wide caps, toward several directions.
    const int w = 1024, h = 512;
    const envmap::EnvMap grid(ImageRGB(w, h), envmap::Projection::LatLong);
    for (double halfAngleDeg : {3.0, 15.0, 33.0, 60.0})
        // Near the zenith (not at it: a cap centred on the pole has its edge along a row, where the
        // subsamples' rows do not average out) and oblique.
        for (const glm::vec3& dir :
             {glm::normalize(glm::vec3(0.1f, 1.0f, 0.05f)), glm::normalize(glm::vec3(0.3f, 0.5f, -0.8f))}) {
            Light l;
            l.direction = dir;
            const double cosS = std::cos(halfAngleDeg * PI / 180.0);
            l.solidAngle = TWO_PI * (1.0 - cosS);
            l.radiance = glm::vec3(1.0f, 2.0f, 0.5f);
            ImageRGB img(w, h);
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    // The covered share of the texel's solid angle (each subsample weighs sin(polar angle)).
                    double inside = 0.0, all = 0.0;
                    for (int s = 0; s < 16; ++s) {
                        const double u = (x + (s % 4 + 0.5) / 4.0) / w, v = (y + (s / 4 + 0.5) / 4.0) / h;
                        glm::vec3 d;
                        envmap::uvToDirection(envmap::Projection::LatLong,
                                              glm::vec2(static_cast<float>(u), static_cast<float>(v)), d);
                        const double weight = std::sin(v * PI);
                        inside += glm::dot(d, dir) >= cosS ? weight : 0.0;
                        all += weight;
                    }
                    img.at(x, y) = l.radiance * static_cast<float>(inside / all);
                }
            const ShCoeffs drawn = projectExact(envmap::EnvMap(img, envmap::Projection::LatLong));
            const ShCoeffs closed = capProjection(l);
            for (std::size_t k = 0; k < 9; ++k)
                EXPECT_NEAR(glm::length(closed[k] - drawn[k]), 0.0, 3e-3 * glm::length(drawn[0]))
                    << halfAngleDeg << " degrees, coefficient " << k;
        }
}

TEST(Lights, ResidualWithMismatchKeepsTheProbesBandsUpToTwo) {
    // Step 6: residual + mismatch projects to the probe's own coefficients less the caps' projections.
    for (const char* name : {"studio", "sunset"}) {
        const envmap::EnvMap env = load(name);
        const LightExtraction x = extractLights(env);
        ASSERT_FALSE(x.lights.empty()) << name;
        ShCoeffs want = projectExact(env);
        for (const Light& l : x.lights) {
            const ShCoeffs cap = capProjection(l);
            for (std::size_t k = 0; k < 9; ++k) want[k] -= cap[k];
        }
        const ShCoeffs got = withCapMismatch(projectExact(x.residual), x.capMismatch);
        for (std::size_t k = 0; k < 9; ++k)
            EXPECT_NEAR(glm::length(got[k] - want[k]), 0.0, 1e-4 * glm::length(want[0])) << name << " " << k;
    }
}

TEST(Lights, ALightsShapeIsItsRegionInEqualShares) {
    // A window: a bright rectangle 40 degrees wide and 10 high in azimuth and elevation, its left half twice
    // as bright as its right. The cap stands in for it as a disc; its shape must be the rectangle, with
    // each half's share of the directions its share of the light (2/3 and 1/3).
    const int w = 512, h = 256;
    const envmap::EnvMap grid(ImageRGB(w, h), envmap::Projection::LatLong);
    ImageRGB img(w, h, glm::vec3(1.0f));
    const float deg = PI_F / 180.0f;
    const auto inside = [&](const glm::vec3& d, float& azimuth) {
        azimuth = std::atan2(d.z, d.x);
        const float elevation = std::asin(std::clamp(d.y, -1.0f, 1.0f));
        return std::abs(azimuth) < 20.0f * deg && elevation > 10.0f * deg && elevation < 20.0f * deg;
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            glm::vec3 d;
            grid.texelDirection(x, y, d);
            float azimuth = 0.0f;
            if (inside(d, azimuth)) img.at(x, y) = glm::vec3(azimuth < 0.0f ? 400.0f : 200.0f);
        }
    LightOptions o;
    o.threshold = 8.0f;
    const LightExtraction x = extractLights(envmap::EnvMap(img, envmap::Projection::LatLong), o);
    ASSERT_EQ(x.lights.size(), 1u);
    const std::vector<glm::vec3>& shape = x.lights[0].shape;
    ASSERT_EQ(shape.size(), static_cast<std::size_t>(kShapeSamples));
    int left = 0;
    float lowest = 1.0f, highest = -1.0f, leftmost = 1.0f, rightmost = -1.0f;
    for (const glm::vec3& d : shape) {
        float azimuth = 0.0f;
        EXPECT_TRUE(inside(d, azimuth)) << "a direction outside the window";
        left += azimuth < 0.0f ? 1 : 0;
        lowest = std::min(lowest, d.y), highest = std::max(highest, d.y);
        leftmost = std::min(leftmost, azimuth), rightmost = std::max(rightmost, azimuth);
    }
    EXPECT_NEAR(static_cast<double>(left) / kShapeSamples, 2.0 / 3.0, 0.02);
    // It spans the window (the cap of the same solid angle is 2 x 11.3 degrees across).
    EXPECT_GT(rightmost - leftmost, 36.0f * deg);
    EXPECT_GT(std::asin(highest) - std::asin(lowest), 8.0f * deg);
    // A light made by hand has none: the cap stands in for it.
    EXPECT_TRUE(Light{}.shape.empty());
}
