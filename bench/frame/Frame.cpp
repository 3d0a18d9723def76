// `arlight bench frame`: the paper's Figure 13 setting (every technique together on Suzanne) and each
// technique alone (Figures 9 to 12), at 1280x720 and 1920x1080, beside the paper's own figures (a
// GeForce 7900 GTX, 2008). Each row times the whole frame (Renderer::render: SH projection, AO, draw,
// post) with that row's techniques on, in the same run, on one renderer.
#include <algorithm>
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
    bool still = false;  // the mesh does not move: its AO is computed once, not every frame
};
}  // namespace

namespace {

// The table of `arlight bench frame`.
void printFrameTable(const gpu::HeadlessContext& context, const nlohmann::ordered_json& sizes,
                     std::size_t vertices, std::size_t triangles, int samples) {
    std::printf(
        "arlight bench frame: the paper's Figure 13 setting, Suzanne (%zu vertices, %zu triangles), "
        "park.exr, %d samples asked, anti-aliasing auto (%s)\n",
        vertices, triangles, samples,
        gpu::softwareRenderer() ? "a software rasteriser: FXAA at one sample" : "a GPU: MSAA");
    std::printf("GL renderer %s (EGL %s), CPU threads %d; paper: GeForce 7900 GTX, 2008\n",
                context.renderer().c_str(), context.platform().c_str(), threadCount());
    std::printf(
        "baseline: the same frame with %dx MSAA (the frame before it was re-planned for a software "
        "rasteriser), timed in turn with it in the same run\n",
        samples);
    for (const auto& s : sizes) {
        std::printf(
            "\n  %dx%d                                                     frame ms     FPS  x IBL  baseline "
            " ratio   "
            "paper\n",
            s["width"].get<int>(), s["height"].get<int>());
        for (const auto& row : s["rows"]) {
            std::printf("  %-60s %8.1f %7.1f %6.2f %9.1f %6.2fx   %s\n",
                        row["technique"].get<std::string>().c_str(), row["frame_ms"].get<double>(),
                        row["fps"].get<double>(), row["ratio_to_ibl_alone"].get<double>(),
                        row["baseline_ms"].get<double>(), row["ratio_to_baseline"].get<double>(),
                        row["paper"].get<std::string>().c_str());
            std::printf("     ");
            for (const auto& [name, ms] : row["passes_ms"].items())
                if (ms.get<double>() >= 0.05) std::printf(" %s %.1f,", name.c_str(), ms.get<double>());
            std::printf("\n");
        }
        const auto& d = s["display_and_read_ms"];
        std::printf(
            "  the display pass and its 8-bit read back (FXAA in it today): %.1f ms, baseline %.1f ms\n",
            d["today"].get<double>(), d["baseline"].get<double>());
    }
}

// One row: its techniques set on today's renderer and the baseline's, their frames timed in turn, and
// the passes of one more of today's frames.
nlohmann::ordered_json measureRow(const Row& row, const render::Scene& scene, render::Renderer& r,
                                  render::Renderer& base, int frames) {
    render::AoOptions ao = scene.ao;
    ao.enabled = row.ao;
    render::ShadowSettings shadows = scene.shadows;
    shadows.lights = row.shadows ? render::kMaxShadowedLights : 0;
    std::optional<post::PostSettings> p;
    if (row.post) {
        post::PostSettings s;
        s.exposure.manual = !row.autoExposure;
        s.bloom.mode = row.bloom;
        s.glare = post::glarePreset(row.glare);
        p = s;
    }
    for (render::Renderer* q : {&r, &base}) {
        q->setAmbientOcclusion(ao);
        q->setShadows(shadows);
        q->setPost(p);
    }
    const float dt = 1.0f / 30.0f;
    const auto frameOf = [&](render::Renderer& q) {
        if (row.ao && !row.still)
            q.updateMeshVertices(scene.mesh.positions, scene.mesh.normals);  // deforming: AO redone
        q.render(scene.camera, dt);
    };
    const auto frame = [&] { frameOf(r); };
    const std::vector<double> both =
        timeInterleavedMs(frames, std::vector<std::function<void()>>{frame, [&] { frameOf(base); }});
    const double ms = both[0];
    // Where the time goes: each pass of one more frame, and what no pass holds (the CPU's work between
    // them, the fences).
    nlohmann::ordered_json passes = nlohmann::ordered_json::object();
    double inPasses = 0.0;
    for (const render::PassTime& t : passTimes(r, frame).passes) passes[t.name] = t.ms, inPasses += t.ms;
    passes["outside the passes"] = std::max(0.0, ms - inPasses);
    return {{"technique", row.name},
            {"frame_ms", ms},
            {"fps", 1000.0 / ms},
            {"baseline_ms", both[1]},
            {"ratio_to_baseline", ms / both[1]},
            {"paper", row.paper},
            {"paper_fps", row.paperFps},
            {"passes_ms", passes}};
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
        {"all together, the mesh still (its AO computed once)", "-", 0, true, true, false,
         post::BloomMode::Paper, true, post::GlarePreset::Cross, true},
    };
    nlohmann::ordered_json sizes = nlohmann::ordered_json::array();
    std::size_t vertices = 0, triangles = 0;
    int samples = 0;
    for (auto [w, h] : {std::pair{1280, 720}, std::pair{1920, 1080}}) {
        desc.output.width = w, desc.output.height = h;
        render::Scene scene = render::loadScene(desc);
        vertices = scene.mesh.positions.size(), triangles = scene.mesh.triangleCount(),
        samples = scene.samples;
        // Today's frame (the scene's anti-aliasing: auto) and the baseline it is measured against in the
        // same run: the frame before the re-planning for a software rasteriser (4x MSAA everywhere).
        render::Renderer r, base;
        render::applyScene(r, scene);
        render::applyScene(base, scene);
        base.setAntialiasing(render::Antialiasing::Msaa);
        for (render::Renderer* q : {&r, &base}) {
            q->setShProjection(render::ShMethod::Uniform, 32, scene.shWindow);
            q->setShEveryFrame(true);  // as the paper's frames: the SH projection every frame
        }
        nlohmann::ordered_json out = nlohmann::ordered_json::array();
        double first = 0.0;
        for (const Row& row : rows) {
            nlohmann::ordered_json m = measureRow(row, scene, r, base, frames);
            if (out.empty()) first = m["frame_ms"].get<double>();
            m["ratio_to_ibl_alone"] = m["frame_ms"].get<double>() / first;
            out.push_back(m);
        }
        // The display pass (not in the frames above: Renderer::render leaves the HDR frame), which holds
        // the FXAA, with the 8-bit read back that a picture needs, on the last row's frames.
        const std::vector<double> display = timeInterleavedMs(
            frames, std::vector<std::function<void()>>{[&] { (void)r.readDisplay(0.0f); },
                                                       [&] { (void)base.readDisplay(0.0f); }});
        sizes.push_back({{"width", w},
                         {"height", h},
                         {"rows", out},
                         {"display_and_read_ms", {{"today", display[0]}, {"baseline", display[1]}}}});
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
