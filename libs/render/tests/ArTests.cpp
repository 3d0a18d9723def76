// AR compositing: the plate, the shadow catcher, the compositor's passes, the proxy, the plate match.
#include "RenderTestUtil.h"
#include "arlight/ao/RayTraced.h"
#include "arlight/envmap/Projection.h"

using namespace arlight;
using namespace arlight::render;
using namespace arlight::render::testing;
namespace fs = std::filesystem;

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
                                    std::optional<io::Mesh> proxy = std::nullopt, int interreflection = 2) {
    Renderer r;
    r.resize(s.width, s.height, 4);
    AoOptions ao;
    ao.interreflection = interreflection;
    r.setAmbientOcclusion(ao);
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
    // Overcast: a uniform sky, no light to extract; only ambient occlusion darkens the ground. Without the
    // interreflection, the ground loses what the ball hides of the sky. With it, the ball gives back what
    // it reflects: in this world the ground below the horizon is as bright as the sky, so the ball's lower
    // half is lit nearly as the ground is, and (albedo 0.7) the loss is about (1 - 0.7) of the occlusion's.
    const ArScene s = arScene();
    const envmap::EnvMap probe(ImageRGB(128, 64, glm::vec3(1.0f)), envmap::Projection::LatLong);
    double loss[2] = {0.0, 0.0};
    for (int bounce : {0, 2}) {
        const std::vector<unsigned char> got = renderAr(s, probe, 0.0f, true, std::nullopt, bounce);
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
        loss[bounce / 2] = nearLoss / nearCount;
        std::printf(
            "contact shadow (interreflection %d): %.1f%% darker right around the ball; at most %.2f%% off "
            "the "
            "plate (beyond one 8-bit step) two ball sizes away\n",
            bounce, 100.0 * loss[bounce / 2], 100.0 * farWorst);
        EXPECT_LT(farWorst, 0.01);
    }
    EXPECT_GT(loss[0], 0.2);
    EXPECT_GT(loss[1], 0.5 * (1.0 - 0.7) * loss[0]);
    EXPECT_LT(loss[1], 1.5 * (1.0 - 0.7) * loss[0]);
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
    // (A still scene: from the second frame on, the catcher reads the shadows baked over the ground.)
    r.render(s.camera);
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

namespace {

// The difference of two frames' colours over the pixels the ground covers beyond the ball, in units of the
// plate (blockedError).
BlockedError groundDifference(const ArScene& s, const ImageRGBA& a, const ImageRGBA& b) {
    return blockedError(s.width, s.height, [&](int x, int y) -> std::optional<double> {
        glm::vec3 p;
        if (!groundAt(s, x, y, p) || std::hypot(p.x, p.z) < 0.32f) return std::nullopt;
        const double plate = luminance(glm::vec3(s.plate.at(x, y)));
        if (plate < 0.02) return std::nullopt;
        return std::abs(luminance(glm::vec3(a.at(x, y) - b.at(x, y)))) / plate;
    });
}

}  // namespace

// A still scene's catcher reads each light's visibility baked over the ground (ShadowMaps::bakeGround) from
// the second frame on, also from a camera that moves; a moving object goes back to the per-pixel lookups.
// The baked shadow is the per-pixel one, resampled.
TEST_F(RenderTest, ArStillFramesReadTheShadowsBakedOverTheGround) {
    ArScene s = arScene();
    const glm::vec3 sun = glm::normalize(glm::vec3(1.0f, 1.4f, 0.4f));
    const envmap::EnvMap probe =
        envmap::sunAndSky({256,
                           {{sun, 0.05, glm::vec3(800.0f)},
                            {glm::normalize(glm::vec3(-1.0f, 2.0f, 1.0f)), 0.1, glm::vec3(200.0f)}},
                           glm::vec3(0.4f),
                           glm::vec3(0.2f),
                           8});
    const io::Mesh ball = io::uvSphere(0.3f, 48, 96);
    const auto setUp = [&](Renderer& r) {
        r.resize(s.width, s.height, 4);
        r.setEnvironment(probe, EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
        r.setPlate(s.plate);
        r.setMesh(ball, glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.3f, 0.0f)));
        GroundPlane g;
        g.size = 6.0f;
        g.catcher = true;
        r.setGround(g);
        r.setShProjection(ShMethod::Exact, 1);
    };
    Renderer r;
    setUp(r);
    const RendererInspection inspect(r);
    ASSERT_GE(inspect.shadowedLightCount(), 2);
    r.render(s.camera);
    EXPECT_EQ(inspect.bakedGroundTexels(), glm::ivec2(0)) << "the frame that draws the maps looks them up";
    const ImageRGBA perPixel = r.readHdr();
    r.render(s.camera);
    const glm::ivec2 texels = inspect.bakedGroundTexels();
    EXPECT_GT(texels.x, 256);
    EXPECT_GT(texels.y, 256);
    const ImageRGBA baked = r.readHdr();
    const BlockedError still = groundDifference(s, perPixel, baked);
    double loss = 0.0;
    (void)lossCentroid(s, r.readDisplay(0.0f), loss);
    EXPECT_GT(loss, 1000.0) << "the ball shadows the ground";
    std::printf(
        "baked ground visibility %dx%d: %.3f%% off the per-pixel frame on average, %.2f%% at worst (%d "
        "ground pixels)\n",
        texels.x, texels.y, 100.0 * still.mean, 100.0 * still.worstBlock, still.count);
    EXPECT_GT(still.count, 20000);
    EXPECT_LT(still.mean, 0.001);
    EXPECT_LT(still.worstBlock, 0.03);
    // A moving camera keeps the bake: against a renderer that has only drawn this view, per pixel.
    s.camera.position = {0.8f, 1.2f, 2.4f};
    r.render(s.camera);
    EXPECT_EQ(inspect.bakedGroundTexels(), texels);
    Renderer fresh;
    setUp(fresh);
    fresh.render(s.camera);
    const BlockedError moved = groundDifference(s, fresh.readHdr(), r.readHdr());
    std::printf("moved camera: %.3f%% off on average, %.2f%% at worst\n", 100.0 * moved.mean,
                100.0 * moved.worstBlock);
    EXPECT_LT(moved.mean, 0.001);
    EXPECT_LT(moved.worstBlock, 0.03);
    // A moving object draws the maps again and looks them up per pixel.
    r.updateMeshVertices(ball.positions, ball.normals);
    r.render(s.camera);
    EXPECT_EQ(inspect.bakedGroundTexels(), glm::ivec2(0));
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

namespace {

// The ground's accessibility at the grid vertex nearest (x, z), a ball of radius 0.3 standing at the
// origin on a catcher of side 6, under `probe` (kept whole: no lights), rotated by `rotation`.
float groundAoNear(const envmap::EnvMap& probe, float rotation, bool weighted, float x, float z) {
    Renderer r;
    r.resize(32, 32, 1);
    EnvironmentSettings settings{rotation, 1.0f, 16, 2, 8, {}};
    settings.lights.maxLights = 0;
    r.setEnvironment(probe, settings);
    r.setMesh(io::uvSphere(0.3f, 48, 96), glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.3f, 0.0f)));
    GroundPlane g;
    g.size = 6.0f;
    g.catcher = true;
    g.environmentShadow = weighted;
    r.setGround(g);
    r.computeAo();
    const std::vector<float> ao = RendererInspection(r).readGroundAo();
    const io::Mesh grid = io::planeGrid(6.0f, kGroundGrid);
    std::size_t best = 0;
    for (std::size_t i = 0; i < grid.positions.size(); ++i)
        if (glm::length(glm::vec2(grid.positions[i].x - x, grid.positions[i].z - z)) <
            glm::length(glm::vec2(grid.positions[best].x - x, grid.positions[best].z - z)))
            best = i;
    return ao[best];
}

