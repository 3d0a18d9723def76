// arlight's AR shadow against Cycles: the same probe, model, camera and a shadow-catching ground, path traced
// by scripts/blender/shadow-reference.py (its shadow catcher pass and the object's coverage, in
// tests/data/cycles/NAME/reference.exr; the object's own radiance in object.exr). The measures
// (docs/ar.md#contact-shadows-against-a-path-tracer), over the pixels neither render covers with the object,
// on the ratios' luminance:
//   taken     the light the shadow takes from the plate, sum of (1 - ratio), where Cycles' shadow takes more
//             than 3% (its 5 x 5 box mean under 0.97): arlight's over Cycles'
//   spill     the light arlight takes outside Cycles' shadow, over what Cycles' shadow takes
//   offset    the distance between the two shadows' centroids (weights 0.97 - box mean), pixels
//   darkest   the lowest ratio (5 x 5 box mean, so that Cycles' noise does not pick it), each
//   error     the mean |difference| of the box means where either shadow takes more than 3%
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "RenderTestUtil.h"
#include "arlight/ao/RayTraced.h"
#include "arlight/ao/Surfels.h"
#include "arlight/core/Color.h"
#include "arlight/io/ImageIO.h"
#include "arlight/render/Scene.h"
#include "arlight/render/SceneFile.h"
#include "arlight/sh/Lights.h"

namespace fs = std::filesystem;
using namespace arlight;
using namespace arlight::render;
using arlight::render::testing::compareShading;
using arlight::render::testing::expectShadingNoWorse;
using arlight::render::testing::groundPointAt;
using arlight::render::testing::renderSceneLayers;
using arlight::render::testing::RenderTest;
using arlight::render::testing::ShadingFigures;
using arlight::render::testing::writeSideBySide;

namespace {

struct ShadowFigures {
    double taken = 0.0, spill = 0.0, offset = 0.0, darkest = 1.0, darkestTruth = 1.0, error = 0.0;
};

// The 5 x 5 box mean of a ratio image.
Image<float> boxMean(const Image<float>& r) {
    Image<float> out(r.width(), r.height(), 1.0f);
    for (int y = 2; y < r.height() - 2; ++y)
        for (int x = 2; x < r.width() - 2; ++x) {
            float s = 0.0f;
            for (int j = -2; j <= 2; ++j)
                for (int i = -2; i <= 2; ++i) s += r.at(x + i, y + j);
            out.at(x, y) = s / 25.0f;
        }
    return out;
}

ShadowFigures compare(const ImageRGBA& truth, const ArPasses& got) {
    const int w = truth.width(), h = truth.height();
    Image<float> rc(w, h, 1.0f), ra(w, h, 1.0f);
    Image<unsigned char> ground(w, h, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (truth.at(x, y).a > 0.01f || got.object.at(x, y).a > 0.01f) continue;
            ground.at(x, y) = 1;
            rc.at(x, y) = luminance(glm::vec3(truth.at(x, y)));
            ra.at(x, y) = luminance(glm::vec3(got.shadow.at(x, y)));
        }
    const Image<float> bc = boxMean(rc), ba = boxMean(ra);
    ShadowFigures f;
    double inTruth = 0.0, within = 0.0, spill = 0.0, err = 0.0;
    glm::dvec2 cc(0.0), ca(0.0);
    double wc = 0.0, wa = 0.0;
    int n = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (!ground.at(x, y)) continue;
            const double c = bc.at(x, y), a = ba.at(x, y);
            f.darkest = std::min(f.darkest, a);
            f.darkestTruth = std::min(f.darkestTruth, c);
            // The shadows: where each takes more than 3% (Cycles' noise is well under that after the box).
            const double wt = std::max(0.0, 0.97 - c), wg = std::max(0.0, 0.97 - a);
            cc += wt * glm::dvec2(x, y), wc += wt, ca += wg * glm::dvec2(x, y), wa += wg;
            if (c < 0.97) {
                inTruth += 1.0 - rc.at(x, y), within += 1.0 - ra.at(x, y);
            } else {
                spill += std::max(0.0, 1.0 - a);
            }
            if (c < 0.97 || a < 0.97) err += std::abs(c - a), ++n;
        }
    f.taken = inTruth > 0.0 ? within / inTruth : 0.0;
    f.spill = inTruth > 0.0 ? spill / inTruth : 0.0;
    f.offset = wc > 0.0 && wa > 0.0 ? glm::length(ca / wa - cc / wc) : 1e9;
    f.error = n ? err / n : 0.0;
    return f;
}

