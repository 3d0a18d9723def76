#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <random>

#include "arlight/core/Math.h"
#include "arlight/sh/Band4.h"
#include "arlight/sh/Irradiance.h"
#include "arlight/sh/Projection.h"

using namespace arlight;
using namespace arlight::sh;
using envmap::EnvMap;
using envmap::Projection;

namespace {
std::vector<glm::vec3> directions(int n) {
    std::vector<glm::vec3> out;
    for (int i = 0; i < n * n; ++i) out.push_back(uniformSampleDirection(i, n));
    return out;
}
}  // namespace

TEST(Sh, WhiteFurnace) {
    for (Projection p :
         {Projection::LatLong, Projection::HorizontalCross, Projection::MirrorBall, Projection::Angular}) {
        const glm::ivec2 dims = envmap::imageSizeFor(p, p == Projection::HorizontalCross ? 32 : 128);
        const EnvMap white(ImageRGB(dims.x, dims.y, glm::vec3(1.0f)), p);
        // Exact: the texel-centre rule leaves ~1e-3 at 128 texels. Uniform 32 x 32: stratified sampling
        // leaves ~1e-3 in the higher bands.
        for (const auto& [L, tol] :
             {std::pair{projectExact(white), 2e-3}, std::pair{projectUniform(white, 32), 1e-2}}) {
            EXPECT_NEAR(L[0].r, 2.0 * std::sqrt(PI), 1e-4) << envmap::projectionName(p);
            for (int i = 1; i < 9; ++i)
                EXPECT_NEAR(L[static_cast<std::size_t>(i)].g, 0.0f, tol) << "coefficient " << i;
            const ShCoeffs E = convolveCosine(L);
            for (const glm::vec3& n : directions(8)) EXPECT_NEAR(irradiance(E, n).b, PI, tol * PI);
        }
    }
}

TEST(Sh, OneBrightTexelGivesBasisTimesSolidAngle) {
    ImageRGB img(64, 32, glm::vec3(0.0f));
    img.at(45, 9) = glm::vec3(1000.0f, 500.0f, 1.0f);
    const EnvMap env(img, Projection::LatLong);
    glm::vec3 d;
    ASSERT_TRUE(env.texelDirection(45, 9, d));
    const double dw = env.texelSolidAngle(45, 9);
    const auto b = basisD(d.x, d.y, d.z);
    const ShCoeffs L = projectExact(env);
    for (std::size_t i = 0; i < 9; ++i) {
        EXPECT_NEAR(L[i].r, 1000.0 * b[i] * dw, 1e-5 * 1000.0 * dw);
        EXPECT_NEAR(L[i].g, 500.0 * b[i] * dw, 1e-5 * 500.0 * dw);
    }
}

TEST(Sh, BasisIsOrthonormal) {
    // Gauss-Legendre in cos(theta) x uniform phi integrates products of band-2 functions exactly.
    static const double gx[6] = {-0.9324695142031521, -0.6612093864662645, -0.2386191860831969,
                                 0.2386191860831969,  0.6612093864662645,  0.9324695142031521};
    static const double gw[6] = {0.1713244923791704, 0.3607615730481386, 0.4679139345726910,
                                 0.4679139345726910, 0.3607615730481386, 0.1713244923791704};
    double g[9][9] = {};
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 16; ++j) {
            const double ct = gx[i], st = std::sqrt(1 - ct * ct), phi = TWO_PI * j / 16;
            const auto b = basisD(st * std::cos(phi), ct, st * std::sin(phi));
            for (int a = 0; a < 9; ++a)
                for (int c = 0; c < 9; ++c)
                    g[a][c] +=
                        b[static_cast<std::size_t>(a)] * b[static_cast<std::size_t>(c)] * gw[i] * TWO_PI / 16;
        }
    for (int a = 0; a < 9; ++a)
        for (int c = 0; c < 9; ++c)
            EXPECT_NEAR(g[a][c], a == c ? 1.0 : 0.0, 1e-5);  // constants carry 6 digits
}

TEST(Sh, IrradianceMatchesRamamoorthiClosedForm) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1, 1);
    ShCoeffs L;
    for (auto& c : L) c = glm::vec3(u(rng), u(rng), u(rng));
    const ShCoeffs E = convolveCosine(L);
    for (const glm::vec3& n : directions(10)) {
        const glm::vec3 a = irradiance(E, n), b = irradianceClosedForm(L, n);
        EXPECT_NEAR(a.r, b.r, 2e-5f);
        EXPECT_NEAR(a.g, b.g, 2e-5f);
    }
}

TEST(Sh, RotationAboutYMatchesRotatedEnvironment) {
    ImageRGB img(128, 64);
    EnvMap probe(img, Projection::LatLong);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 128; ++x) {
            glm::vec3 d;
            probe.texelDirection(x, y, d);
            img.at(x, y) = glm::vec3(1.0f + d.x + 0.5f * d.z * d.x + 0.3f * d.y);
        }
    const EnvMap env(img, Projection::LatLong);
    const float angle = 0.7f;
    const ShCoeffs a = rotateY(projectExact(env), angle), b = projectExact(env.rotatedY(angle));
    for (std::size_t i = 0; i < 9; ++i) EXPECT_NEAR(a[i].r, b[i].r, 5e-3f) << i;
}

