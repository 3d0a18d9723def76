// GPU passes against their CPU references, on a headless context (llvmpipe without a GPU).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "arlight/ao/Occlusion.h"
#include "arlight/core/Color.h"
#include "arlight/core/Error.h"
#include "arlight/core/Math.h"
#include "arlight/envmap/Synthetic.h"
#include "arlight/gpu/GlTest.h"
#include "arlight/io/ImageIO.h"
#include "arlight/io/MeshIO.h"
#include "arlight/io/Shapes.h"
#include "arlight/post/Post.h"
#include "arlight/render/Inspection.h"
#include "arlight/render/PlateMatch.h"
#include "arlight/render/Renderer.h"
#include "arlight/render/Shading.h"
#include "arlight/sh/Irradiance.h"
#include "arlight/sh/Projection.h"

namespace fs = std::filesystem;
using namespace arlight;
using namespace arlight::render;

namespace {

using RenderTest = gpu::testing::GlTest;

envmap::EnvMap park() {
    return envmap::loadEnvMap(fs::path(ARLIGHT_ASSET_DIR) / "hdri" / "park.exr");
}

// Camera on +Z looking at the origin; the unit sphere fills the middle of the frame.
Camera frontCamera() {
    Camera c;
    c.position = {0.0f, 0.0f, 3.0f};
    c.fovY = 0.8f;
    return c;
}

// Ray through pixel (x, y) (row 0 at the top) hits the unit sphere? Gives the normal there.
bool sphereNormalAt(const Camera& cam, int w, int h, int x, int y, glm::vec3& n) {
    const glm::mat4 inv =
        glm::inverse(cam.projection(static_cast<float>(w) / static_cast<float>(h)) * cam.view());
    const glm::vec2 ndc(2.0f * (static_cast<float>(x) + 0.5f) / static_cast<float>(w) - 1.0f,
                        1.0f - 2.0f * (static_cast<float>(y) + 0.5f) / static_cast<float>(h));
    const glm::vec4 a = inv * glm::vec4(ndc, -1, 1), b = inv * glm::vec4(ndc, 1, 1);
    const glm::vec3 o = glm::vec3(a) / a.w, d = glm::normalize(glm::vec3(b) / b.w - o);
    const float bq = glm::dot(o, d), c = glm::dot(o, o) - 1.0f, disc = bq * bq - c;
    if (disc < 0.0f) return false;
    n = glm::normalize(o + (-bq - std::sqrt(disc)) * d);
    return true;
}

void writeDiff(const std::string& name, const ImageRGBA& got, const ImageRGBA& want) {
    const fs::path dir = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "render";
    fs::create_directories(dir);
    ImageRGBA diff(got.width(), got.height());
    for (std::size_t i = 0; i < got.size(); ++i)
        diff.data()[i] = glm::vec4(glm::abs(glm::vec3(got.data()[i] - want.data()[i])) * 10.0f, 1.0f);
    io::writeImage(dir / (name + "-got.exr"), got);
    io::writeImage(dir / (name + "-diff.png"), diff);
}

}  // namespace

TEST_F(RenderTest, GpuShProjectionMatchesCpu) {
    Renderer r;
    r.resize(8, 8, 1);
    r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
    for (const auto& [method, n] :
         {std::pair{ShMethod::Exact, 0}, std::pair{ShMethod::Uniform, 32}, std::pair{ShMethod::Uniform, 7}}) {
        r.setShProjection(method, std::max(n, 1));
        r.projectSh();
        sh::ShCoeffs gpuL, gpuE;
        render::RendererInspection(r).readShCoefficients(gpuL, gpuE);
        const sh::ShCoeffs cpuL = method == ShMethod::Exact
                                      ? sh::projectExact(render::RendererInspection(r).residual())
                                      : sh::projectUniform(render::RendererInspection(r).residual(), n);
        const sh::ShCoeffs cpuE = sh::convolveCosine(cpuL);
        // Exact: float against double sums. Uniform: GPU bilinear filtering has coarse fixed-point weights
        // (8 bits on llvmpipe), which matters when a few samples land next to the sun.
        const float tol = (method == ShMethod::Exact ? 2e-4f : 3e-3f) * glm::length(cpuL[0]);
        for (std::size_t i = 0; i < 9; ++i) {
            EXPECT_LT(glm::length(gpuL[i] - cpuL[i]), tol) << "coefficient " << i << " n " << n;
            EXPECT_LT(glm::length(gpuE[i] - cpuE[i]), tol * 4.0f) << "coefficient " << i << " n " << n;
        }
    }
}

