// `arlight bench frame`: the paper's Figure 13 setting (every technique together on Suzanne) and each
// technique alone (Figures 9 to 12), at 1280x720 and 1920x1080, beside the paper's own figures (a
// GeForce 7900 GTX, 2008). Each row times the whole frame (Renderer::render: SH projection, AO, draw,
// post) with that row's techniques on, in the same run, on one renderer.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "BenchUtil.h"
#include "Benchmarks.h"
#include "arlight/core/Assets.h"
#include "arlight/core/Parallel.h"
#include "arlight/gpu/Context.h"
#include "arlight/render/Scene.h"
#include "arlight/render/SceneFile.h"

namespace arlight::bench {
namespace fs = std::filesystem;

namespace {
struct Row {
    const char* name;
    const char* paper;  // the paper's frame rate, or what it says
    double paperFps;    // 0: none reported
    bool ao, post, shadows;
    post::BloomMode bloom;
    bool autoExposure;
    post::GlarePreset glare;
};
}  // namespace

namespace {

// The table of `arlight bench frame`.
void printFrameTable(const gpu::HeadlessContext& context, const nlohmann::ordered_json& sizes,
                     std::size_t vertices, std::size_t triangles, int samples) {
    std::printf(
        "arlight bench frame: the paper's Figure 13 setting, Suzanne (%zu vertices, %zu triangles), "
        "park.exr, MSAA %d\n",
        vertices, triangles, samples);
    std::printf("GL renderer %s (EGL %s), CPU threads %d; paper: GeForce 7900 GTX, 2008\n",
                context.renderer().c_str(), context.platform().c_str(), threadCount());
    for (const auto& s : sizes) {
        std::printf(
            "\n  %dx%d                                                     frame ms     FPS  x IBL   paper\n",
            s["width"].get<int>(), s["height"].get<int>());
        for (const auto& row : s["rows"])
            std::printf("  %-60s %8.1f %7.1f %6.2f   %s\n", row["technique"].get<std::string>().c_str(),
                        row["frame_ms"].get<double>(), row["fps"].get<double>(),
                        row["ratio_to_ibl_alone"].get<double>(), row["paper"].get<std::string>().c_str());
    }
}

}  // namespace

int runFrameBench(int frames, bool json) {
    auto context = gpu::HeadlessContext::create(false);
    render::SceneDesc desc = render::readSceneFile(assetDirectory() / "scenes" / "demo.json");
    desc.sh.window = 0.0;
    const Row rows[] = {
        {"IBL alone (Fig. 9): SH 32x32 every frame, diffuse + glossy", "115 FPS (32x32)", 115, false, false,
         false, post::BloomMode::Off, false, post::GlarePreset::Off},
        {"AO alone (Fig. 10): + Bunnell AO redone every frame", "172 FPS (1024 vertices)", 172, true, false,
         false, post::BloomMode::Off, false, post::GlarePreset::Off},
        {"bloom alone (Fig. 11): + paper bloom", "130 FPS", 130, false, true, false, post::BloomMode::Paper,
         false, post::GlarePreset::Off},
        {"exposure alone (Fig. 12): + Reinhard auto exposure", "not reported", 0, false, true, false,
         post::BloomMode::Off, true, post::GlarePreset::Off},
        {"glare alone: + cross streaks (paper: future work)", "not built", 0, false, true, false,
         post::BloomMode::Off, false, post::GlarePreset::Cross},
        {"all together (Fig. 13): IBL + AO + exposure + bloom + glare", "49 FPS", 49, true, true, false,
         post::BloomMode::Paper, true, post::GlarePreset::Cross},
        {"all + soft shadows of 4 probe lights (not in the paper)", "-", 0, true, true, true,
         post::BloomMode::Paper, true, post::GlarePreset::Cross},
    };
    nlohmann::ordered_json sizes = nlohmann::ordered_json::array();
    std::size_t vertices = 0, triangles = 0;
    int samples = 0;
    for (auto [w, h] : {std::pair{1280, 720}, std::pair{1920, 1080}}) {
        desc.output.width = w, desc.output.height = h;
        render::Scene scene = render::loadScene(desc);
        vertices = scene.mesh.positions.size(), triangles = scene.mesh.triangleCount(),
        samples = scene.samples;
        render::Renderer r;
        render::applyScene(r, scene);
        r.setShProjection(render::ShMethod::Uniform, 32, scene.shWindow);
        nlohmann::ordered_json out = nlohmann::ordered_json::array();
        double first = 0.0;
        for (const Row& row : rows) {
            render::AoOptions ao = scene.ao;
            ao.enabled = row.ao;
            r.setAmbientOcclusion(ao);
            render::ShadowSettings shadows = scene.shadows;
            shadows.lights = row.shadows ? render::kMaxShadowedLights : 0;
            r.setShadows(shadows);
            std::optional<post::PostSettings> p;
            if (row.post) {
                post::PostSettings s;
                s.exposure.manual = !row.autoExposure;
                s.bloom.mode = row.bloom;
                s.glare = post::glarePreset(row.glare);
                p = s;
            }
            r.setPost(p);
            const float dt = 1.0f / 30.0f;
            const double ms = timeMs(frames, [&] {
                if (row.ao)
                    r.updateMeshVertices(scene.mesh.positions,
                                         scene.mesh.normals);  // a deforming mesh: AO redone
                r.render(scene.camera, dt);
            });
            if (out.empty()) first = ms;
            out.push_back({{"technique", row.name},
                           {"frame_ms", ms},
                           {"fps", 1000.0 / ms},
                           {"ratio_to_ibl_alone", ms / first},
                           {"paper", row.paper},
                           {"paper_fps", row.paperFps}});
        }
        sizes.push_back({{"width", w}, {"height", h}, {"rows", out}});
    }
    nlohmann::ordered_json j;
    j["renderer"] = context->renderer();
    j["egl_platform"] = context->platform();
    j["cpu_threads"] = threadCount();
    j["model"] = {{"name", "suzanne"}, {"vertices", vertices}, {"triangles", triangles}, {"msaa", samples}};
    j["paper_hardware"] = "GeForce 7900 GTX (Pessoa et al. 2008; resolution not stated)";
    j["sizes"] = sizes;
    if (json) {
        std::printf("%s\n", j.dump(2).c_str());
        return 0;
    }
    printFrameTable(*context, sizes, vertices, triangles, samples);
    return 0;
}

}  // namespace arlight::bench