// Today's figures (llvmpipe; docs/ar.md): the test fails when a change takes a scene further from Cycles
// than this by more than a margin. Tighten them as the shadows improve (issue: light transport held
// against a path tracer).
struct Recorded {
    const char* scene;
    ShadowFigures f;
};
// Since 2026-12-17 the references are rendered through the camera arlight uses: the reference script had
// aimed Blender's camera with its up axis along its view axis (to_track_quat("-Z", "Z")), which rolled every
// view that was not straight along -Z, so that the shadows were compared turned (the figures then were
// 1.63x / 5.46x / 18.8 px / 0.570 / 0.0800, 0.64x / 3.63x / 13.1 px / 0.599 / 0.1002, 0.33x / 0.89x /
// 26.5 px / 0.030 / 0.6116 and 0.41x / 2.90x / 36.5 px / 0.472 / 0.0903). Through the right camera, before
// the object's light onto the ground: 1.84x / 4.01x / 17.8 px / 0.584 / 0.0810, 1.45x / 3.74x / 15.5 px /
// 0.382 / 0.1044, 1.10x / 0.11x / 0.9 px / 0.031 / 0.0692 and 1.53x / 1.54x / 14.6 px / 0.519 / 0.0547.
// With the ground's occlusion weighed by the sky (ground.environmentShadow) and the object's light onto the
// ground (GroundReceiver::computeBounce, with the interreflection), against references whose catcher had
// Cycles' default albedo of 0.8 and the object a Principled BSDF: 0.87x / 0.56x / 3.9 px / 0.794 / 0.784 /
// 0.0142, 1.30x / 1.08x / 6.8 px / 0.418 / 0.501 / 0.0608, 1.05x / 0.05x / 0.5 px / 0.058 / 0.071 / 0.0366
// and 1.26x / 0.67x / 3.8 px / 0.626 / 0.697 / 0.0266. Since 2026-12-17 (evening) the references' catcher has
// the real ground's albedo as the probe shows it, and the object is Lambertian, as arlight assumes: a bright
// catcher had lit the object's lower side, which lit the ground under it back. With the ground below the
// object's horizon in its light (ground.lightsObject): 0.79x / 0.61x / 5.4 px / 0.812 / 0.782 / 0.0178 for
// the apartment. Since 2026-12-18 the ground ray traces its wide lights along their shape
// (GroundReceiver::tracesLight: the apartment's window; 0.92x / 0.68x / 6.1 px / 0.811 / 0.782 / 0.0079),
// and gathers the object's light along its own rays' hits (GroundReceiver::computeBounce; before, the
// surfels' gather: the other three were 0.96x / 0.28x / 0.8 px / 0.419 / 0.426 / 0.0085, 1.00x / 0.04x /
// 0.0 px / 0.052 / 0.052 / 0.0063 and 0.99x / 0.38x / 1.9 px / 0.626 / 0.610 / 0.0088). Since the object's
// occlusion and bounce are ray traced (AoOptions::rays), so is the radiosity it sends the ground
// (before: 0.91x / 0.49x / 4.1 px / 0.812 / 0.782 / 0.0071, 0.98x / 0.28x / 0.9 px / 0.417 / 0.426 /
// 0.0075, 1.00x / 0.02x / 0.1 px / 0.052 / 0.052 / 0.0068 and 0.99x / 0.31x / 1.7 px / 0.623 / 0.610 /
// 0.0084). With the residual's band 4 in the irradiance (sh/Band4.h; before: 0.93x / 0.49x / 3.1 px / 0.808
// / 0.782 / 0.0059, 0.98x / 0.29x / 0.7 px / 0.414 / 0.426 / 0.0072, 1.00x / 0.02x / 0.0 px / 0.052 / 0.052 /
// 0.0069 and 1.00x / 0.31x / 1.7 px / 0.623 / 0.610 / 0.0084). With one more round of the light between
// the object and the ground (the object's radiosity with the ground's light onto it, gathered again;
// before: 0.93x / 0.48x / 3.3 px / 0.809 / 0.782 / 0.0061, 0.99x / 0.29x / 0.8 px / 0.415 / 0.426 / 0.0070,
// 1.00x / 0.02x / 0.1 px / 0.050 / 0.052 / 0.0067 and 1.00x / 0.31x / 1.6 px / 0.623 / 0.610 / 0.0083):
const Recorded kRecorded[] = {
    {"apartment-suzanne", {0.99, 0.50, 1.9, 0.792, 0.782, 0.0039}},
    {"city-bunny", {1.00, 0.30, 1.0, 0.411, 0.426, 0.0070}},
    {"studio-suzanne", {1.00, 0.02, 0.0, 0.050, 0.052, 0.0063}},
    {"sunset-bunny", {1.01, 0.31, 1.4, 0.617, 0.610, 0.0083}},
};

