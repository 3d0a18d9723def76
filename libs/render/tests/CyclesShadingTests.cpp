// The object's own shading against Cycles: the same probe, model and camera, a Lambertian albedo of 0.8, no
// ground, path traced by scripts/blender/shading-reference.py (8 bounces; tests/data/cycles-object/NAME/
// reference.exr: the object's radiance and its coverage). The measures (docs/interreflection.md;
// RenderTestUtil.h: compareShading), brightness and error, for the interreflection off (arlight before it),
// and one and two bounces (two is the default).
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

// Today's figures (llvmpipe; docs/interreflection.md), bounces 0, 1, 2: the test fails when a change takes a
// scene further from Cycles than this by more than a margin. Since the tree's nodes count their normals'
// spread (ao/ShadowTerm.h nodeSpread: the AO against Embree 0.0123 to 0.0051 on the bunny), the frame
// without interreflection is darker, further from Cycles (which has the bounce), and the default closer.
struct Recorded {
    const char* scene;
    ShadingFigures f[3];
};
const Recorded kRecorded[] = {
    {"apartment-bunny", {{0.928, 0.0828, 0}, {0.972, 0.0356, 0}, {0.978, 0.0304, 0}}},
    {"city-suzanne", {{0.925, 0.0864, 0}, {0.968, 0.0559, 0}, {0.978, 0.0506, 0}}},
    {"studio-bunny", {{0.932, 0.0791, 0}, {0.983, 0.0348, 0}, {0.991, 0.0295, 0}}},
    {"sunrise-suzanne", {{0.946, 0.0663, 0}, {0.976, 0.0359, 0}, {0.983, 0.0293, 0}}},
    {"sunset-suzanne", {{0.921, 0.0809, 0}, {0.956, 0.0482, 0}, {0.965, 0.0414, 0}}},
};

void expectNoWorse(const std::string& name, int bounces, const ShadingFigures& f) {
    for (const Recorded& r : kRecorded)
        if (name == r.scene)
            return expectShadingNoWorse(name + ", " + std::to_string(bounces) + " bounces", f, r.f[bounces]);
    ADD_FAILURE() << name << ": no recorded figures for this scene";
}

}  // namespace

TEST_F(RenderTest, ObjectShadingAgainstCycles) {
    const fs::path root = fs::path(ARLIGHT_RENDER_TEST_DATA) / "cycles-object";
    int scenes = 0;
    double gain = 0.0;
    std::printf("%-18s %22s %22s %22s\n", "scene", "no interreflection", "one bounce", "two bounces");
    for (const auto& entry : fs::directory_iterator(root)) {
        if (!fs::exists(entry.path() / "reference.exr")) continue;
        const std::string name = entry.path().filename().string();
        const ImageRGBA truth = io::readImage(entry.path() / "reference.exr");
        Scene scene = loadScene(readSceneFile(entry.path() / "scene.json"));
        ShadingFigures f[3];
        ImageRGBA shown;
        for (int bounces = 0; bounces <= 2; ++bounces) {
            scene.ao.interreflection = bounces;
            Renderer r;
            const ArPasses got = renderSceneLayers(r, scene);
            ASSERT_EQ(truth.width(), got.object.width());
            f[bounces] = compareShading(truth, got.object);
            if (bounces == 1) shown = got.object;
        }
        // Cycles left, arlight (one bounce) right, for a look.
        writeSideBySide("cycles-object/" + name + ".exr", truth, shown);
        std::printf("%-18s", name.c_str());
        for (const ShadingFigures& g : f) std::printf("   %6.3fx %6.2f%% err", g.brightness, 100.0 * g.error);
        std::printf("   (%d pixels)\n", f[1].pixels);
        EXPECT_GT(f[1].pixels, 500) << name;
        for (int b = 0; b <= 2; ++b) expectNoWorse(name, b, f[b]);
        gain += std::abs(f[0].brightness - 1.0) - std::abs(f[1].brightness - 1.0);
        ++scenes;
    }
    EXPECT_EQ(scenes, 5);
    EXPECT_GT(gain, 0.0) << "the interreflection brings the brightness closer to Cycles' on the whole";
}