// The same from first principles, by the map itself: 1 - (the light of the blocked directions) / (all the
// light), both cosine-weighted, the visibility ray traced against the ball (independent of the SH).
float groundAoByTheMap(const envmap::EnvMap& probe, glm::vec3 p) {
    const io::Mesh ball = io::uvSphere(0.3f, 48, 96);
    std::vector<glm::vec3> positions;
    for (const glm::vec3& q : ball.positions) positions.push_back(q + glm::vec3(0.0f, 0.3f, 0.0f));
    const ao::Surfels surfels(positions, ball.indices);
    // Every texel of the probe its own region: the light of the blocked rays, texel by texel.
    const int w = probe.width(), h = probe.height();
    ao::RayTraceSettings st;
    st.rays = 1 << 16;
    st.bins = w * h;
    st.binOf = [&](const glm::vec3& d) {
        const glm::vec2 uv = envmap::directionToUv(envmap::Projection::LatLong, d);
        return std::min(h - 1, static_cast<int>(uv.y * h)) * w + std::min(w - 1, static_cast<int>(uv.x * w));
    };
    const glm::vec3 up(0.0f, 1.0f, 0.0f);
    const ao::RayTraceResult rt =
        ao::rayTracedAccessibilityAt(surfels, std::span(&p, 1), std::span(&up, 1), st);
    double seen = 0.0, hidden = 0.0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double l = luminance(probe.image().at(x, y));
            seen += rt.binned[static_cast<std::size_t>(y * w + x)] * l;
            hidden += rt.binnedBlocked[static_cast<std::size_t>(y * w + x)] * l;
        }
    return static_cast<float>(1.0 - hidden / seen);
}

}  // namespace