void expectNoWorse(const std::string& name, const ShadowFigures& f) {
    for (const Recorded& r : kRecorded) {
        if (name != r.scene) continue;
        EXPECT_LE(std::abs(f.taken - 1.0), std::abs(r.f.taken - 1.0) + 0.1) << name << ": the light taken";
        EXPECT_LE(f.spill, 1.1 * r.f.spill + 0.1) << name << ": the light taken outside the true shadow";
        EXPECT_LE(f.offset, r.f.offset + 3.0) << name << ": the shadow's position";
        EXPECT_LE(std::abs(f.darkest - f.darkestTruth), std::abs(r.f.darkest - r.f.darkestTruth) + 0.03)
            << name << ": the darkest value";
        EXPECT_LE(f.error, 1.1 * r.f.error) << name << ": the mean error";
        return;
    }
    ADD_FAILURE() << name << ": no recorded figures for this scene";
}

}  // namespace

TEST_F(RenderTest, ArShadowAgainstCycles) {
    const fs::path root = fs::path(ARLIGHT_RENDER_TEST_DATA) / "cycles";
    int scenes = 0;
    std::printf("%-20s %8s %8s %8s %9s %9s %8s\n", "scene", "taken", "spill", "offset", "darkest", "(Cycles)",
                "error");
    for (const auto& entry : fs::directory_iterator(root)) {
        if (!fs::exists(entry.path() / "reference.exr")) continue;
        const SceneDesc desc = readSceneFile(entry.path() / "scene.json");
        const Scene scene = loadScene(desc);
        Renderer r;
        const ArPasses got = renderSceneLayers(r, scene);
        const ImageRGBA truth = io::readImage(entry.path() / "reference.exr");
        ASSERT_EQ(truth.width(), got.shadow.width());
        const ShadowFigures f = compare(truth, got);
        // Both ratios side by side (Cycles left, arlight right) for a look.
        writeSideBySide("cycles/" + entry.path().filename().string() + ".png", truth, got.shadow);
        std::printf("%-20s %7.2fx %7.2fx %6.1fpx %9.3f %9.3f %8.4f\n", entry.path().filename().c_str(),
                    f.taken, f.spill, f.offset, f.darkest, f.darkestTruth, f.error);
        expectNoWorse(entry.path().filename().string(), f);
        ++scenes;
    }
    EXPECT_EQ(scenes, 4);
}

namespace {

// The object's own pixels in the same scenes (object.exr: Cycles lights it by the probe and by the catcher
// under it, whose albedo is the real ground's as the probe shows it, shadowed by the object), with the
// ground's light onto the object (ground.lightsObject) off and on: today's figures (llvmpipe;
// docs/ar.md#the-grounds-light-onto-the-object). Before 2026-12-18, with the object's light onto the ground
// from the surfels' gather, the apartment's was 0.982x / 2.07% on. Before the object's occlusion and bounce
// were ray traced (AoOptions::rays): off / on 1.149x 14.60% / 0.983x 2.00%, 0.975x 3.39% / 0.987x
// 2.62%, 1.071x 15.18% / 0.975x 5.80% and 0.990x 2.64% / 0.983x 2.67%. Ray traced, before the residual's
// band 4 (sh/Band4.h): 1.152x 14.67% / 0.984x 2.19%, 0.989x 1.86% / 1.001x 1.36%, 1.076x 16.76% / 0.978x
// 5.32% and 1.007x 1.18% / 1.000x 1.03%.
struct RecordedObject {
    const char* scene;
    ShadingFigures off, on;
};
const RecordedObject kRecordedObject[] = {
    {"apartment-suzanne", {1.151, 0.1458, 0}, {0.985, 0.0211, 0}},
    {"city-bunny", {0.989, 0.0178, 0}, {1.001, 0.0133, 0}},
    {"studio-suzanne", {1.077, 0.1716, 0}, {0.979, 0.0521, 0}},
    {"sunset-bunny", {1.006, 0.0111, 0}, {0.999, 0.0094, 0}},
};

}  // namespace

