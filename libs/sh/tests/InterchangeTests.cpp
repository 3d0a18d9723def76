// ARCore's SH convention against ours.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "arlight/core/Error.h"
#include "arlight/core/Math.h"
#include "arlight/sh/Interchange.h"
#include "arlight/sh/Irradiance.h"
#include "arlight/sh/Projection.h"

namespace fs = std::filesystem;
using namespace arlight;

namespace {
// ARCore's HelloAR evaluation, written as the sample does: each coefficient times its factor, summed
// against the polynomial terms; the diffuse radiance of a white Lambertian surface.
glm::vec3 arcoreDiffuse(const std::array<float, 27>& a, const glm::vec3& n) {
    const float factors[9] = {0.282095f,  -0.325735f, 0.325735f,  -0.325735f, 0.273137f,
                              -0.273137f, 0.078848f,  -0.273137f, 0.136569f};
    const float terms[9] = {
        1.0f, n.y, n.z, n.x, n.y * n.x, n.y * n.z, 3.0f * n.z * n.z - 1.0f, n.z * n.x, n.x * n.x - n.y * n.y};
    glm::vec3 out(0.0f);
    for (int k = 0; k < 9; ++k)
        out += glm::vec3(a[3 * k], a[3 * k + 1], a[3 * k + 2]) * factors[k] * terms[k];
    return out;
}
}  // namespace

TEST(Arcore, SampleShaderGivesOurIrradianceOverPi) {
    const envmap::EnvMap env = envmap::loadEnvMap(fs::path(ARLIGHT_ASSET_DIR) / "hdri" / "park.exr");
    const sh::ShCoeffs L = sh::projectExact(env), E = sh::convolveCosine(L);
    const std::array<float, 27> a = sh::toArcore(L);
    for (int i = 0; i < 200; ++i) {
        const glm::vec3 n = sh::uniformSampleDirection(i, 15);
        const glm::vec3 ours = sh::irradiance(E, n) / PI_F, theirs = arcoreDiffuse(a, n);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(theirs[c], ours[c], 1e-4f * (1.0f + std::abs(ours[c]))) << "normal " << i;
    }
}

TEST(Arcore, RoundTripAndFiles) {
    sh::ShCoeffs L{};
    for (std::size_t k = 0; k < 9; ++k) L[k] = glm::vec3(0.1f * k + 0.05f, -0.2f * k, 0.3f);
    const std::array<float, 27> a = sh::toArcore(L);
    const sh::ShCoeffs back = sh::fromArcore(a);
    for (std::size_t k = 0; k < 9; ++k) EXPECT_EQ(back[k], L[k]);
    EXPECT_EQ(a[3], -L[1].r) << "odd m changes sign";
    EXPECT_EQ(a[6], L[2].r);

    const fs::path dir = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "sh";
    fs::create_directories(dir);
    {
        std::ofstream f(dir / "arcore.json");
        f << "{\"arcore\": [";
        for (int i = 0; i < 27; ++i) f << (i ? ", " : "") << a[static_cast<std::size_t>(i)];
        f << "]}";
    }
    const sh::ShCoeffs read = sh::readArcoreFile(dir / "arcore.json");
    for (std::size_t k = 0; k < 9; ++k)
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(read[k][c], L[k][c], 1e-6f);
    std::ofstream(dir / "short.json") << "[1, 2, 3]";
    std::ofstream(dir / "words.json") << "{\"sh\": 1}";
    auto message = [](const fs::path& p) {
        try {
            sh::readArcoreFile(p);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(message(dir / "short.json"),
              (dir / "short.json").string() +
                  ": ARCore spherical harmonics need 27 numbers (9 RGB coefficients), got 3");
    EXPECT_EQ(message(dir / "words.json"),
              (dir / "words.json").string() + ": has no \"arcore\" key (27 numbers in ARCore's convention)");
    EXPECT_THROW(sh::fromArcore(std::vector<float>(27, NAN)), Error);
}
