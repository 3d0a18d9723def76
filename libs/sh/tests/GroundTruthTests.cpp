// Irradiance on the shipped HDRIs against independent references, and the error figures the issue
// asks to report (printed; run `sh_tests --gtest_filter='GroundTruth*'` to see them).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>

#include "arlight/core/Math.h"
#include "arlight/core/Parallel.h"
#include "arlight/sh/Irradiance.h"
#include "arlight/sh/Projection.h"

namespace fs = std::filesystem;
using namespace arlight;
using namespace arlight::sh;

namespace {
const char* kProbes[] = {"apartment", "park", "sunset", "studio"};

envmap::EnvMap load(const char* name) {
    return envmap::loadEnvMap(fs::path(ARLIGHT_ASSET_DIR) / "hdri" / (std::string(name) + ".exr"));
}

struct Texel {
    glm::dvec3 dir, radianceTimesSolidAngle;
};

std::vector<Texel> texels(const envmap::EnvMap& env) {
    std::vector<Texel> out;
    for (int y = 0; y < env.height(); ++y)
        for (int x = 0; x < env.width(); ++x) {
            glm::vec3 d;
            if (!env.texelDirection(x, y, d)) continue;
            out.push_back({glm::dvec3(d), glm::dvec3(env.image().at(x, y)) * env.texelSolidAngle(x, y)});
        }
    return out;
}

// Band-limited clamped-cosine kernel through the Legendre addition theorem:
// K(mu) = sum_l A_l (2l + 1) / (4 pi) P_l(mu), l <= 2. Independent of the basis code.
double bandLimitedKernel(double mu) {
    const double p0 = 1.0, p1 = mu, p2 = 0.5 * (3.0 * mu * mu - 1.0);
    return (PI * 1.0 * p0 + 2.0 * PI / 3.0 * 3.0 * p1 + PI / 4.0 * 5.0 * p2) / FOUR_PI;
}

std::vector<glm::vec3> normals(int n) {
    std::vector<glm::vec3> out;
    for (int i = 0; i < n * n; ++i) out.push_back(uniformSampleDirection(i, n));
    return out;
}
}  // namespace

TEST(GroundTruth, ExactCoefficientsMatchIndependentBandLimitedIrradiance) {
    for (const char* name : kProbes) {
        const envmap::EnvMap env = load(name);
        const std::vector<Texel> ts = texels(env);
        const ShCoeffs E = convolveCosine(projectExact(env));
        double worst = 0.0;
        const auto ns = normals(12);
        for (const glm::vec3& n : ns) {
            glm::dvec3 ref(0.0);
            for (const Texel& t : ts)
                ref += t.radianceTimesSolidAngle * bandLimitedKernel(glm::dot(glm::dvec3(n), t.dir));
            const glm::dvec3 got(irradiance(E, n));
            // Relative to the mean irradiance (the band-limited E can cross 0 under a sun).
            const double scale = glm::length(glm::dvec3(E[0]) * 0.282095);
            worst = std::max(worst, glm::length(got - ref) / scale);
        }
        EXPECT_LT(worst, 1e-3) << name;
    }
}

TEST(GroundTruth, ReportNineTermErrorAgainstBruteForceCosineIntegral) {
    std::printf("\n  9-term irradiance vs brute-force cosine integral over every texel, 1024 normals:\n");
    std::printf("  %-10s %12s %12s\n", "probe", "mean rel.", "max rel.");
    for (const char* name : kProbes) {
        const envmap::EnvMap env = load(name);
        const std::vector<Texel> ts = texels(env);
        const ShCoeffs E = convolveCosine(projectExact(env));
        const auto ns = normals(32);
        std::vector<double> err(ns.size());
        parallelFor(static_cast<std::int64_t>(ns.size()), [&](std::int64_t i) {
            const glm::dvec3 n(ns[static_cast<std::size_t>(i)]);
            glm::dvec3 ref(0.0);
            for (const Texel& t : ts) ref += t.radianceTimesSolidAngle * std::max(0.0, glm::dot(n, t.dir));
            const glm::dvec3 got(irradiance(E, ns[static_cast<std::size_t>(i)]));
            err[static_cast<std::size_t>(i)] = glm::length(got - ref) / glm::length(ref);
        });
        double mean = 0, mx = 0;
        for (double e : err) {
            mean += e;
            mx = std::max(mx, e);
        }
        mean /= static_cast<double>(err.size());
        std::printf("  %-10s %11.2f%% %11.2f%%\n", name, 100 * mean, 100 * mx);
        RecordProperty(std::string(name) + "_mean_rel_error", std::to_string(mean));
        EXPECT_LT(mean, 0.5) << name;  // the method's own limit, reported; a later issue attacks it
    }
}

TEST(GroundTruth, UniformSamplingConvergesToExactProjection) {
    std::printf(
        "\n  Paper's uniform N x N projection vs exact: mean relative irradiance error, 1024 normals:\n  "
        "%-10s",
        "probe");
    const int ns[] = {2, 8, 16, 32, 64, 128, 256};
    for (int n : ns) std::printf(" %7d", n);
    std::printf("\n");
    for (const char* name : kProbes) {
        const envmap::EnvMap env = load(name);
        const ShCoeffs exact = convolveCosine(projectExact(env));
        std::printf("  %-10s", name);
        std::vector<double> errs;
        for (int n : ns) {
            const ShCoeffs approx = convolveCosine(projectUniform(env, n));
            double e = 0;
            for (const glm::vec3& d : normals(32)) {
                const glm::vec3 ref = irradiance(exact, d);
                e += glm::length(irradiance(approx, d) - ref) / std::max(glm::length(ref), 1e-6f);
            }
            e /= 1024.0;
            errs.push_back(e);
            std::printf(" %6.2f%%", 100 * e);
        }
        std::printf("\n");
        EXPECT_LT(errs.back(), errs[1]) << name;  // 256 x 256 beats 8 x 8
        EXPECT_LT(errs.back(), 0.02) << name;
    }
}
