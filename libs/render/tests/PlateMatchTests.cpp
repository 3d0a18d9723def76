// The colour match (render/PlateMatch.h): a synthetic plate, the probe seen through a camera with a known
// exposure, white balance and saturation, stored as 8-bit sRGB; the match must recover all three.
#include <gtest/gtest.h>

#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "arlight/core/Color.h"
#include "arlight/core/Math.h"
#include "arlight/envmap/EnvMap.h"
#include "arlight/render/PlateMatch.h"

using namespace arlight;
using namespace arlight::render;
namespace fs = std::filesystem;

namespace {

// The plate: each pixel's ray into the probe (as matchPlate casts them), times k, through the camera's
// colour C(x) = (1 - s) lum(G x) + s G x, rounded to 8 bits.
ImageRGBA photograph(const envmap::EnvMap& probe, const Camera& cam, float rotation, float k, glm::vec3 gains,
                     float saturation) {
    const int w = cam.intrinsics->width, h = cam.intrinsics->height;
    gains /= luminance(gains);
    const glm::mat4 inv =
        glm::inverse(cam.projection(static_cast<float>(w) / static_cast<float>(h)) * cam.view());
    ImageRGBA plate(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const glm::vec2 ndc(2.0f * (static_cast<float>(x) + 0.5f) / static_cast<float>(w) - 1.0f,
                                1.0f - 2.0f * (static_cast<float>(y) + 0.5f) / static_cast<float>(h));
            const glm::vec4 a = inv * glm::vec4(ndc, -1.0f, 1.0f), b = inv * glm::vec4(ndc, 1.0f, 1.0f);
            const glm::vec3 d = glm::vec3(b) / b.w - glm::vec3(a) / a.w;
            const glm::vec3 g = gains * probe.sample(rotateY(d, -rotation)) * k;
            const glm::vec3 c = (1.0f - saturation) * glm::vec3(luminance(g)) + saturation * g;
            plate.at(x, y) = glm::vec4(srgb8ToLinear(linearToSrgb8(c.r)), srgb8ToLinear(linearToSrgb8(c.g)),
                                       srgb8ToLinear(linearToSrgb8(c.b)), 1.0f);
        }
    return plate;
}

}  // namespace

TEST(PlateMatch, RecoversTheCamerasWhiteBalanceAndSaturation) {
    const envmap::EnvMap probe = envmap::loadEnvMap(fs::path(ARLIGHT_ASSET_DIR) / "hdri" / "sunset.exr");
    Camera cam;
    cam.position = {0.0f, 1.2f, 0.0f};
    cam.target = {1.0f, 0.9f, 0.3f};
    cam.intrinsics = Intrinsics{300.0, 300.0, 199.5, 119.5, 400, 240};
    struct Case {
        glm::vec3 gains;
        float saturation;
    };
    for (const Case& c : {Case{{1.0f, 1.0f, 1.0f}, 1.0f}, Case{{1.3f, 1.0f, 0.7f}, 1.0f},
                          Case{{0.8f, 1.0f, 1.25f}, 0.5f}, Case{{1.0f, 1.0f, 1.0f}, 0.0f}}) {
        SCOPED_TRACE(c.saturation);
        const PlateMatch m =
            matchPlate(photograph(probe, cam, 0.4f, 0.6f, c.gains, c.saturation), cam, probe, 0.4f);
        ASSERT_GT(m.samples, 1000);
        EXPECT_NEAR(m.saturation, c.saturation, 0.1f * std::max(c.saturation, 0.2f));
        // Gains say nothing once the colour is gone.
        if (c.saturation > 0.0f) {
            const glm::vec3 want = c.gains / luminance(c.gains);
            for (int i = 0; i < 3; ++i) EXPECT_NEAR(m.gains[i] / want[i], 1.0f, 0.1f) << "channel " << i;
        }
    }
}