TEST_F(RenderTest, WhiteFurnaceLambertianRendersAtRadianceOne) {
    Renderer r;
    r.resize(96, 96, 4);
    r.setEnvironment(envmap::EnvMap(ImageRGB(64, 32, glm::vec3(1.0f)), envmap::Projection::LatLong),
                     EnvironmentSettings{0.0f, 1.0f, 16, 3, 16, {}});
    r.setMesh(io::uvSphere(1.0f), glm::mat4(1.0f));
    r.setMaterialOverride(MaterialOverride{glm::vec3(1.0f), 0.0f, 1.0f, 0.0f});
    r.setShProjection(ShMethod::Exact, 1);
    r.render(frontCamera());
    const ImageRGBA hdr = r.readHdr();
    double maxErr = 0;
    for (const glm::vec4& p : hdr.pixels())
        maxErr = std::max(maxErr, static_cast<double>(std::abs(p.g - 1.0f)));
    EXPECT_LT(maxErr, 0.01) << "every pixel, object and background, is radiance 1";
}

TEST_F(RenderTest, DiffuseAndGlossySphereMatchCpuShading) {
    const int W = 160, H = 120;
    Renderer r;
    r.resize(W, H, 1);
    r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 64, 6, 64, {}});
    r.setMesh(io::uvSphere(1.0f), glm::mat4(1.0f));
    r.setShProjection(ShMethod::Exact, 1);
    ASSERT_FALSE(r.lights().empty())
        << "park.exr's sun is extracted, and its light is held against the CPU shading too";
    const sh::ShCoeffs E = sh::convolveCosine(sh::projectExact(render::RendererInspection(r).residual()));
    const Camera cam = frontCamera();
    for (const MaterialOverride& m : {MaterialOverride{glm::vec3(0.8f, 0.5f, 0.3f), 0.0f, 1.0f, 0.0f},
                                      MaterialOverride{glm::vec3(0.6f), 0.0f, 0.4f, 0.5f},
                                      MaterialOverride{glm::vec3(0.9f), 1.0f, 0.2f, 0.5f}}) {
        r.setMaterialOverride(m);
        r.render(cam);
        const ImageRGBA hdr = r.readHdr();
        ImageRGBA want = hdr;
        double sumErr = 0, maxErr = 0;
        int n = 0;
        for (int y = 0; y < H; y += 3)
            for (int x = 0; x < W; x += 3) {
                glm::vec3 normal;
                if (!sphereNormalAt(cam, W, H, x, y, normal) || normal.z < 0.3f)
                    continue;  // away from the silhouette
                const glm::vec3 v = glm::normalize(cam.position - normal);
                const glm::vec3 ref = shadeCpu({m.baseColor, m.metallic, m.roughness, m.reflectance}, normal,
                                               v, E, &render::RendererInspection(r).prefiltered(),
                                               &render::RendererInspection(r).dfg(), r.lights());
                const glm::vec3 got(hdr.at(x, y));
                want.at(x, y) = glm::vec4(ref, 1.0f);
                const double e = glm::length(got - ref) / std::max(0.05f, glm::length(ref));
                sumErr += e;
                maxErr = std::max(maxErr, e);
                ++n;
            }
        ASSERT_GT(n, 300);
        // Tessellated normals and half-float targets against analytic normals: small errors.
        EXPECT_LT(sumErr / n, 0.01) << "metallic " << m.metallic << " roughness " << m.roughness;
        EXPECT_LT(maxErr, 0.15) << "metallic " << m.metallic << " roughness " << m.roughness;
        if (HasFailure()) writeDiff("sphere", hdr, want);
    }
}

TEST_F(RenderTest, DisplayEncodingMatchesCpu) {
    Renderer r;
    r.resize(64, 32, 1);
    r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
    r.setShProjection(ShMethod::Exact, 1);
    r.render(frontCamera());
    const float ev = -1.5f;
    const std::vector<unsigned char> gpu = r.readDisplay(ev);
    ImageRGBA hdr = r.readHdr();
    for (auto& p : hdr.pixels()) p = glm::vec4(glm::vec3(p) * std::exp2(ev), p.a);
    const std::vector<unsigned char> cpu = io::encodeSrgb8(hdr);
    ASSERT_EQ(gpu.size(), cpu.size());
    int maxDiff = 0;
    for (std::size_t i = 0; i < gpu.size(); ++i)
        maxDiff = std::max(maxDiff, std::abs(int(gpu[i]) - int(cpu[i])));
    EXPECT_LE(maxDiff, 1);
}

