// `arlight probe bake`: what the renderer lights with, baked into a folder.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "../../Commands.h"
#include "../../LightJson.h"
#include "../../Progress.h"
#include "arlight/core/Error.h"
#include "arlight/envmap/EnvMap.h"
#include "arlight/envmap/Prefilter.h"
#include "arlight/io/ImageIO.h"
#include "arlight/sh/Interchange.h"
#include "arlight/sh/Irradiance.h"
#include "arlight/sh/Lights.h"
#include "arlight/sh/Projection.h"

namespace arlight::tool {

namespace {
struct BakeOptions {
    std::string env, output, lights = "auto", arcore;
    int size = 128, levels = 6, samples = 128, diemWidth = 128, width = 256;
};

// The prefiltered chain, one file per level and face, into `dir`; returns the index's entries.
nlohmann::ordered_json writeSpecularChain(const envmap::PrefilteredCube& cube,
                                          const std::filesystem::path& dir, Progress& progress) {
    nlohmann::ordered_json levels = nlohmann::ordered_json::array();
    for (std::size_t l = 0; l < cube.levels.size(); ++l) {
        const std::string pattern = "specular_" + std::to_string(l) + "_{face}.exr";
        for (int f = 0; f < 6; ++f) {
            const ImageRGB& face = cube.levels[l][static_cast<std::size_t>(f)];
            ImageRGBA rgba(face.width(), face.height());
            for (std::size_t k = 0; k < rgba.size(); ++k) rgba.data()[k] = glm::vec4(face.data()[k], 1.0f);
            std::string name = pattern;
            name.replace(name.find("{face}"), 6,
                         std::string(envmap::cubeFaceTag(static_cast<envmap::CubeFace>(f))));
            io::writeImage(dir / name, rgba, io::ExrPixelType::Half);
            progress.step();
        }
        levels.push_back({{"files", pattern},
                          {"roughness", cube.roughnessOf(static_cast<int>(l))},
                          {"size", cube.levels[l][0].width()}});
    }
    return levels;
}

// Bakes what the renderer lights with into `dir`: written in a scratch folder beside it, then moved in,
// so a failure leaves `dir` as it was.
void bakeProbe(const envmap::EnvMap& env, const BakeOptions& o) {
    namespace fs = std::filesystem;
    const fs::path dir = o.output;
    if (fs::exists(dir) && !fs::is_directory(dir)) fail(dir.string(), "exists and is not a folder");
    const fs::path parent = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
    if (!fs::is_directory(parent))
        fail(dir.string(), "cannot write: folder '" + parent.string() + "' does not exist");
    const fs::path scratch = parent / (dir.filename().string() + ".partial");
    fs::remove_all(scratch);
    fs::create_directories(scratch);
    try {
        // The steps: the lights, the irradiance map, the prefiltered chain, each of its files, the index.
        Progress progress(3 + 6 * o.levels + 1, "steps");
        const sh::LightExtraction x = sh::extractLights(env, sh::parseLights(o.lights));
        progress.step();
        const sh::ShCoeffs L = sh::withCapMismatch(sh::projectExact(x.residual), x.capMismatch),
                           E = sh::convolveCosine(L);
        // The diffuse irradiance the renderer uses at every normal (the residual's SH9 and band 4 + the
        // lights' caps).
        const sh::Irradiance residual = sh::residualIrradiance(x);
        const glm::ivec2 dims = envmap::imageSizeFor(envmap::Projection::LatLong, o.diemWidth);
        ImageRGBA diem(dims.x, dims.y);
        const envmap::EnvMap grid(ImageRGB(dims.x, dims.y), envmap::Projection::LatLong);
        for (int y = 0; y < dims.y; ++y)
            for (int xx = 0; xx < dims.x; ++xx) {
                glm::vec3 d;
                grid.texelDirection(xx, y, d);
                diem.at(xx, y) = glm::vec4(sh::irradianceWithLights(residual, x.lights, d), 1.0f);
            }
        io::writeImage(scratch / "irradiance.exr", diem, io::ExrPixelType::Float);
        progress.step();
        // The prefiltered specular chain of the residual, one file per level and face.
        const envmap::PrefilteredCube cube = envmap::prefilterGgx(x.residual, o.size, o.levels, o.samples);
        progress.step();
        const nlohmann::ordered_json levels = writeSpecularChain(cube, scratch, progress);
        nlohmann::ordered_json j;
        j["source"] = o.env;
        j["conventions"] =
            "docs/conventions.md: world axes +Y up; cube faces px nx py ny pz nz as seen from inside; SH "
            "index l(l+1)+m";
        j["irradiance_map"] = {
            {"file", "irradiance.exr"},
            {"projection", "latlong"},
            {"meaning",
             "diffuse irradiance E(n) at each normal: the residual's SH9 and band 4 plus the lights' caps"}};
        j["specular"] = {
            {"levels", levels},
            {"meaning",
             "GGX-prefiltered residual (split sum); level l has perceptual roughness l / (levels - 1)"}};
        auto coeffs = [](const sh::ShCoeffs& c) {
            nlohmann::json a = nlohmann::json::array();
            for (const glm::vec3& v : c) a.push_back({v.r, v.g, v.b});
            return a;
        };
        j["sh"] = {{"radiance", coeffs(L)},
                   {"irradiance", coeffs(E)},
                   {"irradiance_band4", coeffs(residual.band4.c)},
                   {"arcore", sh::toArcore(L)},
                   {"of", x.lights.empty() ? "the probe" : "the residual (lights removed)"}};
        j["lights"] = nlohmann::ordered_json::array();
        for (const sh::Light& l : x.lights) j["lights"].push_back(lightJson(l));
        const std::string text = j.dump(2) + "\n";
        std::ofstream(scratch / "probe.json") << text;
        progress.step();
        fs::create_directories(dir);
        for (const fs::directory_entry& e : fs::directory_iterator(scratch))
            fs::rename(e.path(), dir / e.path().filename());
        fs::remove_all(scratch);
    } catch (...) {
        std::error_code ec;
        fs::remove_all(scratch, ec);
        throw;
    }
}

}  // namespace

Action addProbeBakeCommand(CLI::App& probe) {
    auto bo = std::make_shared<BakeOptions>();
    CLI::App* bake = probe.add_subcommand(
        "bake",
        "Bake what the renderer lights with into a folder: irradiance.exr (the diffuse irradiance map,\n"
        "lat-long), specular_<level>_<face>.exr (the GGX-prefiltered cube chain of the residual),\n"
        "probe.json (SH coefficients, also in ARCore's layout, the lights, and what each file is)");
    bake->add_option("env", bo->env, "Environment file")->required();
    bake->add_option("-o,--output", bo->output, "Output folder (created; its files are replaced)")
        ->required();
    bake->add_option("--lights", bo->lights, "Lights extracted from the probe: off, auto, or at most N")
        ->capture_default_str();
    bake->add_option("--size", bo->size, "Face side of the specular level 0 (power of two)")
        ->check(CLI::Range(4, 4096))
        ->capture_default_str();
    bake->add_option("--levels", bo->levels, "Specular mip levels")
        ->check(CLI::Range(1, 13))
        ->capture_default_str();
    bake->add_option("--samples", bo->samples, "GGX samples per texel")
        ->check(CLI::Range(1, 4096))
        ->capture_default_str();
    bake->add_option("--diem-width", bo->diemWidth, "Width of the irradiance map (lat-long)")
        ->check(CLI::Range(8, 4096))
        ->capture_default_str();
    return [bo]() {
        if ((bo->size & (bo->size - 1)) != 0)
            throw Error("--size: must be a power of two (got " + std::to_string(bo->size) + ")");
        if (bo->levels > 1 + static_cast<int>(std::log2(bo->size)))
            throw Error("--levels: at most log2(size) + 1 for size " + std::to_string(bo->size));
        sh::parseLights(bo->lights);
        bakeProbe(envmap::loadEnvMap(bo->env), *bo);
        std::printf("%s\n", bo->output.c_str());
        return 0;
    };
}

}  // namespace arlight::tool
