// CPU benchmarks of the per-frame numeric paths (Google Benchmark). The GPU frame is `arlight bench ibl`,
// the AO scaling table `arlight bench ao`.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "arlight/ao/Interreflection.h"
#include "arlight/ao/Occlusion.h"
#include "arlight/ao/Surfels.h"
#include "arlight/envmap/EnvMap.h"
#include "arlight/io/MeshIO.h"
#include "arlight/io/Shapes.h"
#include "arlight/sh/Band4.h"
#include "arlight/sh/Projection.h"

using namespace arlight;

namespace {
const envmap::EnvMap& probe(int width) {
    static const envmap::EnvMap base =
        envmap::loadEnvMap(std::filesystem::path(ARLIGHT_ASSET_DIR) / "hdri" / "park.exr");
    static const envmap::EnvMap big = base.convert(envmap::Projection::LatLong, 2048);
    return width == 512 ? base : big;
}
}  // namespace

static void BM_ShProjectExact(benchmark::State& state) {
    const envmap::EnvMap& env = probe(static_cast<int>(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(sh::projectExact(env));
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(env.width()) * env.height());
}
BENCHMARK(BM_ShProjectExact)->Arg(512)->Arg(2048)->Unit(benchmark::kMillisecond);

// Band 4 (sh/Band4.h), projected on the CPU with each new probe, against the nine coefficients above.
static void BM_ShProjectBand4(benchmark::State& state) {
    const envmap::EnvMap& env = probe(static_cast<int>(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(sh::projectBand4(env));
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(env.width()) * env.height());
}
BENCHMARK(BM_ShProjectBand4)->Arg(512)->Arg(2048)->Unit(benchmark::kMillisecond);

static void BM_ShProjectUniform(benchmark::State& state) {
    const envmap::EnvMap& env = probe(512);
    const int n = static_cast<int>(state.range(0));
    for (auto _ : state) benchmark::DoNotOptimize(sh::projectUniform(env, n));
    state.SetItemsProcessed(state.iterations() * n * n);
}
BENCHMARK(BM_ShProjectUniform)->Arg(8)->Arg(32)->Arg(128)->Unit(benchmark::kMicrosecond);

// One full AO update (surfel update, refit, default passes and shadow model) of a torus of n = side^2
// vertices, all pairs against the tree: the ratio shows the tree's advantage growing with n.
static void aoUpdate(benchmark::State& state, ao::Method method) {
    const int side = static_cast<int>(state.range(0));
    const io::Mesh torus = io::torus(1.0f, 0.4f, side, side);
    ao::Surfels surfels(torus.positions, torus.indices);
    ao::Settings st;
    st.method = method;
    ao::Occlusion occ(st);
    occ.compute(surfels);
    for (auto _ : state) {
        surfels.update(torus.positions);
        benchmark::DoNotOptimize(occ.compute(surfels).data());
    }
    state.counters["vertices"] = side * side;
}
static void BM_AoPairs(benchmark::State& state) {
    aoUpdate(state, ao::Method::Pairs);
}
static void BM_AoTree(benchmark::State& state) {
    aoUpdate(state, ao::Method::Tree);
}
BENCHMARK(BM_AoPairs)->Arg(32)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AoTree)->Arg(32)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond);