TEST_F(RenderTest, BackgroundFollowsTheLatLongConvention) {
    // A camera looking along +X sees the lat-long image's centre texel.
    ImageRGB img(64, 32, glm::vec3(0.0f));
    img.at(32, 16) = img.at(31, 16) = img.at(32, 15) = img.at(31, 15) = glm::vec3(10.0f);
    Renderer r;
    r.resize(33, 33, 1);
    r.setEnvironment(envmap::EnvMap(img, envmap::Projection::LatLong),
                     EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
    Camera c;
    c.position = glm::vec3(0.0f);
    c.target = glm::vec3(1, 0, 0);
    c.fovY = 0.2f;
    r.setShProjection(ShMethod::Exact, 1);
    r.render(c);
    EXPECT_GT(r.readHdr().at(16, 16).r, 5.0f);
    // Turned a quarter about +Y, the light that came from +X comes from rotateY(+X, pi/2) = -Z.
    r.setEnvironment(envmap::EnvMap(img, envmap::Projection::LatLong),
                     EnvironmentSettings{static_cast<float>(PI / 2), 1.0f, 16, 2, 8, {}});
    c.target = glm::vec3(0, 0, -1);
    r.render(c);
    EXPECT_GT(r.readHdr().at(16, 16).r, 5.0f);
    c.target = glm::vec3(1, 0, 0);
    r.render(c);
    EXPECT_LT(r.readHdr().at(16, 16).r, 0.1f);
}

TEST_F(RenderTest, RejectsBadFrameSizes) {
    Renderer r;
    EXPECT_THROW(r.resize(0, 10, 1), Error);
    EXPECT_THROW(r.resize(100000, 100000, 1), Error);
}

namespace {

io::Mesh suzanne() {
    return io::readMesh(fs::path(ARLIGHT_ASSET_DIR) / "models" / "suzanne.obj");
}

std::vector<float> cpuAo(const io::Mesh& mesh, const glm::mat4& model, const ao::Settings& st) {
    std::vector<glm::vec3> world(mesh.positions.size());
    for (std::size_t i = 0; i < world.size(); ++i)
        world[i] = glm::vec3(model * glm::vec4(mesh.positions[i], 1.0f));
    return ao::vertexAccessibility(world, mesh.indices, st);
}

}  // namespace

TEST_F(RenderTest, AmbientOcclusionGpuAndCpuPathsAgree) {
    const io::Mesh mesh = suzanne();
    const glm::mat4 model = glm::scale(glm::mat4(1.0f), glm::vec3(0.5f));
    Renderer r;
    r.resize(96, 72, 1);
    r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 16, 3, 16, {}});
    r.setMesh(mesh, model);
    Camera cam = frontCamera();
    ImageRGBA images[2];
    for (bool gpu : {true, false}) {
        AoOptions o;
        o.device = gpu ? AoDevice::Gpu : AoDevice::Cpu;
        r.setAmbientOcclusion(o);
        r.render(cam);
        images[gpu ? 0 : 1] = r.readHdr();
        const std::vector<float> got = render::RendererInspection(r).readAo(),
                                 want = cpuAo(mesh, model, o.settings);
        ASSERT_EQ(got.size(), want.size());
        double maxErr = 0;
        for (std::size_t i = 0; i < got.size(); ++i)
            maxErr = std::max(maxErr, static_cast<double>(std::abs(got[i] - want[i])));
        EXPECT_LT(maxErr, gpu ? 1e-4 : 1e-7) << (gpu ? "gpu" : "cpu");
    }
    double diff = 0;
    for (std::size_t i = 0; i < images[0].size(); ++i)
        diff += glm::length(glm::vec3(images[0].data()[i] - images[1].data()[i]));
    EXPECT_LT(diff / static_cast<double>(images[0].size()), 1e-3);
    if (HasFailure()) {
        writeDiff("ao-gpu-vs-cpu", images[0], images[1]);
        io::writeImage(fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "render" / "ao-cpu-path.exr", images[1]);
    }
}

TEST_F(RenderTest, AmbientOcclusionDarkensOnlyWhereOccluded) {
    Renderer r;
    r.resize(128, 96, 1);
    r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 16, 3, 16, {}});
    r.setMesh(suzanne(), glm::scale(glm::mat4(1.0f), glm::vec3(0.5f)));
    r.setMaterialOverride(MaterialOverride{glm::vec3(0.8f), 0.0f, 1.0f, 0.0f});
    AoOptions o;
    r.setAmbientOcclusion(o);
    r.render(frontCamera());
    const ImageRGBA on = r.readHdr();
    o.enabled = false;
    r.setAmbientOcclusion(o);
    r.render(frontCamera());
    const ImageRGBA off = r.readHdr();
    const std::vector<float> disabled = render::RendererInspection(r).readAo();
    EXPECT_TRUE(std::all_of(disabled.begin(), disabled.end(), [](float v) { return v == 1.0f; }));
    double darkest = 1.0;
    int brighter = 0;
    for (std::size_t i = 0; i < on.size(); ++i) {
        const float a = on.data()[i].g, b = off.data()[i].g;
        if (a > b * 1.002f + 1e-4f) ++brighter;
        if (b > 0.05f) darkest = std::min(darkest, static_cast<double>(a / b));
    }
    EXPECT_EQ(brighter, 0) << "occlusion never brightens";
    EXPECT_LT(darkest, 0.7) << "the creases (eyes, mouth, ears) are darker";
}

