// `arlight bench post`: the cost of each post effect and of the whole chain on the demo frame, against
// the frame without effects, in the same run.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "BenchUtil.h"
#include "Benchmarks.h"
#include "arlight/core/Assets.h"
#include "arlight/core/Parallel.h"
#include "arlight/gpu/Context.h"
#include "arlight/post/GpuPost.h"
#include "arlight/render/Scene.h"
#include "arlight/render/SceneFile.h"

namespace arlight::bench {
namespace fs = std::filesystem;

int runPostBench(int frames, bool json) {
    render::SceneDesc desc = render::readSceneFile(assetDirectory() / "scenes" / "demo.json");
    desc.output.samples = 1;
    auto context = gpu::HeadlessContext::create(false);
    struct Variant {
        const char* name;
        std::optional<post::PostSettings> settings;
    };
    std::vector<Variant> variants;
    variants.push_back({"no post (clamp)", std::nullopt});
    post::PostSettings tone;
    variants.push_back({"exposure + Reinhard", tone});
    post::PostSettings paper = tone;
    paper.bloom.mode = post::BloomMode::Paper;
    variants.push_back({"+ paper bloom", paper});
    post::PostSettings modern = tone;
    modern.bloom.mode = post::BloomMode::Modern;
    variants.push_back({"+ modern bloom", modern});
    post::PostSettings glare = tone;
    glare.glare = post::glarePreset(post::GlarePreset::Cross);
    variants.push_back({"+ glare (cross)", glare});
    post::PostSettings all = paper;
    all.glare = post::glarePreset(post::GlarePreset::Cross);
    variants.push_back({"whole chain (paper bloom, exposure, glare)", all});

    nlohmann::ordered_json j;
    j["renderer"] = context->renderer();
    j["cpu_threads"] = threadCount();
    nlohmann::ordered_json sizes = nlohmann::ordered_json::array();
    for (auto [w, h] : {std::pair{1280, 720}, std::pair{1920, 1080}}) {
        desc.output.width = w;
        desc.output.height = h;
        desc.post.enabled = false;
        const render::Scene scene = render::loadScene(desc);
        render::Renderer renderer;
        render::applyScene(renderer, scene);
        renderer.render(scene.camera);
        nlohmann::ordered_json rows = nlohmann::ordered_json::array();
        double base = 0;
        for (const Variant& v : variants) {
            renderer.setPost(v.settings);
            // The frame without SH reprojection (environment static): drawFrame + post.
            const double frame = timeMs(frames, [&] {
                renderer.drawFrame(scene.camera);
                renderer.applyPost(1.0f / 30.0f);
            });
            const double postOnly = timeMs(frames, [&] { renderer.applyPost(1.0f / 30.0f); });
            if (!v.settings) base = frame;
            rows.push_back({{"variant", v.name},
                            {"frame_ms", frame},
                            {"post_ms", v.settings ? postOnly : 0.0},
                            {"over_no_post", frame / base}});
        }
        sizes.push_back({{"width", w}, {"height", h}, {"rows", rows}});
    }
    j["sizes"] = sizes;
    if (json) {
        std::printf("%s\n", j.dump(2).c_str());
        return 0;
    }
    std::printf("arlight bench post: the demo frame with each effect, GL renderer %s, CPU threads %d\n",
                context->renderer().c_str(), threadCount());
    std::printf(
        "paper: 130 FPS with bloom on a GeForce 7900 GTX; target here: the whole chain under 8 ms at "
        "1280x720\n");
    for (const auto& sz : sizes) {
        std::printf("\n  %dx%d                                   frame ms   post ms   frame / no post\n",
                    sz["width"].get<int>(), sz["height"].get<int>());
        for (const auto& r : sz["rows"])
            std::printf("  %-42s %9.2f %9.2f %10.2fx\n", r["variant"].get<std::string>().c_str(),
                        r["frame_ms"].get<double>(), r["post_ms"].get<double>(),
                        r["over_no_post"].get<double>());
    }
    return 0;
}

}  // namespace arlight::bench