// The AO update of Suzanne deforming (7,503 vertices; issue 20's target: 20 ms on 2 cores), alone
// (bounces 0) and with two bounces of interreflection whose gather replays the AO's recorded walk (replay 1,
// as the renderer does) or walks the tree again (replay 0: the same result, the cost before the
// recording).
static void BM_AoSuzanne(benchmark::State& state) {
    const int bounces = static_cast<int>(state.range(0));
    const bool replay = state.range(1) != 0;
    const io::Mesh mesh = io::readMesh(std::filesystem::path(ARLIGHT_ASSET_DIR) / "models" / "suzanne.obj");
    ao::Surfels surfels(mesh.positions, mesh.indices);
    ao::Occlusion occ;
    occ.compute(surfels);
    std::vector<glm::vec3> direct(surfels.size()), albedo(surfels.size(), glm::vec3(0.8f));
    for (std::size_t i = 0; i < surfels.size(); ++i) direct[i] = glm::vec3(1.0f + 0.8f * surfels.normal(i).y);
    ao::InterreflectionSettings st;
    st.bounces = std::max(bounces, 1);
    for (auto _ : state) {
        surfels.update(mesh.positions);
        const std::vector<float>& acc = occ.compute(surfels);
        if (bounces > 0)
            benchmark::DoNotOptimize(ao::bounceIrradiance(surfels, occ.tree(), acc, direct, albedo, st,
                                                          replay ? &occ.interactions() : nullptr)
                                         .data());
    }
    state.counters["vertices"] = static_cast<double>(mesh.positions.size());
}
BENCHMARK(BM_AoSuzanne)
    ->ArgNames({"bounces", "replay"})
    ->Args({0, 1})
    ->Args({2, 0})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond);

// The interreflection (one bounce of a sky brighter above, albedo 0.8) on the AO's tree of the same torus:
// against BM_AoTree of the same size, what the bounce adds to a deforming mesh's frame.
static void BM_Interreflection(benchmark::State& state) {
    const int side = static_cast<int>(state.range(0));
    const io::Mesh torus = io::torus(1.0f, 0.4f, side, side);
    const ao::Surfels surfels(torus.positions, torus.indices);
    ao::Occlusion occ;
    const std::vector<float> acc = occ.compute(surfels);
    std::vector<glm::vec3> direct(surfels.size()), albedo(surfels.size(), glm::vec3(0.8f));
    for (std::size_t i = 0; i < surfels.size(); ++i)
        direct[i] = acc[i] * glm::vec3(1.0f + 0.8f * surfels.normal(i).y);
    for (auto _ : state)
        benchmark::DoNotOptimize(ao::bounceIrradiance(surfels, occ.tree(), acc, direct, albedo).data());
    state.counters["vertices"] = side * side;
}
BENCHMARK(BM_Interreflection)->Arg(32)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond);

// ---- Loading a large glTF ----