TEST_F(RenderTest, DeformingMeshUpdatesTheOcclusion) {
    io::Mesh torus = io::torus(1.0f, 0.4f, 48, 24);
    Renderer r;
    r.resize(32, 32, 1);
    r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
    r.setMesh(torus, glm::mat4(1.0f));
    // All pairs: the result does not depend on how the tree was refitted, so a fresh solve must match.
    AoOptions o;
    o.settings.method = ao::Method::Pairs;
    r.setAmbientOcclusion(o);
    r.computeAo();
    const std::vector<float> rest = render::RendererInspection(r).readAo();
    for (auto& p : torus.positions) p = glm::vec3(p.x, p.y + 0.6f * p.x * p.x, p.z);  // bend the ring up
    io::computeNormals(torus);
    r.updateMeshVertices(torus.positions, torus.normals);
    r.computeAo();
    const std::vector<float> moved = render::RendererInspection(r).readAo(),
                             want = cpuAo(torus, glm::mat4(1.0f), o.settings);
    double change = 0, maxErr = 0;
    for (std::size_t i = 0; i < moved.size(); ++i) {
        change = std::max(change, static_cast<double>(std::abs(moved[i] - rest[i])));
        maxErr = std::max(maxErr, static_cast<double>(std::abs(moved[i] - want[i])));
    }
    EXPECT_GT(change, 0.02) << "the occlusion follows the motion";
    EXPECT_LT(maxErr, 1e-4) << "and equals a fresh CPU solve of the moved mesh";
    EXPECT_THROW(r.updateMeshVertices(std::vector<glm::vec3>(3), std::vector<glm::vec3>(3)), Error);
}

TEST_F(RenderTest, PostChainOnTheFrameMatchesTheCpuReference) {
    // The GPU post chain runs on the bottom-up resolved frame (glare direction flipped); read back top-down
    // it must equal the CPU chain on readHdr(). Sizes divisible by 8 keep the 2 x 2 pairings of rows the
    // same both ways up.
    Renderer r;
    r.resize(96, 64, 1);
    r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 16, 3, 16, {}});
    r.setMesh(io::uvSphere(1.0f, 24, 48), glm::mat4(1.0f));
    r.setMaterialOverride(MaterialOverride{glm::vec3(0.9f), 1.0f, 0.05f, 0.5f});
    post::PostSettings s;
    s.bloom.mode = post::BloomMode::Paper;
    s.glare = post::glarePreset(post::GlarePreset::Sunny);
    s.glare.threshold = 1.0f;  // make sure something streaks at this size
    s.exposure.key.reset();
    r.setPost(s);
    Camera cam = frontCamera();
    r.render(cam);
    const ImageRGBA hdr = r.readHdr();
    const ImageRGBA got = render::RendererInspection(r).readPostLinear();
    const post::Exposure e = post::computeExposure(post::measureLuminance(hdr, 0), s.exposure);
    EXPECT_NEAR(render::RendererInspection(r).postExposure().scale / e.scale, 1.0, 1e-3);
    const ImageRGBA want = post::applyPost(hdr, s, e);
    double maxErr = 0, sum = 0;
    for (std::size_t i = 0; i < got.size(); ++i) {
        const double d = glm::length(glm::vec3(got.data()[i] - want.data()[i]));
        maxErr = std::max(maxErr, d);
        sum += d;
    }
    EXPECT_LT(maxErr, 2e-2);
    EXPECT_LT(sum / static_cast<double>(got.size()), 2e-3);
    if (HasFailure()) writeDiff("post-on-frame", got, want);
    // The display bytes are the post result, sRGB-encoded.
    const std::vector<unsigned char> bytes = r.readDisplay(0.0f);
    EXPECT_EQ(bytes.size(), got.size() * 4);
    EXPECT_NEAR(bytes[4 * (32 * 96 + 48) + 1], 255.0 * linearToSrgb(got.at(48, 32).g), 1.5);
}

// ---------------------------------------------------------------------------------------------------------
// Shadows: a sphere on a plane under a synthetic sun, against a ray-traced CPU reference.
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
};

