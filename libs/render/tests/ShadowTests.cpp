// The lights' soft shadows against ray tracing, and the changing environment (GPU prefilter, SH over time).
#include "RenderTestUtil.h"

using namespace arlight;
using namespace arlight::render;
using namespace arlight::render::testing;
namespace fs = std::filesystem;

namespace {

constexpr float kSphereRadius = 0.5f, kSky = 0.3f, kSunPower = 5.0f, kSphereAlbedo = 0.8f,
                kGroundAlbedo = 0.5f;
const glm::vec3 kSunDir = glm::normalize(glm::vec3(1.0f, 1.0f, 0.0f));  // 45 degrees up, from +X
const glm::vec3 kSphereCentre(0.0f, kSphereRadius, 0.0f);               // resting on y = 0

// Distance along a unit ray to the sphere, or a negative number.
float hitSphere(const glm::vec3& o, const glm::vec3& d) {
    const glm::vec3 oc = o - kSphereCentre;
    const float b = glm::dot(oc, d), c = glm::dot(oc, oc) - kSphereRadius * kSphereRadius, disc = b * b - c;
    if (disc < 0.0f) return -1.0f;
    const float s = std::sqrt(disc);
    return -b - s > 1e-5f ? -b - s : (-b + s > 1e-5f ? -b + s : -1.0f);
}

// Ray-traced irradiance from the sun (a uniform cap, stratified over its area) at p with normal n, and
// the visible fraction of the cap.
float tracedSun(const glm::vec3& p, const glm::vec3& n, double halfAngle, float& visible) {
    const glm::vec3 t = glm::normalize(glm::cross(kSunDir, glm::vec3(0.0f, 0.0f, 1.0f))),
                    b = glm::cross(kSunDir, t);
    const double omega = TWO_PI * (1.0 - std::cos(halfAngle)), radiance = kSunPower / omega;
    const int N = 24;
    double e = 0.0;
    int seen = 0;
    for (int j = 0; j < N; ++j)
        for (int i = 0; i < N; ++i) {
            // Equal solid angle cells: cos(theta) uniform in [cos s, 1], phi uniform.
            const double ct = 1.0 - (j + 0.5) / N * (1.0 - std::cos(halfAngle)),
                         st = std::sqrt(1.0 - ct * ct), ph = TWO_PI * (i + 0.5) / N;
            const glm::vec3 d =
                glm::normalize(static_cast<float>(ct) * kSunDir + static_cast<float>(st * std::cos(ph)) * t +
                               static_cast<float>(st * std::sin(ph)) * b);
            if (hitSphere(p + n * 1e-4f, d) > 0.0f) continue;
            ++seen;
            e += radiance * std::max(0.0f, glm::dot(n, d)) * omega / (N * N);
        }
    visible = static_cast<float>(seen) / (N * N);
    return static_cast<float>(e);
}

// Ray-traced sky irradiance: on the sphere exactly pi L (1 + n_y) / 2 (it sees the whole upper sky over
// its horizon, the ground below is black); on the ground by cosine-weighted quadrature past the sphere.
float tracedSky(const glm::vec3& p, const glm::vec3& n, bool onSphere) {
    if (onSphere) return PI_F * kSky * 0.5f * (1.0f + n.y);
    const int N = 48;
    int open = 0;
    for (int j = 0; j < N; ++j)
        for (int i = 0; i < 2 * N; ++i) {
            const float r2 = (static_cast<float>(j) + 0.5f) / N,
                        ph = 2.0f * PI_F * (static_cast<float>(i) + 0.5f) / (2 * N);
            const glm::vec3 d(std::sqrt(r2) * std::cos(ph), std::sqrt(1.0f - r2),
                              std::sqrt(r2) * std::sin(ph));
            open += hitSphere(p + glm::vec3(0.0f, 1e-4f, 0.0f), d) < 0.0f;
        }
    return PI_F * kSky * static_cast<float>(open) / (2 * N * N);
}

struct ShadowScene {
    Camera camera;
    int size = 384;
    ImageRGBA hdr;
    glm::ivec2 bakedGround{0};  // RendererInspection::bakedGroundTexels after the last frame
};

// Renders the scene seen from straight above, `frames` times (still: from the second on, the ground reads
// its shadows baked).
ShadowScene renderSphereOnPlane(double sunHalfAngle, int shadowedLights, int frames = 1) {
    ShadowScene s;
    s.camera.position = {0.0f, 6.0f, 0.0f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    s.camera.up = {0.0f, 0.0f, -1.0f};
    s.camera.fovY = 0.9f;
    Renderer r;
    r.resize(s.size, s.size, 1);
    const float omega = static_cast<float>(TWO_PI * (1.0 - std::cos(sunHalfAngle)));
    r.setEnvironment(envmap::sunAndSky({1024,
                                        {{kSunDir, sunHalfAngle, glm::vec3(kSunPower / omega)}},
                                        glm::vec3(kSky),
                                        glm::vec3(0.0f),
                                        8}),
                     EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
    io::Mesh sphere = io::uvSphere(kSphereRadius, 96, 192);
    r.setMesh(sphere, glm::translate(glm::mat4(1.0f), kSphereCentre));
    r.setMaterialOverride(MaterialOverride{glm::vec3(kSphereAlbedo), 0.0f, 1.0f, 0.0f});
    GroundPlane ground{0.0f, 6.0f, MaterialOverride{glm::vec3(kGroundAlbedo), 0.0f, 1.0f, 0.0f}, false,
                       std::nullopt};
    ground.lightsObject = false;  // the reference's sphere sees the probe's black ground below it
    r.setGround(ground);
    AoOptions ao;
    ao.enabled = false;  // the sphere is convex, and the test is about the lights
    r.setAmbientOcclusion(ao);
    ShadowSettings shadows;
    shadows.lights = shadowedLights;
    r.setShadows(shadows);
    r.setShProjection(ShMethod::Exact, 1);
    for (int k = 0; k < frames; ++k) r.render(s.camera);
    s.hdr = r.readHdr();
    s.bakedGround = RendererInspection(r).bakedGroundTexels();
    return s;
}

// The surface seen through pixel (x, y): the sphere, else the ground (within its square).
bool surfaceAt(const ShadowScene& s, int x, int y, glm::vec3& p, glm::vec3& n, bool& onSphere) {
    const glm::mat4 inv = glm::inverse(s.camera.projection(1.0f) * s.camera.view());
    const glm::vec2 ndc(2.0f * (static_cast<float>(x) + 0.5f) / static_cast<float>(s.size) - 1.0f,
                        1.0f - 2.0f * (static_cast<float>(y) + 0.5f) / static_cast<float>(s.size));
    const glm::vec4 a = inv * glm::vec4(ndc, -1, 1), b = inv * glm::vec4(ndc, 1, 1);
    const glm::vec3 o = glm::vec3(a) / a.w, d = glm::normalize(glm::vec3(b) / b.w - o);
    const float t = hitSphere(o, d);
    if (t > 0.0f) {
        p = o + t * d;
        n = glm::normalize(p - kSphereCentre);
        onSphere = true;
        return true;
    }
    if (d.y >= 0.0f) return false;
    p = o - (o.y / d.y) * d;
    n = {0.0f, 1.0f, 0.0f};
    onSphere = false;
    return std::abs(p.x) < 2.9f && std::abs(p.z) < 2.9f;
}

// The pixel that shows ground point (x, 0, z).
glm::ivec2 pixelOf(const ShadowScene& s, const glm::vec3& p) {
    return pixelOfPoint(s.camera, s.size, p);
}

// The sun's visibility along the ground line z = 0 from the render: (I - sky) / full sun.
float renderedVisibility(const ShadowScene& s, float x) {
    const glm::ivec2 px = pixelOf(s, glm::vec3(x, 0.0f, 0.0f));
    const float I = s.hdr.at(px.x, px.y).g;
    return (I - kGroundAlbedo * kSky) / (kGroundAlbedo / PI_F * kSunPower * kSunDir.y);
}

// Width of the penumbra at the shadow's far edge along z = 0: the run from 10% to 90% visibility.
float penumbraWidth(const std::function<float(float)>& visibility) {
    float v10 = 0.0f, v90 = 0.0f;
    bool got10 = false, got90 = false;
    // From the umbra (x = -0.9) outward (to -x), visibility rises.
    for (float x = -0.9f; x > -2.0f; x -= 0.002f) {
        const float v = visibility(x);
        if (!got10 && v >= 0.1f) v10 = x, got10 = true;
        if (!got90 && v >= 0.9f) v90 = x, got90 = true;
    }
    return got10 && got90 ? v10 - v90 : -1.0f;
}

}  // namespace

TEST_F(RenderTest, SphereOnPlaneShadowFollowsTheSunAndMatchesRayTracing) {
    const double small = 3.0 * PI / 180.0, large = 6.0 * PI / 180.0;
    const ShadowScene a = renderSphereOnPlane(small, 1), b = renderSphereOnPlane(large, 1);
    const ShadowScene none = renderSphereOnPlane(small, 0);

    // 1. The lit side (the sphere where it faces the sun, the ground away from the sphere) against the
    //    ray-traced reference.
    ImageRGBA want = a.hdr;
    double sumErr = 0, maxErr = 0;
    int count = 0;
    for (int y = 2; y < a.size; y += 5)
        for (int x = 2; x < a.size; x += 5) {
            glm::vec3 p, n;
            bool onSphere = false;
            if (!surfaceAt(a, x, y, p, n, onSphere)) continue;
            if (onSphere ? glm::dot(n, kSunDir) < 0.2f || n.y < 0.3f : std::hypot(p.x, p.z) < 2.0f) continue;
            float visible = 0.0f;
            const float sun = tracedSun(p, n, small, visible);
            if (visible < 1.0f) continue;
            const float albedo = onSphere ? kSphereAlbedo : kGroundAlbedo;
            const float ref = albedo / PI_F * (sun + tracedSky(p, n, onSphere));
            const float got = a.hdr.at(x, y).g;
            want.at(x, y) = glm::vec4(ref);
            const double e = std::abs(got - ref) / ref;
            sumErr += e;
            maxErr = std::max(maxErr, e);
            ++count;
        }
    ASSERT_GT(count, 500);
    std::printf("lit side against ray tracing: %d points, mean relative error %.2f%%, max %.2f%%\n", count,
                100.0 * sumErr / count, 100.0 * maxErr);
    EXPECT_LT(sumErr / count, 0.02);
    EXPECT_LT(maxErr, 0.05);
    if (HasFailure()) writeDiff("shadow-lit", a.hdr, want);

    // 2. The shadow falls opposite the sun: the light the ground lost, weighted by position, lies on -X for
    //    a sun from +X (the shadow's ellipse centres at (-r / tan(elevation), 0, 0); seen from above, the
    //    sphere hides its near half, so the visible part centres farther out).
    glm::dvec2 centroid(0.0);
    double lost = 0.0;
    for (int y = 0; y < a.size; ++y)
        for (int x = 0; x < a.size; ++x) {
            glm::vec3 p, n;
            bool onSphere = false;
            if (!surfaceAt(a, x, y, p, n, onSphere) || onSphere) continue;
            const double l = std::max(0.0f, none.hdr.at(x, y).g - a.hdr.at(x, y).g);
            centroid += l * glm::dvec2(p.x, p.z);
            lost += l;
        }
    ASSERT_GT(lost, 0.0) << "the sphere casts a shadow";
    centroid /= lost;
    std::printf("shadow centroid (%.3f, %.3f): the sun is toward +X\n", centroid.x, centroid.y);
    EXPECT_LT(centroid.x, -0.3);
    EXPECT_LT(std::abs(centroid.y), 0.05);

    // 3. The penumbra widens with the sun's size, as in the ray-traced reference.
    auto traced = [](double halfAngle) {
        return [halfAngle](float x) {
            float v = 0.0f;
            tracedSun(glm::vec3(x, 0.0f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f), halfAngle, v);
            return v;
        };
    };
    const float wa = penumbraWidth([&](float x) { return renderedVisibility(a, x); });
    const float wb = penumbraWidth([&](float x) { return renderedVisibility(b, x); });
    const float ra = penumbraWidth(traced(small)), rb = penumbraWidth(traced(large));
    std::printf(
        "penumbra 10-90%% width: 3 deg sun %.3f m (ray traced %.3f), 6 deg sun %.3f m (ray traced %.3f)\n",
        wa, ra, wb, rb);
    ASSERT_GT(wa, 0.0f);
    ASSERT_GT(wb, 0.0f);
    EXPECT_GT(wb, 1.5f * wa);
    EXPECT_NEAR(wa / ra, 1.0, 0.3);
    EXPECT_NEAR(wb / rb, 1.0, 0.3);
    // And the profile itself follows the traced visibility.
    for (const auto& [scene, angle] : {std::pair{&a, small}, std::pair{&b, large}}) {
        double diff = 0.0;
        int k = 0;
        for (float x = -2.0f; x < -0.8f; x += 0.01f, ++k)
            diff += std::abs(renderedVisibility(*scene, x) - traced(angle)(x));
        std::printf("mean visibility error along the edge (%.0f deg): %.3f\n", angle * 180.0 / PI, diff / k);
        EXPECT_LT(diff / k, 0.05);
    }
}

// A drawn ground in a still scene reads its shadows baked over it (ShadowMaps::bakeGround) from the second
// frame on: the same shading as the per-pixel lookups of the first frame, and the same penumbra.
TEST_F(RenderTest, ADrawnGroundInAStillSceneReadsItsBakedShadows) {
    const double halfAngle = 3.0 * PI / 180.0;
    const ShadowScene first = renderSphereOnPlane(halfAngle, 1, 1),
                      later = renderSphereOnPlane(halfAngle, 1, 2);
    EXPECT_EQ(first.bakedGround, glm::ivec2(0));
    EXPECT_GT(later.bakedGround.x, 256);
    // The difference in units of the sun's light on the ground (blockedError).
    const float lit = kGroundAlbedo / PI_F * kSunPower * kSunDir.y;
    const BlockedError d = blockedError(first.size, first.size, [&](int x, int y) -> std::optional<double> {
        glm::vec3 p, normal;
        bool onSphere = false;
        if (!surfaceAt(first, x, y, p, normal, onSphere) || onSphere) return std::nullopt;
        return std::abs(first.hdr.at(x, y).g - later.hdr.at(x, y).g) / lit;
    });
    const float wFirst = penumbraWidth([&](float x) { return renderedVisibility(first, x); });
    const float wLater = penumbraWidth([&](float x) { return renderedVisibility(later, x); });
    std::printf(
        "baked ground %dx%d: %.4f%% of the sun's light off the per-pixel frame on average, %.2f%% in the "
        "worst "
        "4x4 block; penumbra %.3f m (per pixel %.3f m, ray traced 0.124 m)\n",
        later.bakedGround.x, later.bakedGround.y, 100.0 * d.mean, 100.0 * d.worstBlock, wLater, wFirst);
    ASSERT_GT(d.count, 50000);
    EXPECT_LT(d.mean, 0.002);
    EXPECT_LT(d.worstBlock, 0.06);
    EXPECT_NEAR(wLater, wFirst, 0.2f * wFirst);
}

namespace {

// One mesh: a 2 m floor tile with a ball of radius 0.3 m floating over it, its centre 0.8 m up.
io::Mesh ballOverTile() {
    io::Mesh mesh = io::planeGrid(2.0f, 8);
    const io::Mesh ball = io::uvSphere(0.3f, 48, 96);
    const auto offset = static_cast<std::uint32_t>(mesh.positions.size());
    for (std::size_t i = 0; i < ball.positions.size(); ++i) {
        mesh.positions.push_back(ball.positions[i] + glm::vec3(0.0f, 0.8f, 0.0f));
        mesh.normals.push_back(ball.normals[i]);
        mesh.uvs.push_back(ball.uvs[i]);
    }
    for (std::uint32_t idx : ball.indices) mesh.indices.push_back(idx + offset);
    mesh.primitives = {io::Primitive{0, static_cast<std::uint32_t>(mesh.indices.size()), 0}};
    return mesh;
}

}  // namespace

TEST_F(RenderTest, ObjectShadowsItselfAndTheGroundWithoutAcne) {
    // One mesh: a floor tile with a ball floating over it, under a sun straight above; and a ground receiver
    // beside it. The tile's centre is in the ball's umbra, its corners and the ground are fully lit.
    const io::Mesh mesh = ballOverTile();
    const float sunPower = 4.0f, sky = 0.25f;
    const double halfAngle = 2.0 * PI / 180.0;
    const float omega = static_cast<float>(TWO_PI * (1.0 - std::cos(halfAngle)));
    Renderer r;
    const int size = 256;
    r.resize(size, size, 1);
    r.setEnvironment(
        envmap::sunAndSky({512,
                           {{glm::vec3(0.0f, 1.0f, 0.0f), halfAngle, glm::vec3(sunPower / omega)}},
                           glm::vec3(sky),
                           glm::vec3(0.0f),
                           8}),
        EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
    r.setMesh(mesh, glm::mat4(1.0f));
    r.setGround(
        GroundPlane{-0.01f, 8.0f, MaterialOverride{glm::vec3(1.0f), 0.0f, 1.0f, 0.0f}, false, std::nullopt});
    r.setMaterialOverride(MaterialOverride{glm::vec3(1.0f), 0.0f, 1.0f, 0.0f});
    AoOptions ao;
    ao.enabled = false;
    r.setAmbientOcclusion(ao);
    r.setShProjection(ShMethod::Exact, 1);
    ASSERT_EQ(render::RendererInspection(r).shadowedLightCount(), 1);
    Camera cam;
    cam.position = {0.0f, 3.0f, 3.0f};  // sees the tile under the ball
    cam.fovY = 0.9f;
    r.render(cam);
    const ImageRGBA hdr = r.readHdr();
    auto at = [&](const glm::vec3& p) {
        const glm::vec4 c = cam.projection(1.0f) * cam.view() * glm::vec4(p, 1.0f);
        const int x = static_cast<int>((c.x / c.w * 0.5f + 0.5f) * size),
                  y = static_cast<int>((0.5f - c.y / c.w * 0.5f) * size);
        return hdr.at(x, y).g;
    };
    const float lit = (sunPower + PI_F * sky) / PI_F, umbra = sky;  // white Lambertian: E / pi
    // Under the ball: the umbra reaches 0.3 - 0.8 tan(2 deg) = 0.27 from the centre.
    for (const glm::vec3& p : {glm::vec3(0.0f), glm::vec3(0.15f, 0.0f, 0.1f), glm::vec3(-0.1f, 0.0f, -0.15f)})
        EXPECT_NEAR(at(p), umbra, 0.02f * lit) << "in the umbra at (" << p.x << ", " << p.z << ")";
    for (const glm::vec3& p : {glm::vec3(0.8f, 0.0f, 0.8f), glm::vec3(-0.8f, 0.0f, 0.7f),
                               glm::vec3(2.0f, -0.01f, 1.5f), glm::vec3(-2.5f, -0.01f, -2.0f)})
        EXPECT_NEAR(at(p), lit, 0.01f * lit) << "fully lit at (" << p.x << ", " << p.z << ")";
    // Self-shadowing acne: the whole lit part of the tile is within 1% of the lit value.
    int acne = 0, n = 0;
    for (float x = -0.95f; x <= 0.95f; x += 0.05f)
        for (float z = -0.95f; z <= 0.95f; z += 0.05f) {
            if (std::hypot(x, z) < 0.45f) continue;  // the ball's shadow and penumbra
            // Points the ball hides from the camera.
            const glm::vec3 d = glm::normalize(glm::vec3(x, 0.0f, z) - cam.position),
                            oc = cam.position - glm::vec3(0.0f, 0.8f, 0.0f);
            const float b = glm::dot(oc, d);
            if (b * b - (glm::dot(oc, oc) - 0.35f * 0.35f) > 0.0f) continue;
            ++n;
            acne += std::abs(at({x, 0.0f, z}) - lit) > 0.01f * lit;
        }
    EXPECT_EQ(acne, 0) << "of " << n << " lit tile points";
}

// ---------------------------------------------------------------------------------------------------------
// Environments that change every frame.

TEST_F(RenderTest, GpuPrefilterMatchesTheCpuReference) {
    const envmap::EnvMap env = envmap::loadEnvMap(fs::path(ARLIGHT_ASSET_DIR) / "hdri" / "apartment.exr");
    EnvironmentSettings settings{0.0f, 1.0f, 32, 6, 64, {}};
    settings.lights.maxLights = 0;
    Renderer r;
    r.resize(8, 8, 1);
    r.setEnvironment(env, settings);
    const envmap::PrefilteredCube cpu = render::RendererInspection(r).prefiltered();
    r.updateEnvironment(env);
    const envmap::PrefilteredCube gpu = render::RendererInspection(r).readPrefiltered();
    ASSERT_EQ(gpu.levels.size(), cpu.levels.size());
    for (std::size_t l = 0; l < cpu.levels.size(); ++l) {
        double sum = 0.0, ref = 0.0, worst = 0.0;
        int n = 0;
        for (int f = 0; f < 6; ++f) {
            const ImageRGB& a = gpu.levels[l][static_cast<std::size_t>(f)];
            const ImageRGB& b = cpu.levels[l][static_cast<std::size_t>(f)];
            ASSERT_EQ(a.width(), b.width());
            for (std::size_t i = 0; i < a.size(); ++i, ++n) {
                const double e = glm::length(a.data()[i] - b.data()[i]);
                sum += e;
                ref += glm::length(b.data()[i]);
                worst = std::max(worst, e / std::max(0.05, static_cast<double>(glm::length(b.data()[i]))));
            }
        }
        std::printf(
            "prefilter level %zu (%dx%d): GPU against CPU, mean error %.3f%% of the mean, worst texel "
            "%.1f%%\n",
            l, gpu.levels[l][0].width(), gpu.levels[l][0].width(), 100.0 * sum / ref, 100.0 * worst);
        // Half-float storage and seamless cube filtering on the GPU against clamped faces on the CPU.
        EXPECT_LT(sum / ref, 0.02) << "level " << l;
    }
}

TEST_F(RenderTest, RotatingEnvironmentGivesRotatingCoefficients) {
    const envmap::EnvMap env = envmap::loadEnvMap(fs::path(ARLIGHT_ASSET_DIR) / "hdri" / "studio.exr");
    EnvironmentSettings settings{0.0f, 1.0f, 16, 3, 16, {}};
    settings.lights.maxLights = 0;
    Renderer r;
    r.resize(8, 8, 1);
    r.setEnvironment(env, settings);
    r.setShProjection(ShMethod::Exact, 1);
    const sh::ShCoeffs L0 = sh::projectExact(env);
    double worstCpu = 0.0, worstRotation = 0.0;
    for (int frame = 0; frame < 60; ++frame) {
        const float angle = static_cast<float>(frame) * static_cast<float>(TWO_PI) / 60.0f;
        const envmap::EnvMap turned = env.rotatedY(angle);
        r.updateEnvironment(turned);
        r.projectSh(1.0f / 30.0f);
        sh::ShCoeffs gpuL, gpuE;
        render::RendererInspection(r).readShCoefficients(gpuL, gpuE);
        const sh::ShCoeffs cpuL = sh::projectExact(turned), rotated = sh::rotateY(L0, angle);
        for (std::size_t k = 0; k < 9; ++k) {
            worstCpu =
                std::max(worstCpu, static_cast<double>(glm::length(gpuL[k] - cpuL[k]) / glm::length(L0[0])));
            worstRotation = std::max(
                worstRotation, static_cast<double>(glm::length(gpuL[k] - rotated[k]) / glm::length(L0[0])));
        }
    }
    std::printf(
        "60 frames of a turning probe: GPU coefficients within %.2e of each frame's CPU projection, %.2e of "
        "the rotated first frame's (x |L00|)\n",
        worstCpu, worstRotation);
    EXPECT_LT(worstCpu, 2e-4);
    // The resampling of a rotated lat-long map blurs it a little; the rotation of the coefficients is exact.
    EXPECT_LT(worstRotation, 1e-3);
}

namespace {

// A uniform probe of `radiance`.
envmap::EnvMap uniformProbe(float radiance) {
    return envmap::EnvMap(ImageRGB(64, 32, glm::vec3(radiance)), envmap::Projection::LatLong);
}

// An 8 x 8 renderer with `probe` as it is (no lights extracted).
void setUpLightless(Renderer& r, const envmap::EnvMap& probe) {
    EnvironmentSettings settings{0.0f, 1.0f, 16, 2, 8, {}};
    settings.lights.maxLights = 0;
    r.resize(8, 8, 1);
    r.setEnvironment(probe, settings);
}

}  // namespace

TEST_F(RenderTest, SmoothedCoefficientsFollowAStepWithTheirTimeConstant) {
    const envmap::EnvMap dim = uniformProbe(1.0f), bright = uniformProbe(3.0f);
    Renderer r;
    setUpLightless(r, dim);
    r.setShProjection(ShMethod::Exact, 1);
    const float tau = 0.5f, dt = 1.0f / 30.0f;
    r.setShSmoothing(tau);
    r.projectSh(dt);  // the first projection is taken as it is
    sh::ShCoeffs L, E;
    render::RendererInspection(r).readShCoefficients(L, E);
    const float a = L[0].g, b = 3.0f * a;
    EXPECT_NEAR(a, std::sqrt(4.0f * PI_F), 1e-3f) << "a uniform probe of radiance 1 has L00 = sqrt(4 pi)";
    r.updateEnvironment(bright);
    for (int frame = 1; frame <= 45; ++frame) {
        r.projectSh(dt);
        render::RendererInspection(r).readShCoefficients(L, E);
        const float t = static_cast<float>(frame) * dt, want = b - (b - a) * std::exp(-t / tau);
        EXPECT_NEAR(L[0].g, want, 1e-4f * b) << "frame " << frame;
        if (frame == 15) {
            EXPECT_NEAR((L[0].g - a) / (b - a), 1.0f - std::exp(-1.0f), 1e-4f)
                << "63% of the step after one time constant";
        }
    }
    EXPECT_THROW(r.setShSmoothing(-1.0f), Error);
}

// projectSh does only what changed: an unchanged probe is not projected again once its smoothing has
// settled (to float precision), a change is; setShEveryFrame projects every time.
TEST_F(RenderTest, AnUnchangedProbeIsProjectedOnlyUntilItsCoefficientsSettle) {
    Renderer r;
    setUpLightless(r, uniformProbe(1.0f));
    const RendererInspection inspect(r);
    r.projectSh();
    r.projectSh();
    EXPECT_EQ(inspect.shProjections(), 1) << "the same probe again";
    r.setShProjection(ShMethod::Uniform, 16);
    r.projectSh();
    r.projectSh();
    EXPECT_EQ(inspect.shProjections(), 2) << "new projection settings";
    // Smoothed toward a new probe: 1 - exp(-dt / tau) of what is left each frame, until 1e-6 of the step
    // is left: ln(1e-6) / ln(exp(-1/15)) = 207.2, so 208 projections, then none.
    r.setShProjection(ShMethod::Exact, 1);
    r.projectSh();
    r.setShSmoothing(0.5f);
    r.updateEnvironment(uniformProbe(3.0f));
    for (int frame = 0; frame < 400; ++frame) r.projectSh(1.0f / 30.0f);
    EXPECT_EQ(inspect.shProjections(), 3 + 208);
    sh::ShCoeffs L, E;
    inspect.readShCoefficients(L, E);
    EXPECT_NEAR(L[0].g, 3.0f * std::sqrt(4.0f * PI_F), 1e-5f) << "settled on the bright probe";
    r.setShEveryFrame(true);
    r.projectSh(1.0f / 30.0f);
    r.projectSh(1.0f / 30.0f);
    EXPECT_EQ(inspect.shProjections(), 3 + 208 + 2);
}

// ---------------------------------------------------------------------------------------------------------
// AR: a plate behind the object, the ground as a shadow catcher (differential rendering).

// At one sample a pixel, a still view reads the object's lights' visibility as the frame before it kept it
// on screen (one fetch instead of the PCSS taps): the frame it reads differs from the one that looked the
// maps up by the 8-bit rounding of each light's visibility alone. A moved camera, redrawn maps or new
// targets look the maps up again, and MSAA never keeps it.
TEST_F(RenderTest, AStillViewReadsTheObjectsShadowsKeptOnScreen) {
    const io::Mesh mesh = ballOverTile();
    const double halfAngle = 4.0 * PI / 180.0;
    const float omega = static_cast<float>(TWO_PI * (1.0 - std::cos(halfAngle)));
    const envmap::EnvMap probe = envmap::sunAndSky(
        {512,
         {{glm::normalize(glm::vec3(0.6f, 1.0f, 0.3f)), halfAngle, glm::vec3(4.0f / omega)},
          {glm::normalize(glm::vec3(-0.5f, 1.0f, -0.2f)), halfAngle, glm::vec3(2.0f / omega)}},
         glm::vec3(0.25f),
         glm::vec3(0.0f),
         8});
    const int w = 320, h = 240;
    const auto setUp = [&](Renderer& r, int samples) {
        r.resize(w, h, samples);
        r.setAntialiasing(samples == 1 ? Antialiasing::Fxaa : Antialiasing::Msaa);
        r.setEnvironment(probe, EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
        r.setPlate(ImageRGBA(
            w, h,
            glm::vec4(0.1f, 0.1f, 0.1f, 1.0f)));  // (alpha 0 in the frame: what the object does not cover)
        r.setMesh(mesh, glm::mat4(1.0f));
        r.setMaterialOverride(MaterialOverride{glm::vec3(0.8f), 0.0f, 0.5f, 0.5f});
        AoOptions ao;
        ao.enabled = false;
        r.setAmbientOcclusion(ao);
        r.setShProjection(ShMethod::Exact, 1);
    };
    Camera cam;
    cam.position = {1.2f, 2.4f, 2.6f};
    cam.target = {0.0f, 0.3f, 0.0f};
    cam.fovY = 0.8f;
    Renderer r;
    setUp(r, 1);
    const RendererInspection inspect(r);
    ASSERT_EQ(inspect.shadowedLightCount(), 2);
    const auto frame = [&](const Camera& c) {
        r.render(c);
        return r.readHdr();
    };
    const ImageRGBA looked = frame(cam);
    EXPECT_FALSE(inspect.objectVisibilityRead()) << "the first frame of a view looks the maps up";
    const ImageRGBA kept = frame(cam);
    EXPECT_FALSE(inspect.objectVisibilityRead()) << "the second keeps what it looks up";
    const ImageRGBA read = frame(cam);
    EXPECT_TRUE(inspect.objectVisibilityRead());
    // The difference in units of the brightest pixel; the object's shadows are there to be kept.
    float brightest = 0.0f;
    int shadowed = 0, drawn = 0;
    for (std::size_t i = 0; i < looked.size(); ++i) brightest = std::max(brightest, looked.data()[i].g);
    double keptOff = 0.0, readOff = 0.0, readSum = 0.0;
    for (std::size_t i = 0; i < looked.size(); ++i) {
        const float g = looked.data()[i].g;
        if (looked.data()[i].a < 0.5f) continue;
        ++drawn;
        shadowed += g > 0.05f * brightest && g < 0.6f * brightest;
        keptOff = std::max(keptOff, static_cast<double>(std::abs(kept.data()[i].g - g)));
        const double d = std::abs(read.data()[i].g - g);
        readOff = std::max(readOff, d);
        readSum += d;
    }
    std::printf(
        "visibility kept on screen: %d object pixels, %d of them shadowed; the frame that keeps it %.5f off "
        "the one that looks the maps up at worst, the one that reads it %.5f at worst and %.6f on average "
        "(units of the brightest pixel)\n",
        drawn, shadowed, keptOff / brightest, readOff / brightest, readSum / drawn / brightest);
    ASSERT_GT(drawn, 15000);
    ASSERT_GT(shadowed, 1500);
    EXPECT_LT(keptOff, 1e-4 * brightest);
    EXPECT_LT(readOff, 1.0 / 255.0 * brightest);  // (each light's share rounded to 1/255)
    EXPECT_LT(readSum / drawn, 0.05 / 255.0 * brightest);
    // A moved camera looks the maps up again: the frame of a renderer that has only drawn that view.
    Camera moved = cam;
    moved.position = {-1.5f, 2.0f, 2.4f};
    const ImageRGBA movedFrame = frame(moved);
    EXPECT_FALSE(inspect.objectVisibilityRead());
    Renderer fresh;
    setUp(fresh, 1);
    fresh.render(moved);
    const ImageRGBA freshFrame = fresh.readHdr();
    double movedOff = 0.0;
    for (std::size_t i = 0; i < freshFrame.size(); ++i)
        movedOff =
            std::max(movedOff, static_cast<double>(glm::length(freshFrame.data()[i] - movedFrame.data()[i])));
    EXPECT_LT(movedOff, 1e-4 * brightest);
    (void)frame(moved);
    (void)frame(moved);
    EXPECT_TRUE(inspect.objectVisibilityRead()) << "still again from the third frame";
    // Redrawn maps (the lights turn with the probe) and new targets each start over.
    r.setEnvironmentRotation(0.3f);
    (void)frame(moved);
    EXPECT_FALSE(inspect.objectVisibilityRead());
    (void)frame(moved);
    (void)frame(moved);
    EXPECT_TRUE(inspect.objectVisibilityRead());
    r.resize(w + 2, h, 1);
    r.resize(w, h, 1);
    (void)frame(moved);
    EXPECT_FALSE(inspect.objectVisibilityRead());
    // MSAA looks the maps up in every frame.
    Renderer msaa;
    setUp(msaa, 4);
    for (int k = 0; k < 3; ++k) msaa.render(cam);
    EXPECT_FALSE(RendererInspection(msaa).objectVisibilityRead());
}
