#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "../Commands.h"
#include "../Progress.h"
#include "arlight/ao/GpuOcclusion.h"
#include "arlight/ao/Occlusion.h"
#include "arlight/ao/RayTraced.h"
#include "arlight/core/AtomicFile.h"
#include "arlight/core/Error.h"
#include "arlight/core/Log.h"
#include "arlight/core/Settings.h"
#include "arlight/gpu/Context.h"
#include "arlight/io/MeshIO.h"

namespace arlight::tool {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// Defaults are ao::Settings'.
const ao::Settings DEFAULTS;

struct AoOptions {
    std::string mesh, method = ao::toString(DEFAULTS.method), output, compare;
    std::map<std::string, std::string> surfelSettings;  // ao::settingsSchema() key -> text
    int rays = 0;
    float maxDistance = 0.0f;
    bool gpu = false, json = false;
};

// The names an ao::settingsSchema() choice takes, for a flag's check.
std::vector<std::string> choicesOf(const char* key) {
    return ao::settingsSchema().find(key)->choices;
}
double msSince(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Errors {
    double mean = 0, p95 = 0, max = 0;
};

Errors errorsAgainst(const std::vector<float>& a, const std::vector<float>& truth) {
    std::vector<double> e(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) e[i] = std::abs(static_cast<double>(a[i]) - truth[i]);
    Errors r;
    if (e.empty()) return r;
    for (double v : e) r.mean += v;
    r.mean /= static_cast<double>(e.size());
    std::sort(e.begin(), e.end());
    r.p95 = e[std::min(e.size() - 1,
                       static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(e.size()))) - 1)];
    r.max = e.back();
    return r;
}

// The surfel settings the flags give (ao::settingsSchema(), validated).
ao::Settings surfelSettings(const AoOptions& o) {
    ao::Settings st;
    st.method = ao::parseMethod(o.method);
    for (const auto& [key, text] : o.surfelSettings) {
        try {
            settings::setFromText(ao::settingsSchema().bind(st), key, text);
        } catch (const settings::Invalid& e) {
            fail("--" + key, e.what());
        }
    }
    ao::validate(st);
    return st;
}

// Bunnell's surfels on the GPU or the CPU; the time of one update (after a warm-up on the GPU).
std::vector<float> surfelAccessibility(const ao::Surfels& surfels, const ao::Settings& st, bool onGpu,
                                       double& ms, std::string& device) {
    std::vector<float> perSurfel;
    if (onGpu) {
        auto context = gpu::HeadlessContext::create(false);
        device = context->renderer();
        ao::GpuOcclusion g;
        g.setSettings(st);
        g.compute(surfels);  // warm-up: compiles, builds the layout
        (void)g.read();
        const auto t0 = Clock::now();
        g.compute(surfels);
        perSurfel = g.read();
        ms = msSince(t0);
    } else {
        ao::Occlusion occ(st);
        const auto t0 = Clock::now();
        // Computed on its own thread while this one draws the progress (receivers over all passes).
        std::future<std::vector<float>> result =
            std::async(std::launch::async, [&] { return occ.compute(surfels); });
        const int total = static_cast<int>(std::min<std::size_t>(surfels.size() * st.passes, INT32_MAX));
        Progress progress(total, "receivers");
        while (result.wait_for(std::chrono::milliseconds(100)) != std::future_status::ready)
            progress.advanceTo(static_cast<int>(occ.progress() * total));
        perSurfel = result.get();
        progress.finish();
        ms = msSince(t0);
    }
    return perSurfel;
}

// Checks the output can be written, and is not the mesh, before anything is computed.
void checkOutput(const AoOptions& o) {
    if (o.output.empty()) return;
    refuseInputAsOutput(o.output, std::array{fs::path(o.mesh)});
    const fs::path out = o.output;
    if (out.extension() != ".ply" && out.extension() != ".obj") fail(o.output, "output must be .ply or .obj");
    const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
    if (!fs::is_directory(dir)) fail(o.output, "cannot write: folder '" + dir.string() + "' does not exist");
}

// The values in the file's own vertex order (an OBJ's `v` lines, which the loader reorders and repeats per
// normal and uv): a file vertex takes the value of a loaded vertex made from it (all such share one surfel,
// so one value); one no face uses is null.
nlohmann::json inFileOrder(const io::Mesh& mesh, const std::vector<float>& values) {
    if (mesh.sourceVertex.size() != values.size()) return values;
    std::uint32_t count = 0;
    for (const std::uint32_t v : mesh.sourceVertex) count = std::max(count, v + 1);
    nlohmann::json out = nlohmann::json::array();
    std::vector<float> byFile(count, std::numeric_limits<float>::quiet_NaN());
    for (std::size_t i = 0; i < values.size(); ++i) byFile[mesh.sourceVertex[i]] = values[i];
    for (const float v : byFile) out.push_back(std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v));
    return out;
}