// Renders the scene seen from straight above.
ShadowScene renderSphereOnPlane(double sunHalfAngle, int shadowedLights) {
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
    r.setGround(GroundPlane{0.0f, 6.0f, MaterialOverride{glm::vec3(kGroundAlbedo), 0.0f, 1.0f, 0.0f}, false,
                            std::nullopt});
    AoOptions ao;
    ao.enabled = false;  // the sphere is convex, and the test is about the lights
    r.setAmbientOcclusion(ao);
    ShadowSettings shadows;
    shadows.lights = shadowedLights;
    r.setShadows(shadows);
    r.setShProjection(ShMethod::Exact, 1);
    r.render(s.camera);
    s.hdr = r.readHdr();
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
    const glm::vec4 c = s.camera.projection(1.0f) * s.camera.view() * glm::vec4(p, 1.0f);
    const glm::vec2 ndc = glm::vec2(c) / c.w;
    return {static_cast<int>(std::floor((ndc.x * 0.5f + 0.5f) * static_cast<float>(s.size))),
            static_cast<int>(std::floor((0.5f - ndc.y * 0.5f) * static_cast<float>(s.size)))};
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

TEST_F(RenderTest, ObjectShadowsItselfAndTheGroundWithoutAcne) {
    // One mesh: a floor tile with a ball floating over it, under a sun straight above; and a ground receiver
    // beside it. The tile's centre is in the ball's umbra, its corners and the ground are fully lit.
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

TEST_F(RenderTest, SmoothedCoefficientsFollowAStepWithTheirTimeConstant) {
    const envmap::EnvMap dim(ImageRGB(64, 32, glm::vec3(1.0f)), envmap::Projection::LatLong);
    const envmap::EnvMap bright(ImageRGB(64, 32, glm::vec3(3.0f)), envmap::Projection::LatLong);
    EnvironmentSettings settings{0.0f, 1.0f, 16, 2, 8, {}};
    settings.lights.maxLights = 0;
    Renderer r;
    r.resize(8, 8, 1);
    r.setEnvironment(dim, settings);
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

// ---------------------------------------------------------------------------------------------------------
// AR: a plate behind the object, the ground as a shadow catcher (differential rendering).
namespace {

struct ArScene {
    Camera camera;
    ImageRGBA plate;
    std::vector<unsigned char> plateBytes;
    int width = 320, height = 240;
};

ArScene arScene() {
    ArScene s;
    s.camera.position = {0.0f, 1.6f, 2.6f};
    s.camera.target = {0.0f, 0.1f, 0.0f};
    s.camera.intrinsics = Intrinsics{290.0, 290.0, 161.5, 118.0, s.width, s.height};
    // An 8-bit sRGB "photo": smooth gradients and a texture, so that any change shows.
    s.plate = ImageRGBA(s.width, s.height);
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            const int r = (x * 255) / (s.width - 1), g = (y * 255) / (s.height - 1),
                      b = ((x / 8 + y / 8) % 2) ? 200 : 60;
            s.plate.at(x, y) = glm::vec4(srgb8ToLinear(static_cast<std::uint8_t>(r)),
                                         srgb8ToLinear(static_cast<std::uint8_t>(g)),
                                         srgb8ToLinear(static_cast<std::uint8_t>(b)), 1.0f);
            for (int c : {r, g, b, 255}) s.plateBytes.push_back(static_cast<unsigned char>(c));
        }
    return s;
}

// Renders the AR frame: the plate, a ball of radius 0.3 on the ground (none when `ball` is false), the
// ground as a shadow catcher; `probe` lights it.
std::vector<unsigned char> renderAr(const ArScene& s, const envmap::EnvMap& probe, float rotation, bool ball,
                                    std::optional<io::Mesh> proxy = std::nullopt) {
    Renderer r;
    r.resize(s.width, s.height, 4);
    EnvironmentSettings settings{rotation, 1.0f, 16, 2, 8, {}};
    r.setEnvironment(probe, settings);
    r.setPlate(s.plate);
    if (ball)
        r.setMesh(io::uvSphere(0.3f, 48, 96), glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.3f, 0.0f)));
    r.setMaterialOverride(MaterialOverride{glm::vec3(0.7f), 0.0f, 0.6f, 0.5f});
    GroundPlane g;
    g.size = 6.0f;
    g.catcher = true;
    g.proxy = std::move(proxy);
    r.setGround(g);
    r.setShProjection(ShMethod::Exact, 1);
    r.render(s.camera);
    return r.readDisplay(0.0f);
}

// The ground point seen through pixel (x, y): false above the horizon, and where the ball (radius 0.3
// on the ground at the origin) or its antialiased edge is in the way.
bool groundAt(const ArScene& s, int x, int y, glm::vec3& p) {
    const glm::mat4 inv = glm::inverse(s.camera.projection(1.0f) * s.camera.view());
    const glm::vec2 ndc(2.0f * (static_cast<float>(x) + 0.5f) / static_cast<float>(s.width) - 1.0f,
                        1.0f - 2.0f * (static_cast<float>(y) + 0.5f) / static_cast<float>(s.height));
    const glm::vec4 a = inv * glm::vec4(ndc, -1, 1), b = inv * glm::vec4(ndc, 1, 1);
    const glm::vec3 o = glm::vec3(a) / a.w, d = glm::normalize(glm::vec3(b) / b.w - o);
    if (d.y >= 0.0f) return false;
    const glm::vec3 oc = o - glm::vec3(0.0f, 0.3f, 0.0f);
    const float bq = glm::dot(oc, d), r = 0.3f * 1.04f;
    if (bq * bq - (glm::dot(oc, oc) - r * r) > 0.0f && bq < 0.0f) return false;
    p = o - (o.y / d.y) * d;
    return true;
}

// Centroid (x, z) of the light the ground lost against the plate, weighted by the loss.
glm::dvec2 lossCentroid(const ArScene& s, const std::vector<unsigned char>& got, double& total) {
    glm::dvec2 c(0.0);
    total = 0.0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            glm::vec3 p;
            if (!groundAt(s, x, y, p) || std::hypot(p.x, p.z) < 0.32f) continue;  // the ball itself
            const std::size_t i = (static_cast<std::size_t>(y) * s.width + x) * 4;
            const double loss = std::max(0, int(s.plateBytes[i + 1]) - int(got[i + 1]));
            c += loss * glm::dvec2(p.x, p.z);
            total += loss;
        }
    return total > 0 ? c / total : c;
}

}  // namespace

