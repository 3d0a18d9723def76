#include <gtest/gtest.h>

#include <filesystem>

#include "arlight/core/Error.h"
#include "arlight/render/SceneFile.h"

using namespace arlight;
namespace fs = std::filesystem;

namespace {
std::string errorOf(const std::string& text) {
    try {
        render::parseScene(text, "scene.json", "/base");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(SceneFile, ParsesEveryKey) {
    const render::SceneDesc s = render::parseScene(R"({
        "environment": {"file": "hdri/park.exr", "projection": "latlong", "rotation": 90, "intensity": 2},
        "model": {"file": "/abs/suzanne.obj", "position": [0, 1, 0], "rotation": 30, "scale": 2, "fit": false},
        "material": {"preset": "mirror", "roughness": 0.1},
        "camera": {"target": [0, 0.5, 0], "fov": 35, "yaw": 45, "pitch": 15, "distance": 4},
        "output": {"width": 320, "height": 200, "samples": 8, "exposure": -1},
        "sh": {"method": "uniform", "samples": 64, "window": "auto"},
        "specular": {"size": 64, "levels": 5, "samples": 32}})",
                                                   "scene.json", "/base");
    EXPECT_EQ(s.environment.file, "/base/hdri/park.exr");
    EXPECT_EQ(s.model.file, "/abs/suzanne.obj");
    EXPECT_TRUE(s.material.enabled);
    EXPECT_EQ(s.material.metallic, 1.0f);
    EXPECT_NEAR(s.material.roughness, 0.1f, 1e-6f);
    EXPECT_EQ(s.output.samples, 8);
    EXPECT_LT(s.sh.window, 0.0);  // auto
    EXPECT_EQ(s.specular.levels, 5);
    EXPECT_FALSE(s.camera.position.has_value());
}

TEST(SceneFile, ErrorsNameTheFileAndKey) {
    EXPECT_EQ(errorOf(R"({"camera": {"fovv": 3}})"), "scene.json: unknown key 'camera.fovv'");
    EXPECT_EQ(errorOf(R"({"camera": {"fov": "wide"}})"), "scene.json: key 'camera.fov' must be a number");
    EXPECT_EQ(errorOf(R"({"output": {"width": 0}})"),
              "scene.json: key 'output.width' must be between 1 and 16384");
    EXPECT_EQ(errorOf(R"({"sh": {"method": "magic"}})"),
              "scene.json: key 'sh.method' must be one of exact, uniform (got 'magic')");
    EXPECT_EQ(errorOf(R"({"model": {"position": [1, 2]}})"),
              "scene.json: key 'model.position' must be an array of 3 numbers");
    EXPECT_NE(errorOf("{ broken").find("scene.json: not valid JSON"), std::string::npos);
    EXPECT_EQ(errorOf(R"({"lights": 1})"), "scene.json: unknown key 'lights'");
    // Numbers no int or float can hold: the checks themselves were undefined behaviour (UBSan, fuzz_scene).
    EXPECT_EQ(errorOf(R"({"output": {"width": 9622222222222222222222222222222222222222222222220}})"),
              "scene.json: key 'output.width' must be between 1 and 16384");
    EXPECT_EQ(errorOf(R"({"environment": {"lights": 1e300}})"),
              "scene.json: key 'environment.lights' must be between 0 and 64");
    EXPECT_EQ(errorOf(R"({"model": {"position": [1e300, 0, 0]}})"),
              "scene.json: key 'model.position' must be an array of 3 finite numbers within +-3.4e38");
    EXPECT_EQ(errorOf(R"({"camera": {"position": [0, -1e39, 0]}})"),
              "scene.json: key 'camera.position' must be an array of 3 finite numbers within +-3.4e38");
}

// A model brought into a shipped scene shows its own materials (the demo's `material` was chosen for the
// demo's model; with it `render --model X.glb` was plain white) and a glTF keeps its authored size.
TEST(SceneFile, AModelInAShippedSceneKeepsItsMaterialsAndSize) {
    render::SceneDesc demo = render::readSceneFile(fs::path(ARLIGHT_ASSET_DIR) / "scenes" / "demo.json");
    ASSERT_TRUE(demo.material.enabled);
    render::SceneDesc gltf = demo, obj = demo;
    render::useModelInShippedScene(gltf, "chair.GLB");
    EXPECT_EQ(gltf.model.file, fs::path("chair.GLB"));
    EXPECT_FALSE(gltf.material.enabled);
    EXPECT_FALSE(gltf.model.fit) << "glTF is in metres";
    render::useModelInShippedScene(obj, "bunny.obj");
    EXPECT_FALSE(obj.material.enabled);
    EXPECT_TRUE(obj.model.fit) << "an OBJ has no units: still fitted";
}

TEST(SceneFile, AoPostAndAnimationKeys) {
    const render::SceneDesc s = render::parseScene(R"({
        "ao": {"enabled": false, "method": "pairs", "passes": 3, "shadow": "disc", "blend": "minmax", "side": "front",
               "opening": 3.5, "blendBand": 0.25, "nearDistance": 1.5, "device": "cpu"},
        "post": {"operator": "aces", "key": "auto", "white": 8, "exposure": "manual", "samples": 64,
                 "bloom": "modern", "glare": "snow", "adaptation": {"brighten": 1.5, "darken": 0.5}},
        "animation": {"deform": "bend", "amount": 45, "period": 3, "frames": 12, "fps": 24}})",
                                                   "scene.json", "/base");
    EXPECT_FALSE(s.ao.enabled);
    EXPECT_EQ(s.ao.settings.method, ao::Method::Pairs);
    EXPECT_EQ(s.ao.settings.passes, 3);
    EXPECT_EQ(s.ao.settings.shadow, ao::ShadowModel::Disc);
    EXPECT_EQ(s.ao.settings.blend, ao::PassBlend::MinMax);
    EXPECT_EQ(s.ao.settings.emitterSide, ao::EmitterSide::Front);
    EXPECT_FLOAT_EQ(s.ao.settings.opening, 3.5f);
    EXPECT_FLOAT_EQ(s.ao.settings.blendBand, 0.25f);
    EXPECT_FLOAT_EQ(s.ao.settings.nearDistance, 1.5f);
    EXPECT_EQ(s.ao.device, render::AoDevice::Cpu);
    EXPECT_EQ(s.post.settings.exposure.op, post::ToneOperator::Aces);
    EXPECT_FALSE(s.post.settings.exposure.key.has_value());  // auto
    EXPECT_FLOAT_EQ(*s.post.settings.exposure.white, 8.0f);
    EXPECT_TRUE(s.post.settings.exposure.manual);
    EXPECT_EQ(s.post.settings.exposure.sampleGrid, 64);
    EXPECT_EQ(s.post.settings.bloom.mode, post::BloomMode::Modern);
    EXPECT_EQ(s.post.settings.glare.preset, post::GlarePreset::Snow);
    EXPECT_FLOAT_EQ(s.post.brighten, 1.5f);
    EXPECT_FLOAT_EQ(s.post.darken, 0.5f);
    EXPECT_EQ(s.animation.deform, render::DeformKind::Bend);
    EXPECT_EQ(s.animation.frames, 12);
    // Absent AO keys keep ao::Settings' defaults.
    EXPECT_EQ(render::parseScene("{}", "scene.json", "/base").ao.settings.method, ao::Settings{}.method);
    EXPECT_EQ(errorOf(R"({"ao": {"passes": 4}})"), "scene.json: key 'ao.passes' must be between 1 and 3");
    EXPECT_EQ(errorOf(R"({"ao": {"opening": 0.5}})"),
              "scene.json: key 'ao.opening' must be between 1.01 and 1e+06");
    EXPECT_EQ(errorOf(R"({"post": {"key": -1}})"),
              "scene.json: key 'post.key' must be \"auto\" or a positive number");
    EXPECT_EQ(errorOf(R"({"post": {"glare": "star"}})"),
              "scene.json: key 'post.glare' must be one of off, cross, snow, sunny (got 'star')");
    EXPECT_EQ(errorOf(R"({"animation": {"deform": "melt"}})"),
              "scene.json: key 'animation.deform' must be one of none, twist, bend (got 'melt')");
}