int runAo(const AoOptions& o) {
    checkOutput(o);
    const io::Mesh mesh = io::readMesh(o.mesh);
    const auto tBuild = Clock::now();
    const ao::Surfels surfels(mesh.positions, mesh.indices);
    const double surfelMs = msSince(tBuild);
    ao::RayTraceSettings rt;
    rt.rays = o.rays;
    if (o.maxDistance > 0) rt.maxDistance = o.maxDistance;
    const auto rayTrace = [&](double& ms) {
        const auto t0 = Clock::now();
        ao::RayTraceResult res = ao::rayTracedAccessibility(surfels, rt);
        ms = msSince(t0);
        return res;
    };
    ao::Settings st;
    std::vector<float> perSurfel;
    double ms = 0;
    ao::RayTraceResult rtResult;
    std::string device = "cpu";
    if (o.method == "raytrace") {
        rtResult = rayTrace(ms);
        perSurfel = rtResult.accessibility;
    } else {
        st = surfelSettings(o);
        perSurfel = surfelAccessibility(surfels, st, o.gpu, ms, device);
    }
    const std::vector<float> values = surfels.toVertices(perSurfel);
    nlohmann::ordered_json j;
    j["mesh"] = o.mesh;
    j["vertices"] = mesh.positions.size();
    j["surfels"] = surfels.size();
    j["triangles"] = surfels.triangles().size() / 3;
    j["method"] = o.method;
    if (o.method != "raytrace") {
        j["device"] = device;
        j["passes"] = st.passes;
        j["shadow"] = ao::toString(st.shadow);
        j["blend"] = ao::toString(st.blend);
        j["side"] = ao::toString(st.emitterSide);
        if (st.method == ao::Method::Tree) j["opening"] = st.opening;
    } else {
        j["rays"] = rtResult.totalRays;
        j["maxStandardError"] = rtResult.maxStandardError;
    }
    j["surfelsMs"] = surfelMs;
    j["timeMs"] = ms;
    if (o.compare == "raytrace") {
        double rtMs = 0;
        const ao::RayTraceResult truth = rayTrace(rtMs);
        const Errors e = errorsAgainst(perSurfel, truth.accessibility);
        j["compare"] = {{"reference", "raytrace"},
                        {"meanAbsError", e.mean},
                        {"p95AbsError", e.p95},
                        {"maxAbsError", e.max},
                        {"referenceMs", rtMs},
                        {"referenceRays", truth.totalRays},
                        {"referenceMaxStandardError", truth.maxStandardError}};
        std::fprintf(
            stderr,
            "arlight: %s against Embree (%zu surfels): mean abs error %.4f, 95th percentile %.4f, max %.4f; "
            "%.1f ms (ray tracing %.0f ms)\n",
            o.method.c_str(), surfels.size(), e.mean, e.p95, e.max, ms, rtMs);
    }
    // Standard output: the JSON object (--json), or else the written file's path, or the values alone.
    if (!o.output.empty()) {
        io::writeMeshWithValues(o.output, mesh, values, "accessibility");
        j["output"] = fs::absolute(o.output).string();
    }
    j["order"] = mesh.sourceVertex.size() == values.size() ? "file" : "loader";
    j["accessibility"] = inFileOrder(mesh, values);
    if (o.json)
        std::printf("%s\n", j.dump(2).c_str());
    else if (!o.output.empty())
        std::printf("%s\n", j["output"].get<std::string>().c_str());
    else
        std::printf("%s\n", j["accessibility"].dump().c_str());
    return 0;
}

}  // namespace

Action addAoCommand(CLI::App& app) {
    auto o = std::make_shared<AoOptions>();
    CLI::App* cmd = app.add_subcommand(
        "ao",
        "Per-vertex ambient accessibility of a mesh (1 = open, 0 = fully occluded): Bunnell's surfels,\n"
        "all pairs or the disc tree, on the CPU or the GPU, or ray traced with Embree. Prints a JSON\n"
        "array in the file's own vertex order (an OBJ's `v` lines; null for one no face uses); --json: an\n"
        "object with the settings, timings and that array; -o writes the mesh with it as vertex colour.");
    cmd->add_option("mesh", o->mesh, "Mesh file: OBJ, glTF, GLB")->required();
    std::vector<std::string> methods = choicesOf("method");
    methods.push_back("raytrace");
    cmd->add_option("--method", o->method, "pairs, tree or raytrace")
        ->check(CLI::IsMember(methods))
        ->capture_default_str();
    // The surfel settings, as ao::settingsSchema() declares them (docs: scene key ao.<name>).
    const ao::Settings defaults;
    for (const auto& [flag, key] :
         std::vector<std::pair<std::string, std::string>>{{"--passes", "passes"},
                                                          {"--shadow", "shadow"},
                                                          {"--blend", "blend"},
                                                          {"--side", "side"},
                                                          {"--opening", "opening"},
                                                          {"--near", "nearDistance"}}) {
        const settings::Field& f = *ao::settingsSchema().find(key);
        const std::string k = key;
        cmd->add_option_function<std::string>(
            flag, [o, k](const std::string& v) { o->surfelSettings[k] = v; },
            f.doc + " (default " + f.show(&defaults) + ")");
    }
    cmd->add_flag("--gpu", o->gpu, "Run the surfel method on the GPU (OpenGL compute)");
    cmd->add_option("--rays", o->rays,
                    "Ray tracing: rays per vertex (default: adaptive, standard error below 0.005)")
        ->check(CLI::Range(1, 1 << 24));
    cmd->add_option("--max-distance", o->maxDistance,
                    "Ray tracing: occluders farther than this (mesh units) do not count")
        ->check(CLI::Range(0.0f, 1e30f));
    cmd->add_option("--compare", o->compare,
                    "Also ray trace and report the error of the chosen method against it")
        ->check(CLI::IsMember({"raytrace"}));
    cmd->add_flag("--json", o->json, "Print a JSON object with the settings, timings, errors and the values");
    cmd->add_option("-o,--output", o->output,
                    "Write the mesh with accessibility as vertex colour: .ply or .obj");
    return [o]() { return runAo(*o); };
}

}  // namespace arlight::tool