TEST_F(RenderTest, ArCompositeWithoutTheObjectIsThePlate) {
    const ArScene s = arScene();
    const envmap::EnvMap probe =
        envmap::sunAndSky({256,
                           {{glm::normalize(glm::vec3(1.0f, 1.0f, 0.3f)), 0.05, glm::vec3(800.0f)}},
                           glm::vec3(0.5f),
                           glm::vec3(0.2f),
                           8});
    const std::vector<unsigned char> got = renderAr(s, probe, 0.0f, false);
    ASSERT_EQ(got.size(), s.plateBytes.size());
    EXPECT_TRUE(got == s.plateBytes) << "every byte of an 8-bit plate passes through";
}

TEST_F(RenderTest, ArShadowFallsAwayFromTheLightAndTurnsWithTheProbe) {
    const ArScene s = arScene();
    const glm::vec3 sun = glm::normalize(glm::vec3(1.0f, 1.0f, 0.0f));
    const envmap::EnvMap probe =
        envmap::sunAndSky({256, {{sun, 0.05, glm::vec3(800.0f)}}, glm::vec3(0.4f), glm::vec3(0.2f), 8});
    for (float rotation : {0.0f, static_cast<float>(PI / 2)}) {
        const std::vector<unsigned char> got = renderAr(s, probe, rotation, true);
        // The sun in world axes: rotateY(probe direction, rotation).
        const glm::vec3 w(std::cos(rotation) * sun.x + std::sin(rotation) * sun.z, sun.y,
                          -std::sin(rotation) * sun.x + std::cos(rotation) * sun.z);
        double total = 0.0;
        const glm::dvec2 c = lossCentroid(s, got, total);
        ASSERT_GT(total, 0.0) << "the ball darkens the ground";
        const glm::dvec2 away = -glm::normalize(glm::dvec2(w.x, w.z)), dir = glm::normalize(c);
        std::printf("rotation %.0f deg: shadow centroid (%.3f, %.3f), away from the sun (%.3f, %.3f)\n",
                    rotation * 180.0 / PI, c.x, c.y, away.x, away.y);
        EXPECT_GT(glm::dot(dir, away), 0.9) << "rotation " << rotation;
        // On the sun's side, two ball sizes from the ball, the plate is within 1%.
        int checked = 0, changed = 0;
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                glm::vec3 p;
                if (!groundAt(s, x, y, p) || std::hypot(p.x, p.z) < 1.5f ||
                    glm::dot(glm::dvec2(p.x, p.z), away) > 0.0)
                    continue;
                const std::size_t i = (static_cast<std::size_t>(y) * s.width + x) * 4;
                ++checked;
                for (int ch = 0; ch < 3; ++ch) {
                    const double plate = srgb8ToLinear(s.plateBytes[i + ch]),
                                 value = srgb8ToLinear(got[i + ch]);
                    changed += std::abs(value - plate) > 0.01 * plate + 1e-3;
                }
            }
        EXPECT_GT(checked, 1000);
        EXPECT_EQ(changed, 0) << "channels more than 1% off, of " << checked
                              << " far ground pixels on the sun's side";
    }
}

TEST_F(RenderTest, ArContactShadowDarkensUnderTheObjectOnly) {
    // Overcast: a uniform sky, no light to extract; only ambient occlusion darkens the ground.
    const ArScene s = arScene();
    const envmap::EnvMap probe(ImageRGB(128, 64, glm::vec3(1.0f)), envmap::Projection::LatLong);
    const std::vector<unsigned char> got = renderAr(s, probe, 0.0f, true);
    double nearLoss = 0.0, farWorst = 0.0;
    int nearCount = 0, farCount = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            glm::vec3 p;
            if (!groundAt(s, x, y, p)) continue;
            const std::size_t i = (static_cast<std::size_t>(y) * s.width + x) * 4;
            const double plate = srgb8ToLinear(s.plateBytes[i + 1]), value = srgb8ToLinear(got[i + 1]);
            if (plate < 0.05) continue;
            const float r = std::hypot(p.x, p.z);
            if (r > 0.3f && r < 0.45f) {
                nearLoss += 1.0 - value / plate;
                ++nearCount;
            } else if (r > 1.5f) {  // two ball sizes from the ball
                // Less one 8-bit step of the output (3% of a dark code by itself).
                const int code = s.plateBytes[i + 1];
                const double step = srgb8ToLinear(static_cast<std::uint8_t>(std::min(code + 1, 255))) -
                                    srgb8ToLinear(static_cast<std::uint8_t>(code));
                farWorst = std::max(farWorst, std::max(0.0, std::abs(value - plate) - step) / plate);
                ++farCount;
            }
        }
    ASSERT_GT(nearCount, 20);
    ASSERT_GT(farCount, 1000);
    std::printf(
        "contact shadow: %.1f%% darker right around the ball; at most %.2f%% off the plate (beyond one 8-bit "
        "step) two ball sizes away\n",
        100.0 * nearLoss / nearCount, 100.0 * farWorst);
    EXPECT_GT(nearLoss / nearCount, 0.2);
    EXPECT_LT(farWorst, 0.01);
}

