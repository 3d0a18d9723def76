// `arlight bench ao`: the paper's Figure 10 (dynamic AO at 64, 256 and 1024 vertices) continued to 1M
// vertices, for all pairs and the tree, on the CPU and the GPU.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "BenchUtil.h"
#include "Benchmarks.h"
#include "arlight/ao/GpuOcclusion.h"
#include "arlight/ao/Occlusion.h"
#include "arlight/ao/RayTraced.h"
#include "arlight/core/Log.h"
#include "arlight/core/Parallel.h"
#include "arlight/gpu/Context.h"
#include "arlight/io/Shapes.h"

namespace arlight::bench {

namespace {

// The benchmark mesh: a torus of exactly n = side x side vertices (no seam duplicates), ring radius 1,
// tube 0.4, so that its inner ring occludes itself; twisted a little differently every frame.
struct Frames {
    io::Mesh rest;
    std::vector<glm::vec3> frame[2];
};

Frames makeFrames(int side) {
    Frames f;
    f.rest = io::torus(1.0f, 0.4f, side, side);
    for (int k = 0; k < 2; ++k) {
        f.frame[k] = f.rest.positions;
        const float twist = 0.3f * static_cast<float>(k + 1);
        for (glm::vec3& p : f.frame[k]) {
            const float a = twist * p.x, c = std::cos(a), s = std::sin(a);
            p = glm::vec3(p.x, c * p.y - s * p.z, s * p.y + c * p.z);
        }
    }
    return f;
}

double meanAbs(const std::vector<float>& a, const std::vector<float>& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += std::abs(static_cast<double>(a[i]) - b[i]);
    return a.empty() ? 0.0 : s / static_cast<double>(a.size());
}

// Least-squares slope of log(time) against log(n).
double growthExponent(const std::vector<std::pair<double, double>>& pts) {
    if (pts.size() < 2) return NAN;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (auto [n, t] : pts) {
        const double x = std::log(n), y = std::log(t);
        sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double k = static_cast<double>(pts.size());
    return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

struct Variant {
    const char* name;
    ao::Method method;
    bool gpu;
    double exponentGuess;
};

// The median time of one full AO update of the deforming mesh (new positions -> surfels -> refit -> every
// pass), over enough runs for half a second, at least one after a warm-up (which builds the tree).
double timeUpdates(const Variant& v, Frames& frames, ao::Surfels& surfels, ao::GpuOcclusion& gpuAo,
                   ao::Occlusion& cpu) {
    int frame = 0;
    auto update = [&] {
        surfels.update(frames.frame[frame++ % 2]);
        if (v.gpu)
            gpuAo.compute(surfels);
        else
            (void)cpu.compute(surfels);
    };
    const auto t0 = Clock::now();
    update();
    glFinish();
    const double first = msSince(t0);
    const int runs = std::clamp(static_cast<int>(500.0 / std::max(first, 1e-3)), 1, 20);
    return timeMs(runs, update, 0);
}

// The growth exponents of each variant's times, over all sizes and from 16k vertices.
nlohmann::ordered_json growthOf(const std::map<std::string, std::vector<std::pair<double, double>>>& points) {
    nlohmann::ordered_json growth;
    for (const auto& [name, all] : points) {
        std::vector<std::pair<double, double>> big;
        for (auto p : all)
            if (p.first >= 16384) big.push_back(p);
        growth[name] = {{"exponent_from_16k", growthExponent(big)}, {"exponent_all", growthExponent(all)}};
    }
    return growth;
}

// tree_speedup_<device>: the tree's speed-up over all pairs on a device, where both were measured.
void addSpeedup(nlohmann::ordered_json& row, const std::string& device) {
    const std::string pairs = "pairs " + device, tree = "tree " + device;
    if (row.contains(pairs) && row[pairs].contains("ms") && row.contains(tree) && row[tree].contains("ms"))
        row["tree_speedup_" + device] = row[pairs]["ms"].get<double>() / row[tree]["ms"].get<double>();
}

// The table of `arlight bench ao` from its JSON.
void printAoTable(const nlohmann::ordered_json& j) {
    std::printf(
        "arlight bench ao: time per full AO update of a deforming mesh (surfels, refit, %d passes, %s)\n",
        j["settings"]["passes"].get<int>(), j["settings"]["shadow"].get<std::string>().c_str());
    std::printf(
        "GL renderer: %s, CPU threads: %d; paper (GeForce 7900 GTX, 1 pass): 64 v 320 FPS, 256 v 312, 1024 v "
        "172\n\n",
        j["renderer"].get<std::string>().c_str(), j["cpu_threads"].get<int>());
    std::printf(
        "  vertices   pairs cpu ms   tree cpu ms   pairs gpu ms   tree gpu ms   tree/pairs cpu  gpu   err "
        "pairs  err tree\n");
    for (const auto& r : j["rows"]) {
        auto cell = [&](const char* k) {
            char buf[32];
            if (!r.contains(k)) return std::string("-");
            if (r[k].contains("skipped"))
                std::snprintf(buf, sizeof buf, "(~%.0fs)", r[k]["estimated_ms"].get<double>() / 1000.0);
            else
                std::snprintf(buf, sizeof buf, "%.2f", r[k]["ms"].get<double>());
            return std::string(buf);
        };
        auto num = [&](const char* k, const char* sub = nullptr) {
            char buf[32] = "-";
            if (sub && r.contains(k) && r[k].contains(sub))
                std::snprintf(buf, sizeof buf, "%.4f", r[k][sub].get<double>());
            if (!sub && r.contains(k)) std::snprintf(buf, sizeof buf, "%.1fx", r[k].get<double>());
            return std::string(buf);
        };
        std::printf("  %8d %14s %13s %14s %13s %16s %6s %10s %9s\n", r["vertices"].get<int>(),
                    cell("pairs cpu").c_str(), cell("tree cpu").c_str(), cell("pairs gpu").c_str(),
                    cell("tree gpu").c_str(), num("tree_speedup_cpu").c_str(),
                    num("tree_speedup_gpu").c_str(), num("mean_abs_error_vs_embree", "pairs cpu").c_str(),
                    num("mean_abs_error_vs_embree", "tree cpu").c_str());
    }
    std::printf("\n  growth exponent (time ~ n^k):");
    for (const auto& [name, g] : j["growth"].items())
        std::printf("  %s %.2f (from 16k: %.2f)", name.c_str(), g["exponent_all"].get<double>(),
                    g["exponent_from_16k"].get<double>());
    std::printf("\n");
}

}  // namespace

int runAoBench(const AoBenchOptions& o) {
    auto context = gpu::HeadlessContext::create(false);
    const ao::Settings defaults;
    std::vector<int> sides;
    for (int side = 8; side * side <= o.maxVertices; side *= 2) sides.push_back(side);

    const Variant variants[] = {{"pairs cpu", ao::Method::Pairs, false, 2.0},
                                {"tree cpu", ao::Method::Tree, false, 1.3},
                                {"pairs gpu", ao::Method::Pairs, true, 2.0},
                                {"tree gpu", ao::Method::Tree, true, 1.3}};
    std::map<std::string, std::pair<double, double>> last;  // variant -> (n, ms) of its last measurement
    std::map<std::string, std::vector<std::pair<double, double>>> points;
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    ao::GpuOcclusion gpuAo;

    for (int side : sides) {
        const int n = side * side;
        Frames frames = makeFrames(side);
        ao::Surfels surfels(frames.rest.positions, frames.rest.indices);
        nlohmann::ordered_json row;
        row["vertices"] = n;
        std::map<std::string, std::vector<float>> results;
        for (const Variant& v : variants) {
            // Skip what would take longer than the budget, from the last size's time and a growth guess.
            if (last.count(v.name)) {
                const auto [pn, pms] = last[v.name];
                const double estimate = pms * std::pow(n / pn, v.exponentGuess) / 1000.0;
                if (estimate > o.budgetSeconds) {
                    row[v.name] = {{"skipped", true}, {"estimated_ms", estimate * 1000.0}};
                    continue;
                }
            }
            ao::Settings st = defaults;
            st.method = v.method;
            ao::Occlusion cpu(st);
            gpuAo.setSettings(st);
            const double ms = timeUpdates(v, frames, surfels, gpuAo, cpu);
            row[v.name] = {{"ms", ms}, {"fps", 1000.0 / ms}};
            last[v.name] = {static_cast<double>(n), ms};
            points[v.name].push_back({static_cast<double>(n), ms});
            // (The errors are taken on one shape, the second frame's: the timing leaves the surfels at
            // whichever frame its iteration count ends on.)
            if (!v.gpu) {
                surfels.update(frames.frame[1]);
                results[v.name] = cpu.compute(surfels);
            }
            log::info("bench ao: " + std::to_string(n) + " vertices, " + v.name + ": " + std::to_string(ms) +
                      " ms");
        }
        for (const char* device : {"cpu", "gpu"}) addSpeedup(row, device);
        // Error against Embree where it is affordable (on the second frame's shape).
        if (n <= o.raytraceMaxVertices) {
            surfels.update(frames.frame[1]);
            const ao::RayTraceResult truth = ao::rayTracedAccessibility(surfels);
            nlohmann::ordered_json err;
            for (const auto& [name, values] : results) err[name] = meanAbs(values, truth.accessibility);
            row["mean_abs_error_vs_embree"] = err;
        }
        rows.push_back(row);
    }

    nlohmann::ordered_json j;
    j["renderer"] = context->renderer();
    j["cpu_threads"] = threadCount();
    j["mesh"] = "torus (ring 1, tube 0.4), side x side vertices, twisted every frame";
    j["settings"] = {{"passes", defaults.passes},
                     {"shadow", ao::toString(defaults.shadow)},
                     {"blend", ao::toString(defaults.blend)},
                     {"opening", defaults.opening},
                     {"blend_band", defaults.blendBand},
                     {"near_distance", defaults.nearDistance},
                     {"leaf_size", defaults.leafSize}};
    j["paper_figure10_fps"] = {{"64", 320}, {"256", 312}, {"1024", 172}};
    j["rows"] = rows;
    j["growth"] = growthOf(points);
    if (o.json) {
        std::printf("%s\n", j.dump(2).c_str());
        return 0;
    }
    printAoTable(j);
    return 0;
}

}  // namespace arlight::bench