TEST_F(RenderTest, ArObjectAgainstCycles) {
    const fs::path root = fs::path(ARLIGHT_RENDER_TEST_DATA) / "cycles";
    int scenes = 0;
    double gain = 0.0;
    std::printf("%-20s %22s %22s %20s\n", "scene", "ground light off", "on", "ground albedo");
    for (const auto& entry : fs::directory_iterator(root)) {
        if (!fs::exists(entry.path() / "object.exr")) continue;
        const std::string name = entry.path().filename().string();
        const ImageRGBA truth = io::readImage(entry.path() / "object.exr");
        Scene scene = loadScene(readSceneFile(entry.path() / "scene.json"));
        ASSERT_TRUE(scene.ground.has_value()) << name;
        ShadingFigures f[2];
        glm::vec3 albedo(0.0f);
        for (int on = 0; on <= 1; ++on) {
            scene.ground->lightsObject = on != 0;
            Renderer r;
            const ArPasses got = renderSceneLayers(r, scene);
            ASSERT_EQ(truth.width(), got.object.width());
            f[on] = compareShading(truth, got.object);
            if (on) {
                albedo = RendererInspection(r).groundAlbedo();
                writeSideBySide("cycles/" + name + "-object.exr", truth, got.object);
            }
        }
        std::printf("%-20s %13.3fx %6.2f%% %13.3fx %6.2f%%   %.3f %.3f %.3f\n", name.c_str(), f[0].brightness,
                    100.0 * f[0].error, f[1].brightness, 100.0 * f[1].error, albedo.r, albedo.g, albedo.b);
        EXPECT_GT(f[1].pixels, 500) << name;
        bool recorded = false;
        for (const RecordedObject& r : kRecordedObject) {
            if (name != r.scene) continue;
            expectShadingNoWorse(name + ", ground light off", f[0], r.off);
            expectShadingNoWorse(name + ", ground light on", f[1], r.on);
            recorded = true;
        }
        EXPECT_TRUE(recorded) << name << ": no recorded figures for this scene";
        gain += f[0].error - f[1].error;
        ++scenes;
    }
    EXPECT_EQ(scenes, 4);
    EXPECT_GT(gain, 0.0) << "the ground's light brings the object closer to Cycles on the whole";
}

namespace {

// The catcher's ratio as the object's shadow alone makes it (no light from the object), ray traced: at
// each ground pixel that neither render covers with the object, rays against the model's triangles, each
// carrying the probe's own light: the share of the ground's irradiance the object leaves it (1 elsewhere).
// The probe is split as the light extraction splits it, so that a small sun is not left to a few random
// rays: the residual by 256 cosine-weighted rays (a Fibonacci spiral turned per pixel), and each light by
// rays along its shape (sh::Light::shape: its region's texels in equal shares of its power, each weighed by
// its cosine). No SH, no cap, no shadow map and no per-vertex value are in it.
Image<float> rayTracedRatio(const Scene& scene, const ArPasses& got) {
    const int w = got.shadow.width(), h = got.shadow.height();
    std::vector<glm::vec3> world;
    for (const glm::vec3& p : scene.mesh.positions) world.emplace_back(scene.model * glm::vec4(p, 1.0f));
    const ao::Surfels surfels(world, scene.mesh.indices);
    const float c = std::cos(-scene.environmentSettings.rotation),
                s = std::sin(-scene.environmentSettings.rotation);
    const glm::mat3 toEnv(glm::vec3(c, 0.0f, -s), glm::vec3(0.0f, 1.0f, 0.0f), glm::vec3(s, 0.0f, c));
    const sh::LightExtraction split = sh::extractLights(scene.environment, scene.environmentSettings.lights);
    std::vector<glm::vec3> shapes;  // every light's directions (world), kShapeSamples each
    std::vector<double> share;      // and the luminance power each carries
    for (const sh::Light& l : split.lights)
        for (const glm::vec3& d : l.shape)
            if ((glm::transpose(toEnv) * d).y > 0.0f)  // (below the ground's horizon: nothing)
                shapes.push_back(glm::transpose(toEnv) * d),
                    share.push_back(luminance(glm::vec3(l.power)) / static_cast<double>(l.shape.size()));
    constexpr int kRays = 256;
    const std::size_t per = kRays + shapes.size();
    std::vector<glm::vec3> points, dirs;
    std::vector<glm::ivec2> pixels;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (got.object.at(x, y).a > 0.01f) continue;
            glm::vec3 p;
            if (!groundPointAt(scene.camera, w, h, x, y, scene.ground->height, p)) continue;
            pixels.emplace_back(x, y);
            const float turn =
                6.2831853f * static_cast<float>((x * 73856093u ^ y * 19349663u) % 1000u) / 1000.0f;
            for (int k = 0; k < kRays; ++k) {
                const float u = (k + 0.5f) / kRays, r = std::sqrt(u), phi = 2.39996323f * k + turn;
                dirs.emplace_back(r * std::cos(phi), std::sqrt(1.0f - u), r * std::sin(phi));
            }
            dirs.insert(dirs.end(), shapes.begin(), shapes.end());
            points.insert(points.end(), per, p + glm::vec3(0.0f, 1e-5f, 0.0f));
        }
    const std::vector<float> seen = ao::rayTracedVisibility(surfels, points, dirs);
    Image<float> out(w, h, 1.0f);
    for (std::size_t i = 0; i < pixels.size(); ++i) {
        double lit = 0.0, all = 0.0;
        for (std::size_t k = i * per; k < i * per + kRays; ++k) {
            const double e = PI * luminance(split.residual.sample(toEnv * dirs[k])) / kRays;
            lit += seen[k] * e, all += e;
        }
        for (std::size_t j = 0; j < shapes.size(); ++j) {
            const double e = share[j] * std::max(0.0f, shapes[j].y);
            lit += seen[i * per + kRays + j] * e, all += e;
        }
        out.at(pixels[i].x, pixels[i].y) = all > 0.0 ? static_cast<float>(lit / all) : 1.0f;
    }
    return out;
}