TEST(SceneFile, ShadowAndGroundKeys) {
    const render::SceneDesc s = render::parseScene(R"({
        "shadows": {"lights": 2, "mapSize": 512, "blockerSamples": 8, "filterSamples": 24},
        "ground": {"height": -0.25, "size": 3, "baseColor": [0.4, 0.3, 0.2], "roughness": 0.8, "reflectance": 0.5}})",
                                                   "scene.json", "/base");
    EXPECT_EQ(s.shadows.lights, 2);
    EXPECT_EQ(s.shadows.mapSize, 512);
    EXPECT_EQ(s.shadows.blockerSamples, 8);
    EXPECT_EQ(s.shadows.filterSamples, 24);
    EXPECT_TRUE(s.ground.enabled);
    ASSERT_TRUE(s.ground.height.has_value());
    EXPECT_FLOAT_EQ(*s.ground.height, -0.25f);
    EXPECT_FLOAT_EQ(s.ground.size, 3.0f);
    EXPECT_FLOAT_EQ(s.ground.baseColor.z, 0.2f);
    EXPECT_FLOAT_EQ(s.ground.reflectance, 0.5f);
    // Absent: no ground; "auto" height: the model's lowest point (none here); enabled false turns it off.
    EXPECT_FALSE(render::parseScene("{}", "scene.json", "/base").ground.enabled);
    EXPECT_FALSE(render::parseScene(R"({"ground": {"height": "auto"}})", "scene.json", "/base")
                     .ground.height.has_value());
    EXPECT_FALSE(
        render::parseScene(R"({"ground": {"enabled": false}})", "scene.json", "/base").ground.enabled);
    EXPECT_EQ(errorOf(R"({"shadows": {"lights": 5}})"),
              "scene.json: key 'shadows.lights' must be between 0 and 4");
    EXPECT_EQ(errorOf(R"({"shadows": {"mapSize": 100}})"),
              "scene.json: key 'shadows.mapSize' must be between 256 and 8192");
    EXPECT_EQ(errorOf(R"({"ground": {"height": "low"}})"),
              "scene.json: key 'ground.height' must be a number or \"auto\"");
    EXPECT_EQ(errorOf(R"({"ground": {"size": -1}})"),
              "scene.json: key 'ground.size' must be between 0 and 1e+06");
    EXPECT_EQ(errorOf(R"({"ground": {"colour": [1, 1, 1]}})"), "scene.json: unknown key 'ground.colour'");
    EXPECT_EQ(render::parseScene(R"({"ground": {"proxy": "room.obj"}})", "scene.json", "/base").ground.proxy,
              std::filesystem::path("/base/room.obj"));
}