TEST(Sh, WindowRemovesNegativeIrradianceUnderASmallSun) {
    ImageRGB img(256, 128, glm::vec3(0.05f));
    for (int y = 20; y < 23; ++y)
        for (int x = 100; x < 103; ++x) img.at(x, y) = glm::vec3(20000.0f);
    const ShCoeffs L = projectExact(EnvMap(img, Projection::LatLong));
    EXPECT_LT(minimumIrradiance(convolveCosine(L)), 0.0f);  // the ringing the window is for
    const double w = autoWindow(L);
    ASSERT_GT(w, 1.0);
    EXPECT_GE(minimumIrradiance(convolveCosine(windowed(L, w))), 0.0f);
    // The window keeps band 0 (the mean) untouched.
    EXPECT_EQ(windowed(L, w)[0], L[0]);
}

TEST(Sh, DiemStoresIrradiancePerTexel) {
    ShCoeffs L{};
    L[0] = glm::vec3(2.0f * std::sqrt(PI_F));
    const EnvMap diem = diffuseIrradianceMap(convolveCosine(L), Projection::HorizontalCross, 8);
    glm::vec3 d;
    ASSERT_TRUE(diem.texelDirection(12, 12, d));
    EXPECT_NEAR(diem.image().at(12, 12).r, PI, 1e-4);
    EXPECT_EQ(diem.image().at(0, 0).r, 0.0f);  // empty cross cell
}

namespace {
// A lat-long map of width 2h whose radiance at each texel is f(direction).
template <class F>
EnvMap mapOf(int h, F&& f) {
    ImageRGB img(2 * h, h);
    EnvMap env(img, Projection::LatLong);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < 2 * h; ++x) {
            glm::vec3 d;
            if (env.texelDirection(x, y, d)) img.at(x, y) = glm::vec3(f(d));
        }
    return EnvMap(img, Projection::LatLong);
}
}  // namespace

TEST(Sh, BandFourIsOrthonormalAndOrthogonalToBandsZeroToTwo) {
    // Gauss-Legendre in cos(theta) (8 nodes) x 24 azimuths integrates products of band-4 functions exactly.
    static const double gx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                 -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                 0.7966664774136267,  0.9602898564975363};
    static const double gw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                 0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                 0.2223810344533745, 0.1012285362903763};
    double g[9][9] = {}, cross[9][9] = {};
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 24; ++j) {
            const double ct = gx[i], st = std::sqrt(1 - ct * ct), phi = TWO_PI * j / 24;
            const double x = st * std::cos(phi), y = st * std::sin(phi), z = ct, w = gw[i] * TWO_PI / 24;
            const auto b4 = band4Basis(x, y, z);
            const auto b2 = basisD(x, y, z);
            for (std::size_t a = 0; a < 9; ++a)
                for (std::size_t c = 0; c < 9; ++c)
                    g[a][c] += b4[a] * b4[c] * w, cross[a][c] += b4[a] * b2[c] * w;
        }
    for (int a = 0; a < 9; ++a)
        for (int c = 0; c < 9; ++c) {
            EXPECT_NEAR(g[a][c], a == c ? 1.0 : 0.0, 1e-9) << a << ", " << c;
            EXPECT_NEAR(cross[a][c], 0.0, 1e-9) << a << ", " << c;
        }
}

TEST(Sh, BandFourProjectsItsOwnFunctionsAndGivesTheCosineIntegral) {
    // A map holding 1 + Y_4m: its band-4 projection is the unit coefficient m, and the irradiance to band 4
    // (SH9's and band 4's) is pi + A_4 Y_4m(n), A_4 = -pi / 24 (Funk-Hecke), against a brute-force cosine
    // integral of the map's texels.
    for (int m = 0; m < 9; ++m) {
        const EnvMap env = mapOf(256, [m](const glm::vec3& d) {
            return 1.0 + band4Basis(d.x, d.y, d.z)[static_cast<std::size_t>(m)];
        });
        const Band4 L4 = projectBand4(env);
        for (int k = 0; k < 9; ++k)
            EXPECT_NEAR(L4.c[static_cast<std::size_t>(k)].g, k == m ? 1.0f : 0.0f, 2e-3) << m << ", " << k;
        const Irradiance E(convolveCosine(projectExact(env)), convolveCosine(L4));
        for (const glm::vec3& n : directions(4)) {
            double brute = 0.0;
            for (int y = 0; y < env.height(); ++y)
                for (int x = 0; x < env.width(); ++x) {
                    glm::vec3 d;
                    if (!env.texelDirection(x, y, d)) continue;
                    brute +=
                        env.image().at(x, y).g * std::max(0.0f, glm::dot(d, n)) * env.texelSolidAngle(x, y);
                }
            const double want = PI + kCosineBand4 * band4Basis(n.x, n.y, n.z)[static_cast<std::size_t>(m)];
            EXPECT_NEAR(want, brute, 2e-3 * PI) << "the analytic value against the texels";
            EXPECT_NEAR(E.at(n).g, brute, 2e-3 * PI) << m;
        }
    }
    // A ground below the horizon: the map's lower half replaced by a uniform radiance.
    const EnvMap sky = mapOf(128, [](const glm::vec3& d) { return d.y >= 0.0f ? 1.0 + d.y * d.y : 0.25; });
    const EnvMap other = mapOf(128, [](const glm::vec3& d) { return d.y >= 0.0f ? 1.0 + d.y * d.y : 7.0; });
    const Band4 a = projectBand4(sky), b = projectBand4(other, glm::vec3(0.25f));
    for (std::size_t k = 0; k < 9; ++k) EXPECT_NEAR(a.c[k].g, b.c[k].g, 1e-6) << k;
}