// Today's figures (llvmpipe; docs/ar.md#the-shadow-alone-against-ray-tracing): the shadow alone, arlight's
// against the ray-traced one, in ShadowFigures' measures with the ray-traced ratio as the truth.
// Before the ground ray traced its wide lights (2026-12-18): 0.97x / 0.3 px / 0.0065 for the apartment, the
// others the same.
const Recorded kRecordedAlone[] = {
    {"apartment-suzanne", {1.01, 0.43, 0.8, 0.559, 0.558, 0.0034}},
    {"city-bunny", {1.02, 0.49, 1.2, 0.369, 0.383, 0.0054}},
    {"studio-suzanne", {1.00, 0.06, 0.1, 0.038, 0.036, 0.0063}},
    {"sunset-bunny", {1.02, 0.37, 1.9, 0.471, 0.499, 0.0071}},
};

}  // namespace

// The shadow alone (interreflection off: the object reflects no light onto the ground) against ray tracing
// the probe itself: what arlight's lights, their shadows (maps, or rays along their shape on the ground),
// the sky's weighed occlusion and its per-vertex interpolation make of the light the object blocks.
TEST_F(RenderTest, ArShadowAloneAgainstRayTracing) {
    const fs::path root = fs::path(ARLIGHT_RENDER_TEST_DATA) / "cycles";
    int scenes = 0;
    std::printf("%-20s %8s %8s %8s %9s %9s %8s\n", "scene", "taken", "spill", "offset", "darkest", "(traced)",
                "error");
    for (const auto& entry : fs::directory_iterator(root)) {
        if (!fs::exists(entry.path() / "scene.json")) continue;
        const std::string name = entry.path().filename().string();
        Scene scene = loadScene(readSceneFile(entry.path() / "scene.json"));
        ASSERT_TRUE(scene.ground.has_value()) << name;
        scene.ao.interreflection = 0;
        Renderer r;
        const ArPasses got = renderSceneLayers(r, scene);
        const Image<float> traced = rayTracedRatio(scene, got);
        ImageRGBA truth(traced.width(), traced.height());
        for (int y = 0; y < traced.height(); ++y)
            for (int x = 0; x < traced.width(); ++x)
                truth.at(x, y) = glm::vec4(glm::vec3(traced.at(x, y)), 0.0f);
        const ShadowFigures f = compare(truth, got);
        writeSideBySide("cycles/" + name + "-alone.png", truth, got.shadow);
        std::printf("%-20s %7.2fx %7.2fx %6.1fpx %9.3f %9.3f %8.4f\n", name.c_str(), f.taken, f.spill,
                    f.offset, f.darkest, f.darkestTruth, f.error);
        for (const Recorded& rec : kRecordedAlone) {
            if (name != rec.scene) continue;
            EXPECT_LE(std::abs(f.taken - 1.0), std::abs(rec.f.taken - 1.0) + 0.03)
                << name << ": the light taken";
            EXPECT_LE(f.offset, rec.f.offset + 1.0) << name << ": the shadow's position";
            EXPECT_LE(f.error, 1.1 * rec.f.error) << name << ": the mean error";
        }
        ++scenes;
    }
    EXPECT_EQ(scenes, 4);
}