TEST_F(RenderTest, ArShadowOfTheWholeSkyLeansAwayFromItsBrightSide) {
    // A sky bright towards +X (a wide disc, not a light: the probe is kept whole), dim elsewhere.
    const envmap::EnvMap probe =
        envmap::sunAndSky({128,
                           {{glm::normalize(glm::vec3(1.0f, 0.7f, 0.0f)), 0.8, glm::vec3(6.0f)}},
                           glm::vec3(0.3f),
                           glm::vec3(0.2f),
                           4});
    const float d = 0.45f;
    // Uniform: the same on both sides of the ball. Weighed by the sky: darker where the ball hides the
    // bright side (at -X), lighter on the bright side (at +X), as the map itself says.
    const float uniformWest = groundAoNear(probe, 0.0f, false, -d, 0.0f);
    const float uniformEast = groundAoNear(probe, 0.0f, false, d, 0.0f);
    const float west = groundAoNear(probe, 0.0f, true, -d, 0.0f),
                east = groundAoNear(probe, 0.0f, true, d, 0.0f);
    const float step = 6.0f / (kGroundGrid - 1);
    const float gx = std::round(d / step) * step;  // the vertex groundAoNear reads
    const float truthWest = groundAoByTheMap(probe, glm::vec3(-gx, 0.0f, 0.0f));
    const float truthEast = groundAoByTheMap(probe, glm::vec3(gx, 0.0f, 0.0f));
    std::printf(
        "ground accessibility beside the ball, west / east: uniform %.3f / %.3f, weighed by the sky "
        "%.3f / %.3f, by the map itself %.3f / %.3f\n",
        uniformWest, uniformEast, west, east, truthWest, truthEast);
    EXPECT_NEAR(uniformWest, uniformEast, 0.02f);
    EXPECT_LT(west, uniformWest - 0.05f) << "the ball hides the bright side from the west";
    EXPECT_GT(east, uniformEast + 0.02f);
    EXPECT_NEAR(west, truthWest, 0.04f);
    EXPECT_NEAR(east, truthEast, 0.04f);
    // The probe turned half a turn: the bright side is at -X, the shadow leans the other way (the east
    // now as the west was; the regions fall differently on the bright disc, hence the truth's margin).
    EXPECT_NEAR(groundAoNear(probe, static_cast<float>(PI), true, d, 0.0f), truthWest, 0.04f);
}