TEST(SceneFile, BackgroundKeys) {
    const render::SceneDesc s = render::parseScene(
        R"({"background": {"file": "clip.mp4", "intrinsics": "k.yml", "match": "auto", "matchHalfLife": 2,
        "board": {"charuco": "7x5", "square": 0.04, "markerLength": 0.03, "aruco": "DICT_5X5_100"}}})",
        "scene.json", "/base");
    EXPECT_EQ(s.background.file, std::filesystem::path("/base/clip.mp4"));
    EXPECT_EQ(s.background.match, "auto");
    EXPECT_FLOAT_EQ(s.background.matchHalfLife, 2.0f);
    EXPECT_EQ(s.background.board.charuco, "7x5");
    EXPECT_EQ(s.background.board.aruco, "DICT_5X5_100");
    EXPECT_TRUE(s.background.board.present());
    EXPECT_FALSE(render::parseScene("{}", "scene.json", "/base").background.board.present());
    EXPECT_EQ(errorOf(R"({"background": {"match": "yes"}})"),
              "scene.json: key 'background.match' must be one of off, auto (got 'yes')");
    EXPECT_EQ(errorOf(R"({"background": {"board": {"chessboard": "9x6"}}})"),
              "scene.json: key 'background.board.square' is needed with a chessboard");
    EXPECT_EQ(errorOf(R"({"background": {"board": {"charuco": "7x5", "square": 0.04}}})"),
              "scene.json: key 'background.board' needs 'square' and 'markerLength' with a ChArUco board");
    EXPECT_EQ(errorOf(R"({"background": {"board": {}}})"),
              "scene.json: key 'background.board' needs either 'chessboard' (with 'square'), 'aruco' (with "
              "'markerLength') or 'charuco' (with both)");
}
