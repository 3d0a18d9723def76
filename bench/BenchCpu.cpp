// CPU benchmarks of the per-frame numeric paths (Google Benchmark). The GPU frame is `arlight bench ibl`,
// the AO scaling table `arlight bench ao`.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "arlight/ao/Occlusion.h"
#include "arlight/ao/Surfels.h"
#include "arlight/envmap/EnvMap.h"
#include "arlight/io/Shapes.h"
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

BENCHMARK_MAIN();