TEST_F(RenderTest, ArPassesRebuildTheComposite) {
    const ArScene s = arScene();
    const glm::vec3 sun = glm::normalize(glm::vec3(1.0f, 1.0f, 0.0f));
    const envmap::EnvMap probe =
        envmap::sunAndSky({256, {{sun, 0.05, glm::vec3(800.0f)}}, glm::vec3(0.4f), glm::vec3(0.2f), 8});
    Renderer r;
    r.resize(s.width, s.height, 4);
    r.setEnvironment(probe, EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
    r.setPlate(s.plate);
    r.setMesh(io::uvSphere(0.3f, 48, 96), glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.3f, 0.0f)));
    GroundPlane g;
    g.size = 6.0f;
    g.catcher = true;
    r.setGround(g);
    r.setShProjection(ShMethod::Exact, 1);
    r.render(s.camera);
    const ImageRGBA composite = r.readHdr();
    const ArPasses passes = r.renderPasses(s.camera);
    const ImageRGBA again = r.readHdr();
    double sum = 0.0, worst = 0.0;
    int ball = 0, shadowed = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            const glm::vec4 o = passes.object.at(x, y), sh = passes.shadow.at(x, y), plate = s.plate.at(x, y);
            // Over: the plate times the shadow ratio under the object's premultiplied colour.
            const glm::vec3 rebuilt = glm::vec3(plate) * glm::vec3(sh) * (1.0f - o.a) + glm::vec3(o);
            const double e = glm::length(rebuilt - glm::vec3(composite.at(x, y)));
            sum += e;
            worst = std::max(worst, e);
            ball += o.a > 0.99f;
            shadowed += sh.g < 0.8f;
            EXPECT_EQ(again.at(x, y), composite.at(x, y)) << "the composite again after the passes";
            if (HasFailure()) return;
        }
    std::printf(
        "passes: object covers %d pixels, shadow under 0.8 on %d; rebuilt composite off by %.2e on average, "
        "%.3f at worst\n",
        ball, shadowed, sum / (s.width * s.height), worst);
    EXPECT_GT(ball, 1000);
    EXPECT_GT(shadowed, 200);
    EXPECT_LT(sum / (s.width * s.height), 2e-3);
    // Depth at the ball's centre pixel: the view-axis distance of the sphere's near side.
    const glm::vec4 clip = s.camera.projection(1.0f) * s.camera.view() * glm::vec4(0.0f, 0.3f, 0.0f, 1.0f);
    const int cx = static_cast<int>((clip.x / clip.w * 0.5f + 0.5f) * s.width),
              cy = static_cast<int>((0.5f - clip.y / clip.w * 0.5f) * s.height);
    const glm::mat4 inv = glm::inverse(s.camera.projection(1.0f) * s.camera.view());
    const glm::vec2 ndc(2.0f * (static_cast<float>(cx) + 0.5f) / static_cast<float>(s.width) - 1.0f,
                        1.0f - 2.0f * (static_cast<float>(cy) + 0.5f) / static_cast<float>(s.height));
    const glm::vec4 a = inv * glm::vec4(ndc, -1, 1), b = inv * glm::vec4(ndc, 1, 1);
    const glm::vec3 o = glm::vec3(a) / a.w, d = glm::normalize(glm::vec3(b) / b.w - o),
                    oc = o - glm::vec3(0.0f, 0.3f, 0.0f);
    const float bq = glm::dot(oc, d), t = -bq - std::sqrt(bq * bq - (glm::dot(oc, oc) - 0.09f));
    const glm::vec3 hit = o + t * d;
    const float want = -(s.camera.view() * glm::vec4(hit, 1.0f)).z;
    EXPECT_NEAR(passes.depth.at(cx, cy), want, 0.01f * want);
    EXPECT_GT(passes.depth.at(2, 2), 1e9f) << "nothing in the corner";
}