namespace {

// The irradiance coefficients the renderer shades with, and its lights, for a ball on `ground` (none:
// no ground) under `probe` with its lights.
struct GroundLit {
    sh::ShCoeffs irradiance{};
    std::vector<sh::Light> lights;
};
GroundLit litOver(const envmap::EnvMap& probe, std::optional<GroundPlane> ground) {
    Renderer r;
    r.resize(32, 32, 1);
    r.setEnvironment(probe, EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
    r.setMesh(io::uvSphere(0.3f, 24, 48), glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.3f, 0.0f)));
    r.setGround(ground);
    r.projectSh();
    GroundLit out;
    sh::ShCoeffs radiance;
    RendererInspection(r).readShCoefficients(radiance, out.irradiance);
    out.lights = r.lights();
    return out;
}

}  // namespace

TEST_F(RenderTest, AnObjectOnTheGroundSeesTheGroundBelowItsHorizon) {
    // A sky of 1 above, a ground of 0.2 below, and a lamp below the horizon (the probe was taken higher
    // than the object stands: a lamp on a table, say).
    const glm::vec3 lamp = glm::normalize(glm::vec3(1.0f, -0.25f, 0.0f));
    const envmap::EnvMap probe =
        envmap::sunAndSky({256, {{lamp, 0.08, glm::vec3(400.0f)}}, glm::vec3(1.0f), glm::vec3(0.2f), 8});
    // The probe's own irradiance on a downward normal, by its texels.
    double below = 0.0, above = 0.0;
    for (int y = 0; y < probe.height(); ++y)
        for (int x = 0; x < probe.width(); ++x) {
            glm::vec3 d;
            if (!probe.texelDirection(x, y, d)) continue;
            const double l = luminance(probe.image().at(x, y)) * probe.texelSolidAngle(x, y);
            (d.y < 0.0f ? below : above) += l * std::abs(d.y);
        }
    EXPECT_NEAR(above, PI, 0.01 * PI);
    const GroundLit bare = litOver(probe, std::nullopt);
    ASSERT_FALSE(bare.lights.empty());
    EXPECT_LT(bare.lights[0].direction.y, 0.0f) << "the lamp is a light below the horizon";
    // On a catcher: the ground the object sees is uniform at the probe's own downward irradiance / pi
    // (the albedo the catcher estimates: below / above), and the lamp is no longer a light.
    GroundPlane catcher;
    catcher.catcher = true;
    const GroundLit onCatcher = litOver(probe, catcher);
    for (const sh::Light& l : onCatcher.lights) EXPECT_GE(l.direction.y, 0.0f);
    // A sky of 1 over a uniform ground of L: the irradiance is pi/2 (1 + n.y) + pi/2 (1 - n.y) L, exact in
    // the nine coefficients (the step's bands 3 and up meet zero cosine factors but for 4, 6: small).
    const double groundL = below / PI;
    for (const glm::vec3& n : {glm::vec3(0.0f, -1.0f, 0.0f), glm::vec3(1.0f, 0.0f, 0.0f), lamp,
                               glm::normalize(glm::vec3(0.3f, -0.8f, -0.5f))}) {
        const double want = PI / 2.0 * (1.0 + n.y) + PI / 2.0 * (1.0 - n.y) * groundL;
        EXPECT_NEAR(luminance(sh::evaluate(onCatcher.irradiance, n)), want, 0.02 * want) << n.x << " " << n.y;
    }
    // Without the ground's light onto the object: the probe as it is, the lamp lighting from below.
    catcher.lightsObject = false;
    EXPECT_FALSE(litOver(probe, catcher).lights.empty());
    // A drawn ground of albedo 0.5 lit by the sky (above = pi): a radiance of 0.5.
    GroundPlane drawn;
    drawn.material.baseColor = glm::vec3(0.5f);
    const GroundLit onDrawn = litOver(probe, drawn);
    EXPECT_NEAR(luminance(sh::evaluate(onDrawn.irradiance, glm::vec3(0.0f, -1.0f, 0.0f))), 0.5 * PI,
                0.02 * PI);
}
