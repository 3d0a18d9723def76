// The object's own shading against Cycles: the same probe, model and camera, a Lambertian albedo of 0.8, no
// ground, path traced by scripts/blender/shading-reference.py (8 bounces; tests/data/cycles-object/NAME/
// reference.exr: the object's radiance and its coverage). The measures (docs/interreflection.md), on the
// luminance of the object's pixels that both renders cover whole, each a 3 x 3 box mean so that Cycles'
// noise does not count:
//   brightness  the sum of arlight's over the sum of Cycles'
//   error       the mean of |arlight - Cycles| / Cycles
// for the interreflection off (arlight before it), and one and two bounces (two is the default).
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
using arlight::render::testing::RenderTest;
using arlight::render::testing::writeSideBySide;

namespace {

struct ShadingFigures {
    double brightness = 0.0, error = 0.0;
    int pixels = 0;
};

// The object's luminance, 3 x 3 box means over pixels whose whole box is covered (alpha above 0.999 in
// both renders); -1 elsewhere.
Image<float> boxLuminance(const ImageRGBA& img, const Image<unsigned char>& inside) {
    Image<float> out(img.width(), img.height(), -1.0f);
    for (int y = 1; y < img.height() - 1; ++y)
        for (int x = 1; x < img.width() - 1; ++x) {
            float s = 0.0f;
            bool whole = true;
            for (int j = -1; j <= 1; ++j)
                for (int i = -1; i <= 1; ++i) {
                    whole = whole && inside.at(x + i, y + j);
                    s += luminance(glm::vec3(img.at(x + i, y + j)));
                }
            if (whole) out.at(x, y) = s / 9.0f;
        }
    return out;
}

ShadingFigures compare(const ImageRGBA& truth, const ImageRGBA& object) {
    Image<unsigned char> inside(truth.width(), truth.height(), 0);
    for (int y = 0; y < truth.height(); ++y)
        for (int x = 0; x < truth.width(); ++x)
            inside.at(x, y) = truth.at(x, y).a > 0.999f && object.at(x, y).a > 0.999f;
    const Image<float> c = boxLuminance(truth, inside), a = boxLuminance(object, inside);
    ShadingFigures f;
    double sumA = 0.0, sumC = 0.0, err = 0.0;
    for (std::size_t i = 0; i < c.size(); ++i) {
        const float tc = c.data()[i], ta = a.data()[i];
        if (!(tc > 1e-4f)) continue;
        sumA += ta, sumC += tc, err += std::abs(ta - tc) / tc, ++f.pixels;
    }
    f.brightness = sumC > 0.0 ? sumA / sumC : 0.0;
    f.error = f.pixels ? err / f.pixels : 0.0;
    return f;
}

// Today's figures (llvmpipe; docs/interreflection.md), bounces 0, 1, 2: the test fails when a change takes a
// scene further from Cycles than this by more than a margin.
struct Recorded {
    const char* scene;
    ShadingFigures f[3];
};
const Recorded kRecorded[] = {
    {"apartment-bunny", {{0.931, 0.0792, 0}, {0.973, 0.0352, 0}, {0.979, 0.0306, 0}}},
    {"city-suzanne", {{0.929, 0.0831, 0}, {0.970, 0.0557, 0}, {0.978, 0.0514, 0}}},
    {"studio-bunny", {{0.933, 0.0783, 0}, {0.980, 0.0359, 0}, {0.988, 0.0307, 0}}},
    {"sunrise-suzanne", {{0.947, 0.0647, 0}, {0.975, 0.0363, 0}, {0.981, 0.0306, 0}}},
    {"sunset-suzanne", {{0.926, 0.0759, 0}, {0.960, 0.0456, 0}, {0.967, 0.0399, 0}}},
};

void expectNoWorse(const std::string& name, int bounces, const ShadingFigures& f) {
    for (const Recorded& r : kRecorded) {
        if (name != r.scene) continue;
        const ShadingFigures& want = r.f[bounces];
        EXPECT_LE(std::abs(f.brightness - 1.0), std::abs(want.brightness - 1.0) + 0.005)
            << name << ", " << bounces << " bounces: the brightness";
        EXPECT_LE(f.error, want.error + 0.003) << name << ", " << bounces << " bounces: the mean error";
        return;
    }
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
            applyScene(r, scene);
            r.projectSh();
            r.computeAo();
            const ArPasses got = r.renderLayers(scene.camera, false);
            ASSERT_EQ(truth.width(), got.object.width());
            f[bounces] = compare(truth, got.object);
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