// A proxy of the real surroundings instead of the plane: the same plane as a proxy gives the same
// composite, and a wall added behind the ball catches the shadow of a low sun beside it.
TEST_F(RenderTest, ArProxyMeshCatchesShadows) {
    const ArScene s = arScene();
    const envmap::EnvMap probe =
        envmap::sunAndSky({256,
                           {{glm::normalize(glm::vec3(1.0f, 0.3f, 1.0f)), 0.05, glm::vec3(800.0f)}},
                           glm::vec3(0.5f),
                           glm::vec3(0.2f),
                           8});
    const std::vector<unsigned char> plane = renderAr(s, probe, 0.0f, true),
                                     asProxy =
                                         renderAr(s, probe, 0.0f, true, io::planeGrid(6.0f, kGroundGrid));
    ASSERT_EQ(plane.size(), asProxy.size());
    int differing = 0;
    for (std::size_t i = 0; i < plane.size(); ++i) differing += plane[i] != asProxy[i];
    EXPECT_EQ(differing, 0);
    // The floor and a wall at z = -0.6 facing the camera (+z), each a fine grid.
    io::Mesh room = io::planeGrid(6.0f, kGroundGrid);
    const io::Mesh wall = io::planeGrid(3.0f, 97);
    const std::uint32_t base = static_cast<std::uint32_t>(room.positions.size());
    for (std::size_t i = 0; i < wall.positions.size(); ++i) {
        const glm::vec3 p = wall.positions[i];  // (x, 0, z) -> (x, 1.5 - z, -0.6): upright, facing +z
        room.positions.push_back({p.x, 1.5f - p.z, -0.6f});
        room.normals.push_back({0.0f, 0.0f, 1.0f});
        room.uvs.push_back(wall.uvs[i]);
    }
    for (std::size_t k = 0; k < wall.indices.size(); k += 3)  // the winding turns with the wall
        room.indices.insert(room.indices.end(),
                            {base + wall.indices[k], base + wall.indices[k + 2], base + wall.indices[k + 1]});
    room.primitives = {{0u, static_cast<std::uint32_t>(room.indices.size()), 0}};
    const std::vector<unsigned char> got = renderAr(s, probe, 0.0f, true, room);
    fs::create_directories(fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "render");
    io::writePngRgba8(fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "render" / "ar-proxy-wall.png", s.width, s.height,
                      got);
    // The ball's centre (0, 0.3, 0) seen from the sun falls on the wall at (-0.6, 0.12, -0.6).
    const auto pixelOfPoint = [&](const glm::vec3& p) {
        const glm::vec4 c = s.camera.projection(1.0f) * s.camera.view() * glm::vec4(p, 1.0f);
        const glm::vec2 ndc = glm::vec2(c) / c.w;
        return glm::ivec2(static_cast<int>((ndc.x * 0.5f + 0.5f) * s.width),
                          static_cast<int>((0.5f - ndc.y * 0.5f) * s.height));
    };
    const auto greenAt = [&](const std::vector<unsigned char>& img, glm::ivec2 q) {
        return int(img[(static_cast<std::size_t>(q.y) * s.width + q.x) * 4 + 1]);
    };
    const glm::ivec2 shadow = pixelOfPoint({-0.6f, 0.18f, -0.6f}), lit = pixelOfPoint({0.9f, 0.9f, -0.6f});
    std::printf("wall: in the shadow %d (plate %d), lit %d (plate %d)\n", greenAt(got, shadow),
                greenAt(s.plateBytes, shadow), greenAt(got, lit), greenAt(s.plateBytes, lit));
    EXPECT_LT(greenAt(got, shadow), 0.8 * greenAt(s.plateBytes, shadow));
    EXPECT_NEAR(greenAt(got, lit), greenAt(s.plateBytes, lit), 2);
}

// The automatic intensity match recovers the exposure a plate was taken at: the plate is the probe itself
// drawn by the GPU's background pass through a calibrated camera, scaled by k and stored as 8-bit sRGB
// (clipped highlights included); the match (CPU, EnvMap::sample) must find k.
TEST_F(RenderTest, PlateMatchRecoversThePlatesExposure) {
    const envmap::EnvMap probe = park();
    const float rotation = 0.9f;
    Camera cam;
    cam.position = {0.0f, 1.2f, 0.0f};
    cam.target = {1.0f, 1.0f, 0.4f};
    cam.intrinsics = Intrinsics{300.0, 300.0, 159.5, 89.5, 320, 180};
    for (const float k : {0.37f, 2.5f}) {
        SCOPED_TRACE(k);
        Renderer r;
        r.resize(320, 180, 1);
        r.setEnvironment(probe, EnvironmentSettings{rotation, k, 16, 2, 8, {}});
        r.setShProjection(ShMethod::Exact, 1);
        r.render(cam);
        const std::vector<unsigned char> bytes = r.readDisplay(0.0f);
        ImageRGBA plate(320, 180);
        for (std::size_t i = 0; i < plate.size(); ++i)
            plate.data()[i] = glm::vec4(srgb8ToLinear(bytes[4 * i]), srgb8ToLinear(bytes[4 * i + 1]),
                                        srgb8ToLinear(bytes[4 * i + 2]), 1.0f);
        const PlateMatch m = matchPlate(plate, cam, probe, rotation);
        EXPECT_GT(m.samples, 320 * 180 / 2);
        EXPECT_NEAR(m.factor / k, 1.0f, 0.005f);
        EXPECT_LT(m.spread, 0.05f) << "stops";
        // The wrong rotation pairs pixels with other directions: the ratios scatter.
        EXPECT_GT(matchPlate(plate, cam, probe, rotation + 1.5f).spread, 0.5f);
    }
}