namespace {
// A GLB of a torus of about a million triangles (positions, normals, uvs, 32-bit indices), written once to
// the temporary folder; `normalMap` adds a material with a 1x1 normal texture and no TANGENT, so that the
// load generates MikkTSpace tangents. Returns the path and the decoded size of its geometry in bytes.
std::pair<std::filesystem::path, std::size_t> millionTriangleGlb(bool normalMap) {
    const io::Mesh torus = io::torus(1.0f, 0.4f, 708, 708);  // 2 * 708^2 = 1,002,528 triangles
    std::string bin;
    const auto put = [&](const void* data, std::size_t n) { bin.append(static_cast<const char*>(data), n); };
    put(torus.positions.data(), torus.positions.size() * 12);
    put(torus.normals.data(), torus.normals.size() * 12);
    put(torus.uvs.data(), torus.uvs.size() * 8);
    put(torus.indices.data(), torus.indices.size() * 4);
    const std::size_t n = torus.positions.size(), p = n * 12, u = n * 8, i = torus.indices.size() * 4;
    nlohmann::json j = {
        {"asset", {{"version", "2.0"}}}, {"scenes", {{{"nodes", {0}}}}}, {"nodes", {{{"mesh", 0}}}}};
    nlohmann::json prim = {{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}},
                           {"indices", 3}};
    if (normalMap) {
        // A 1x1 PNG of (128, 128, 255): a flat normal map.
        static const unsigned char png[] = {
            0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48,
            0x44, 0x52, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x02, 0x00, 0x00,
            0x00, 0x90, 0x77, 0x53, 0xde, 0x00, 0x00, 0x00, 0x0c, 0x49, 0x44, 0x41, 0x54, 0x08,
            0xd7, 0x63, 0x68, 0x68, 0xf8, 0x0f, 0x00, 0x02, 0x83, 0x01, 0x80, 0xdc, 0x36, 0x23,
            0x6b, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
        j["images"] = {{{"bufferView", 4}, {"mimeType", "image/png"}}};
        j["textures"] = {{{"source", 0}}};
        j["materials"] = {{{"normalTexture", {{"index", 0}}}}};
        prim["material"] = 0;
        put(png, sizeof png);
    }
    j["meshes"] = {{{"primitives", {prim}}}};
    j["buffers"] = {{{"byteLength", bin.size()}}};
    j["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", p}},
                        {{"buffer", 0}, {"byteOffset", p}, {"byteLength", p}},
                        {{"buffer", 0}, {"byteOffset", 2 * p}, {"byteLength", u}},
                        {{"buffer", 0}, {"byteOffset", 2 * p + u}, {"byteLength", i}}};
    if (normalMap)
        j["bufferViews"].push_back(
            {{"buffer", 0}, {"byteOffset", 2 * p + u + i}, {"byteLength", bin.size() - (2 * p + u + i)}});
    j["accessors"] = {
        {{"bufferView", 0},
         {"componentType", 5126},
         {"count", n},
         {"type", "VEC3"},
         {"min", {-1.4, -0.4, -1.4}},
         {"max", {1.4, 0.4, 1.4}}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}},
        {{"bufferView", 2}, {"componentType", 5126}, {"count", n}, {"type", "VEC2"}},
        {{"bufferView", 3}, {"componentType", 5125}, {"count", torus.indices.size()}, {"type", "SCALAR"}}};
    std::string json = j.dump();
    while (json.size() % 4) json.push_back(' ');
    while (bin.size() % 4) bin.push_back('\0');
    const std::filesystem::path path =
        std::filesystem::temp_directory_path() /
        (normalMap ? "arlight-bench-1m-normalmap.glb" : "arlight-bench-1m.glb");
    std::ofstream out(path, std::ios::binary);
    const auto u32 = [&](std::uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
    u32(0x46546C67u), u32(2), u32(static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
    u32(static_cast<std::uint32_t>(json.size())), u32(0x4E4F534Au);
    out.write(json.data(), static_cast<std::streamsize>(json.size()));
    u32(static_cast<std::uint32_t>(bin.size())), u32(0x004E4942u);
    out.write(bin.data(), static_cast<std::streamsize>(bin.size()));
    return {path, 2 * p + u + i};
}

// The process's resident set now and its peak since resetPeak() (/proc/self/status VmRSS, VmHWM), bytes.
std::size_t procStatus(const char* key) {
    std::ifstream in("/proc/self/status");
    for (std::string line; std::getline(in, line);)
        if (line.rfind(key, 0) == 0) return std::stoull(line.substr(std::strlen(key))) * 1024;
    return 0;
}
void resetPeak() {
    malloc_trim(0);
    std::ofstream("/proc/self/clear_refs") << "5";  // resets VmHWM to the current VmRSS (Linux 4.0+)
}
}  // namespace

// io::readMesh of a 1M-triangle GLB (2 cores: the loader is single-threaded): the time per load, and the
// load's peak memory above what the process held before, against the geometry's decoded size.
static void loadGltf(benchmark::State& state, bool normalMap) {
    const auto [path, decoded] = millionTriangleGlb(normalMap);
    double peak = 0.0;
    for (auto _ : state) {
        state.PauseTiming();
        resetPeak();
        const std::size_t before = procStatus("VmRSS:");
        state.ResumeTiming();
        {
            const io::Mesh m = io::readMesh(path);
            benchmark::DoNotOptimize(m.indices.data());
        }
        state.PauseTiming();
        peak = std::max(peak, static_cast<double>(procStatus("VmHWM:") - before));
        state.ResumeTiming();
    }
    state.counters["triangles"] = 1002528;
    state.counters["decoded_MB"] = static_cast<double>(decoded) / 1e6;
    state.counters["peak_MB"] = peak / 1e6;
    state.counters["peak_over_decoded"] = peak / static_cast<double>(decoded);
    std::filesystem::remove(path);
}
static void BM_LoadGltf1M(benchmark::State& state) {
    loadGltf(state, false);
}
static void BM_LoadGltf1MNormalMapped(benchmark::State& state) {
    loadGltf(state, true);
}
BENCHMARK(BM_LoadGltf1M)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_LoadGltf1MNormalMapped)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
