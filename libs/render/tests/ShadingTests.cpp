#include <gtest/gtest.h>

#include <cmath>

#include "arlight/core/Math.h"
#include "arlight/envmap/Prefilter.h"
#include "arlight/render/Camera.h"
#include "arlight/render/Shading.h"
#include "arlight/sh/Irradiance.h"
#include "arlight/sh/Projection.h"

using namespace arlight;

TEST(Shading, FurnaceLambertianIsOneAndSpecularCreatesNoEnergy) {
    const envmap::EnvMap white(ImageRGB(32, 16, glm::vec3(1.0f)), envmap::Projection::LatLong);
    const sh::ShCoeffs E = sh::convolveCosine(sh::projectExact(white));
    const envmap::PrefilteredCube cube = envmap::prefilterGgx(white, 8, 4, 16);
    const Image<glm::vec2> dfg = envmap::dfgTable(32, 256);
    const glm::vec3 n(0, 0, 1);
    for (float cosv : {1.0f, 0.7f, 0.3f}) {
        const glm::vec3 v(std::sqrt(1 - cosv * cosv), 0, cosv);
        EXPECT_NEAR(render::shadeCpu({glm::vec3(1.0f), 0.0f, 1.0f, 0.0f}, n, v, E, &cube, &dfg).r, 1.0f,
                    2e-3f);
        for (float rough : {0.0f, 0.5f, 1.0f}) {
            const float dielectric =
                render::shadeCpu({glm::vec3(1.0f), 0.0f, rough, 0.5f}, n, v, E, &cube, &dfg).r;
            EXPECT_LE(dielectric, 1.0f + 1e-3f);
            EXPECT_GT(dielectric, 0.9f);
            // A white metal reflects its directional albedo A + B (single-scattering GGX loses energy as
            // roughness grows, about 60% at roughness 1 and grazing view).
            const float metal =
                render::shadeCpu({glm::vec3(1.0f), 1.0f, rough, 0.5f}, n, v, E, &cube, &dfg).r;
            const glm::vec2 ab = envmap::integrateDfg(cosv, rough, 1024);
            EXPECT_NEAR(metal, ab.x + ab.y, 0.03f) << "roughness " << rough << " NoV " << cosv;
            EXPECT_LE(metal, 1.0f + 1e-3f);
        }
    }
}

TEST(Shading, AmbientOcclusionScalesDiffuseAndSpecularOcclusionHasItsLimits) {
    const envmap::EnvMap white(ImageRGB(32, 16, glm::vec3(1.0f)), envmap::Projection::LatLong);
    const sh::ShCoeffs E = sh::convolveCosine(sh::projectExact(white));
    const glm::vec3 n(0, 0, 1), v(0, 0, 1);
    for (float ao : {0.0f, 0.3f, 1.0f}) {
        render::SurfacePoint p{glm::vec3(1.0f), 0.0f, 1.0f, 0.0f, ao};
        EXPECT_NEAR(render::shadeCpu(p, n, v, E, nullptr, nullptr).r, ao, 2e-3f) << "Lambertian: exactly ao";
    }
    // Lagarde: unoccluded stays 1, fully occluded is 0, a smooth surface seen head-on is less occluded
    // than its diffuse part (sqrt(NoV + ao) - 1 + ao at roughness 0), and rough surfaces tend to ao.
    for (float nov : {0.1f, 0.5f, 1.0f})
        for (float rough : {0.0f, 0.5f, 1.0f}) {
            EXPECT_NEAR(render::specularOcclusion(nov, 1.0f, rough), 1.0f, 1e-6f);
            EXPECT_NEAR(render::specularOcclusion(nov, 0.0f, rough), 0.0f, 1e-2f);
        }
    EXPECT_NEAR(render::specularOcclusion(1.0f, 0.5f, 0.0f), std::sqrt(1.5f) - 0.5f, 1e-5f);
    EXPECT_NEAR(render::specularOcclusion(0.7f, 0.5f, 1.0f), 0.5f, 0.01f);
    float previous = 0.0f;
    for (float ao = 0.0f; ao <= 1.0f; ao += 0.05f) {
        const float so = render::specularOcclusion(0.6f, ao, 0.4f);
        EXPECT_GE(so, previous - 1e-6f) << "monotone in ao";
        previous = so;
    }
}

TEST(Camera, IntrinsicsProjectLikeOpenCv) {
    // u = fx X / Z + cx, v = fy Y / Z + cy in OpenCV's camera frame (y down, z forward) for points seen by
    // a camera placed anywhere; the GL window pixel is (u + 0.5, H - (v + 0.5)).
    render::Camera cam;
    cam.position = {0.4f, 1.2f, 2.5f};
    cam.target = {0.1f, 0.2f, -0.3f};
    cam.intrinsics = render::Intrinsics{812.5, 790.0, 655.3, 338.9, 1280, 720};
    const glm::mat4 view = cam.view(), proj = cam.projection(1.0f);
    for (const glm::vec3& p : {glm::vec3(0.0f), glm::vec3(0.5f, 0.1f, -0.2f), glm::vec3(-0.3f, 0.6f, 0.4f),
                               glm::vec3(0.2f, -0.4f, -1.0f)}) {
        const glm::vec3 c = glm::vec3(view * glm::vec4(p, 1.0f));  // GL camera frame
        const double X = c.x, Y = -c.y, Z = -c.z;
        const double u = 812.5 * X / Z + 655.3, v = 790.0 * Y / Z + 338.9;
        const glm::vec4 clip = proj * glm::vec4(c, 1.0f);
        const double wx = (clip.x / clip.w * 0.5 + 0.5) * 1280.0, wy = (clip.y / clip.w * 0.5 + 0.5) * 720.0;
        EXPECT_NEAR(wx, u + 0.5, 1e-3);
        EXPECT_NEAR(wy, 720.0 - (v + 0.5), 1e-3);
        EXPECT_GT(clip.z / clip.w, -1.0f);
        EXPECT_LT(clip.z / clip.w, 1.0f);
    }
}

// perturbNormal against an explicit frame: a flat texel keeps n; a texel m lands on t m.x + b m.y + n m.z
// with b the bitangent the sign picks; a tangent not orthogonal to n is made so first.
TEST(Shading, PerturbNormalUsesTheTangentFrame) {
    const glm::vec3 n(0, 0, 1);
    EXPECT_NEAR(glm::length(render::perturbNormal(n, {1, 0, 0, 1}, {0.5f, 0.5f, 1.0f}, 1.0f) - n), 0.0f,
                1e-6f);
    const glm::vec3 texel(0.8f, 0.6f, 0.9f), m = 2.0f * texel - 1.0f;
    for (const float w : {1.0f, -1.0f}) {
        const glm::vec3 t(1, 0, 0), b = w * glm::cross(n, t);  // w = 1: b = +Y
        const glm::vec3 want = glm::normalize(t * m.x + b * m.y + n * m.z);
        EXPECT_NEAR(glm::length(render::perturbNormal(n, {1, 0, 0.7f, w}, texel, 1.0f) - want), 0.0f, 1e-6f);
        // scale multiplies X and Y only.
        const glm::vec3 half = glm::normalize(t * 0.5f * m.x + b * 0.5f * m.y + n * m.z);
        EXPECT_NEAR(glm::length(render::perturbNormal(n, {1, 0, 0, w}, texel, 0.5f) - half), 0.0f, 1e-6f);
    }
    EXPECT_EQ(render::perturbNormal(n, {0, 0, 2, 1}, texel, 1.0f), n) << "a tangent along n";
}
