// The object's own shading against Cycles: the same probe, model and camera, a Lambertian albedo of 0.8, no
// ground, path traced by scripts/blender/shading-reference.py (8 bounces; tests/data/cycles-object/NAME/
// reference.exr: the object's radiance and its coverage). The measures (docs/interreflection.md;
// RenderTestUtil.h: compareShading), brightness and error: with the occlusion ray traced (the default,
// AoOptions::rays) for the interreflection off, one and two bounces (two is the default), and with
// the surfels' occlusion and two bounces (what a deforming mesh can have every frame).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "RenderTestUtil.h"
#include "arlight/core/Color.h"
#include "arlight/io/ImageIO.h"
#include "arlight/render/Scene.h"
#include "arlight/render/SceneFile.h"

namespace fs = std::filesystem;
using namespace arlight;
using namespace arlight::render;
using arlight::render::testing::compareShading;
using arlight::render::testing::expectShadingNoWorse;
using arlight::render::testing::renderSceneLayers;
using arlight::render::testing::RenderTest;
using arlight::render::testing::ShadingFigures;
using arlight::render::testing::writeSideBySide;

namespace {

// Today's figures (llvmpipe; docs/interreflection.md): the test fails when a change takes a scene further
// from Cycles than this by more than a margin.
struct Variant {
    const char* name;
    bool rays;
    int bounces;
};
constexpr Variant kVariants[] = {
    {"rays, no bounce", true, 0}, {"rays, one", true, 1}, {"rays, two", true, 2}, {"surfels, two", false, 2}};
constexpr int kVariantCount = 4;
struct Recorded {
    const char* scene;
    ShadingFigures f[kVariantCount];
};
const Recorded kRecorded[] = {
    {"apartment-bunny", {{0.938, 0.0733, 0}, {0.988, 0.0206, 0}, {0.995, 0.0147, 0}, {0.978, 0.0306, 0}}},
    {"city-suzanne", {{0.932, 0.0786, 0}, {0.979, 0.0312, 0}, {0.991, 0.0215, 0}, {0.978, 0.0509, 0}}},
    {"studio-bunny", {{0.940, 0.0713, 0}, {0.993, 0.0257, 0}, {1.002, 0.0220, 0}, {0.992, 0.0289, 0}}},
    {"sunrise-suzanne", {{0.950, 0.0638, 0}, {0.982, 0.0325, 0}, {0.990, 0.0257, 0}, {0.983, 0.0294, 0}}},
    {"sunset-suzanne", {{0.941, 0.0635, 0}, {0.981, 0.0260, 0}, {0.991, 0.0181, 0}, {0.967, 0.0404, 0}}},
};

void expectNoWorse(const std::string& name, int variant, const ShadingFigures& f) {
    for (const Recorded& r : kRecorded)
        if (name == r.scene)
            return expectShadingNoWorse(name + ", " + kVariants[variant].name, f, r.f[variant]);
    ADD_FAILURE() << name << ": no recorded figures for this scene";
}

}  // namespace

TEST_F(RenderTest, ObjectShadingAgainstCycles) {
    const fs::path root = fs::path(ARLIGHT_RENDER_TEST_DATA) / "cycles-object";
    int scenes = 0;
    double gain = 0.0;
    std::printf("%-18s", "scene");
    for (const Variant& v : kVariants) std::printf(" %21s", v.name);
    std::printf("\n");
    for (const auto& entry : fs::directory_iterator(root)) {
        if (!fs::exists(entry.path() / "reference.exr")) continue;
        const std::string name = entry.path().filename().string();
        const ImageRGBA truth = io::readImage(entry.path() / "reference.exr");
        Scene scene = loadScene(readSceneFile(entry.path() / "scene.json"));
        ShadingFigures f[kVariantCount];
        ImageRGBA shown;
        for (int k = 0; k < kVariantCount; ++k) {
            scene.ao.rays = kVariants[k].rays ? AoRays::On : AoRays::Off;
            scene.ao.interreflection = kVariants[k].bounces;
            Renderer r;
            const ArPasses got = renderSceneLayers(r, scene);
            ASSERT_EQ(truth.width(), got.object.width());
            f[k] = compareShading(truth, got.object);
            if (k == 2) shown = got.object;
        }
        // Cycles left, arlight (the default) right, for a look.
        writeSideBySide("cycles-object/" + name + ".exr", truth, shown);
        std::printf("%-18s", name.c_str());
        for (const ShadingFigures& g : f) std::printf("   %6.3fx %6.2f%% err", g.brightness, 100.0 * g.error);
        std::printf("   (%d pixels)\n", f[2].pixels);
        EXPECT_GT(f[2].pixels, 500) << name;
        for (int k = 0; k < kVariantCount; ++k) expectNoWorse(name, k, f[k]);
        gain += std::abs(f[0].brightness - 1.0) - std::abs(f[2].brightness - 1.0);
        ++scenes;
    }
    EXPECT_EQ(scenes, 5);
    EXPECT_GT(gain, 0.0) << "the interreflection brings the brightness closer to Cycles' on the whole";
}
