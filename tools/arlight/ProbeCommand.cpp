#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "Commands.h"
#include "LightJson.h"
#include "arlight/capture/Brackets.h"
#include "arlight/capture/MirrorBall.h"
#include "arlight/core/Error.h"
#include "arlight/core/Math.h"
#include "arlight/envmap/EnvMap.h"
#include "arlight/envmap/Prefilter.h"
#include "arlight/io/ImageIO.h"
#include "arlight/io/JsonFile.h"
#include "arlight/sh/Interchange.h"
#include "arlight/sh/Irradiance.h"
#include "arlight/sh/Lights.h"
#include "arlight/sh/Projection.h"

namespace arlight::tool {

namespace {
struct ConvertOptions {
    std::string input, output, to, from = "auto";
    int size = 0;
};

struct MergeOptions {
    std::vector<std::string> images;
    std::vector<double> times;
    std::string output, responseIn, responseOut;
    bool align = false;
    int samples = 70;
    float lambda = 10.0f;
};

struct UnwrapOptions {
    std::vector<std::string> balls, circles;
    std::vector<double> yaws;
    bool detect = false;
    std::string output, to = "latlong";
    int size = 0;
    double cameraCap = 15.0, rimLimit = 170.0;
};

struct BakeOptions {
    std::string env, output, lights = "auto", arcore;
    int size = 128, levels = 6, samples = 128, diemWidth = 128, width = 256;
};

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
        const sh::LightExtraction x = sh::extractLights(env, sh::parseLights(o.lights));
        const sh::ShCoeffs L = sh::projectExact(x.residual), E = sh::convolveCosine(L);
        // The diffuse irradiance the renderer uses at every normal (residual SH9 + the lights' caps).
        const glm::ivec2 dims = envmap::imageSizeFor(envmap::Projection::LatLong, o.diemWidth);
        ImageRGBA diem(dims.x, dims.y);
        const envmap::EnvMap grid(ImageRGB(dims.x, dims.y), envmap::Projection::LatLong);
        for (int y = 0; y < dims.y; ++y)
            for (int xx = 0; xx < dims.x; ++xx) {
                glm::vec3 d;
                grid.texelDirection(xx, y, d);
                diem.at(xx, y) = glm::vec4(sh::irradianceWithLights(E, x.lights, d), 1.0f);
            }
        io::writeImage(scratch / "irradiance.exr", diem, io::ExrPixelType::Float);
        // The prefiltered specular chain of the residual, one file per level and face.
        const envmap::PrefilteredCube cube = envmap::prefilterGgx(x.residual, o.size, o.levels, o.samples);
        nlohmann::ordered_json levels = nlohmann::ordered_json::array();
        for (std::size_t l = 0; l < cube.levels.size(); ++l) {
            const std::string pattern = "specular_" + std::to_string(l) + "_{face}.exr";
            for (int f = 0; f < 6; ++f) {
                const ImageRGB& face = cube.levels[l][static_cast<std::size_t>(f)];
                ImageRGBA rgba(face.width(), face.height());
                for (std::size_t k = 0; k < rgba.size(); ++k)
                    rgba.data()[k] = glm::vec4(face.data()[k], 1.0f);
                std::string name = pattern;
                name.replace(name.find("{face}"), 6,
                             std::string(envmap::cubeFaceTag(static_cast<envmap::CubeFace>(f))));
                io::writeImage(scratch / name, rgba, io::ExrPixelType::Half);
            }
            levels.push_back({{"files", pattern},
                              {"roughness", cube.roughnessOf(static_cast<int>(l))},
                              {"size", cube.levels[l][0].width()}});
        }
        nlohmann::ordered_json j;
        j["source"] = o.env;
        j["conventions"] =
            "docs/conventions.md: world axes +Y up; cube faces px nx py ny pz nz as seen from inside; SH "
            "index l(l+1)+m";
        j["irradiance_map"] = {
            {"file", "irradiance.exr"},
            {"projection", "latlong"},
            {"meaning", "diffuse irradiance E(n) at each normal: SH9 of the residual plus the lights' caps"}};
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
                   {"arcore", sh::toArcore(L)},
                   {"of", x.lights.empty() ? "the probe" : "the residual (lights removed)"}};
        j["lights"] = nlohmann::ordered_json::array();
        for (const sh::Light& l : x.lights) j["lights"].push_back(lightJson(l));
        const std::string text = j.dump(2) + "\n";
        std::ofstream(scratch / "probe.json") << text;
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

struct LightsOptions {
    std::string env, projection = "auto", lights = "auto", normals;
    bool json = false;
};

// Reads [[x, y, z], ...] (each normalised); throws Error naming the file.
std::vector<glm::vec3> readNormals(const std::string& path) {
    const nlohmann::json j = io::readJsonFile(path);
    if (!j.is_array()) throw Error(path + ": expected a JSON array of [x, y, z] normals");
    std::vector<glm::vec3> out;
    for (std::size_t i = 0; i < j.size(); ++i) {
        const nlohmann::json& v = j[i];
        if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
            throw Error(path + ": entry " + std::to_string(i) + " is not an [x, y, z] array of numbers");
        const glm::vec3 n(v[0].get<float>(), v[1].get<float>(), v[2].get<float>());
        const float len = glm::length(n);
        if (!(len > 0.0f) || !std::isfinite(len))
            throw Error(path + ": entry " + std::to_string(i) + " has no direction (zero or not finite)");
        out.push_back(n / len);
    }
    return out;
}
}  // namespace

Action addProbeCommand(CLI::App& app) {
    auto o = std::make_shared<ConvertOptions>();
    CLI::App* probe = app.add_subcommand("probe", "Light probe tools");
    probe->require_subcommand(1);
    CLI::App* convert =
        probe->add_subcommand("convert",
                              "Convert an environment between projections.\n"
                              "A path with {face} is six cube face files (px nx py ny pz nz).");
    convert->add_option("input", o->input, "Input environment (EXR, HDR, PNG, JPEG, or a {face} pattern)")
        ->required();
    convert
        ->add_option("output", o->output, "Output file (EXR, HDR or PNG by extension, or a {face} pattern)")
        ->required();
    convert
        ->add_option("--to", o->to,
                     "Target projection: latlong, mirrorball, angular, cross (= hcross), hcross, vcross")
        ->required();
    convert
        ->add_option("--from", o->from,
                     "Input projection (default: from the aspect ratio; 1:1 means mirror ball)")
        ->capture_default_str();
    convert
        ->add_option(
            "--size", o->size,
            "Width (lat-long), side (mirror ball, angular) or face side (cross); default keeps the detail")
        ->check(CLI::Range(1, 16384));

    auto lo = std::make_shared<LightsOptions>();
    CLI::App* lights = probe->add_subcommand(
        "lights",
        "List the probe's small bright sources (sun, lamps, windows) as lights:\n"
        "direction (world axes, +Y up), solid angle, radiance and power (docs/lights.md)");
    lights->add_option("env", lo->env, "Environment file")->required();
    lights
        ->add_option("--projection", lo->projection,
                     "Projection of the file: auto, latlong, mirrorball, angular, hcross, vcross")
        ->capture_default_str();
    lights->add_option("--lights", lo->lights, "off, auto, or at most N lights")->capture_default_str();
    lights->add_flag("--json", lo->json, "Print JSON");
    CLI::App* irr = probe->add_subcommand(
        "irradiance",
        "Print, as JSON, the diffuse irradiance (RGB) the renderer uses at each normal of a list:\n"
        "SH9 of the residual probe plus each light's cap (world axes, +Y up)");
    irr->add_option("env", lo->env, "Environment file")->required();
    irr->add_option("--projection", lo->projection,
                    "Projection of the file: auto, latlong, mirrorball, angular, hcross, vcross")
        ->capture_default_str();
    irr->add_option("--lights", lo->lights,
                    "off (nine coefficients of the whole probe), auto, or at most N lights")
        ->capture_default_str();
    irr->add_option("--normals", lo->normals, "JSON file: [[x, y, z], ...]")->required();

    auto mo = std::make_shared<MergeOptions>();
    CLI::App* merge = probe->add_subcommand(
        "merge",
        "Merge bracketed LDR photographs (JPEG, PNG, TIFF) into one HDR image (Debevec & Malik,\n"
        "OpenCV photo module): the camera response is recovered from the brackets, or read\n"
        "with --response; exposure times come from EXIF (ExposureTime) unless given");
    merge->add_option("images", mo->images, "Bracketed photographs of one static scene, any order")
        ->required()
        ->expected(2, 64);
    merge
        ->add_option("--times", mo->times,
                     "Exposure time of each image in seconds, in the same order (default: EXIF)")
        ->expected(2, 64);
    merge->add_option("-o,--output", mo->output, "Output HDR image (.exr or .hdr)")->required();
    merge->add_flag("--align", mo->align,
                    "Align the images to the first (median threshold bitmaps) before merging");
    merge->add_option("--response", mo->responseIn,
                      "Use this response curve (JSON from --save-response) instead of recovering one");
    merge->add_option("--save-response", mo->responseOut,
                      "Write the response curve used (JSON), to reuse with --response");
    merge->add_option("--samples", mo->samples, "Pixel locations for the response recovery")
        ->check(CLI::Range(2, 10000))
        ->capture_default_str();
    merge->add_option("--lambda", mo->lambda, "Smoothness of the recovered response")
        ->check(CLI::Range(1e-3f, 1e4f))
        ->capture_default_str();

    auto uo = std::make_shared<UnwrapOptions>();
    CLI::App* unwrap = probe->add_subcommand(
        "unwrap",
        "Unwrap photographs of a mirror ball into an environment. The ball is cropped at --circle\n"
        "(or found with --detect: a Hough circle, refined); several balls shot from cameras turned\n"
        "about the vertical (--yaw) merge into one environment, each direction weighted by how well\n"
        "a ball samples it, so one ball's rim and camera reflection come from another. The output's\n"
        "alpha is that confidence (0: no ball saw the direction well). docs/probes.md");
    unwrap->add_option("balls", uo->balls, "Ball photographs (EXR, HDR, PNG, JPEG), one or more")
        ->required()
        ->expected(1, 16);
    unwrap
        ->add_option("--circle", uo->circles,
                     "Ball outline CX,CY,R in pixels (x right, y down), one per photograph")
        ->expected(1, 16);
    unwrap->add_flag("--detect", uo->detect, "Find each ball's outline instead");
    unwrap
        ->add_option("--yaw", uo->yaws,
                     "Degrees each photograph's camera stood turned about +Y (from +Z toward +X); default 0, "
                     "90, 180, ...")
        ->expected(1, 16);
    unwrap
        ->add_option("-o,--output", uo->output,
                     "Output environment (.exr keeps the confidence as alpha; .hdr, .png)")
        ->required();
    unwrap->add_option("--to", uo->to, "Output projection: latlong or cross")
        ->check(CLI::IsMember({"latlong", "cross"}))
        ->capture_default_str();
    unwrap
        ->add_option("--size", uo->size, "Lat-long width or cross face side (default: from the ball's size)")
        ->check(CLI::Range(4, 16384));
    unwrap
        ->add_option("--camera-cap", uo->cameraCap,
                     "Degrees around each camera's direction not trusted (its reflection)")
        ->check(CLI::Range(0.0, 90.0))
        ->capture_default_str();
    unwrap
        ->add_option("--rim", uo->rimLimit,
                     "Degrees from each camera's direction beyond which the rim is not trusted")
        ->check(CLI::Range(90.0, 180.0))
        ->capture_default_str();

    auto bo = std::make_shared<BakeOptions>();
    CLI::App* bake = probe->add_subcommand(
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
    CLI::App* fromArcore = probe->add_subcommand(
        "from-arcore",
        "Make an environment from SH lighting in ARCore's convention (27 numbers: a JSON array,\n"
        "or an object with an \"arcore\" key, as arlight sh writes): the radiance the nine\n"
        "coefficients describe, clamped at 0, as a lat-long image");
    fromArcore->add_option("sh", bo->arcore, "JSON file with ARCore's 27 numbers")->required();
    fromArcore->add_option("-o,--output", bo->output, "Output environment (.exr, .hdr)")->required();
    fromArcore->add_option("--width", bo->width, "Lat-long width")
        ->check(CLI::Range(8, 8192))
        ->capture_default_str();

    return [o, lo, mo, uo, bo, lights, irr, merge, unwrap, bake, fromArcore]() {
        if (bake->parsed()) {
            if ((bo->size & (bo->size - 1)) != 0)
                throw Error("--size: must be a power of two (got " + std::to_string(bo->size) + ")");
            if (bo->levels > 1 + static_cast<int>(std::log2(bo->size)))
                throw Error("--levels: at most log2(size) + 1 for size " + std::to_string(bo->size));
            sh::parseLights(bo->lights);
            bakeProbe(envmap::loadEnvMap(bo->env), *bo);
            std::printf("%s\n", bo->output.c_str());
            return 0;
        }
        if (fromArcore->parsed()) {
            const std::string ext = std::filesystem::path(bo->output).extension().string();
            if (ext != ".exr" && ext != ".hdr") fail(bo->output, "output must be .exr or .hdr");
            const sh::ShCoeffs L = sh::readArcoreFile(bo->arcore);
            envmap::saveEnvMap(bo->output,
                               sh::evaluateMap(L, envmap::Projection::LatLong, bo->width + bo->width % 2));
            std::printf("%s\n", bo->output.c_str());
            return 0;
        }
        if (unwrap->parsed()) {
            if (uo->detect == !uo->circles.empty())
                throw Error("--circle or --detect: give one circle per photograph, or --detect");
            if (!uo->circles.empty() && uo->circles.size() != uo->balls.size())
                throw Error("--circle: " + std::to_string(uo->circles.size()) + " circles for " +
                            std::to_string(uo->balls.size()) + " photographs");
            if (!uo->yaws.empty() && uo->yaws.size() != uo->balls.size())
                throw Error("--yaw: " + std::to_string(uo->yaws.size()) + " angles for " +
                            std::to_string(uo->balls.size()) + " photographs");
            const std::filesystem::path out = uo->output;
            const std::string ext = out.extension().string();
            if (ext != ".exr" && ext != ".hdr" && ext != ".png")
                fail(uo->output, "output must be .exr, .hdr or .png");
            std::vector<capture::BallView> views;
            double largest = 0.0;
            for (std::size_t i = 0; i < uo->balls.size(); ++i) {
                const ImageRGBA rgba = io::readImage(uo->balls[i]);
                ImageRGB photo(rgba.width(), rgba.height());
                for (std::size_t k = 0; k < photo.size(); ++k) photo.data()[k] = glm::vec3(rgba.data()[k]);
                capture::Circle circle;
                try {
                    circle = uo->detect ? capture::detectBall(photo)
                                        : capture::parseCircle(uo->circles[i], "--circle");
                    views.push_back(
                        {capture::cropBall(photo, circle),
                         static_cast<float>((uo->yaws.empty() ? 360.0 * i / uo->balls.size() : uo->yaws[i]) *
                                            PI / 180.0)});
                } catch (const Error& e) {
                    fail(uo->balls[i], e.what());
                }
                if (uo->detect)
                    std::fprintf(stderr, "arlight: %s: ball at %.2f,%.2f radius %.2f\n", uo->balls[i].c_str(),
                                 circle.cx, circle.cy, circle.radius);
                largest = std::max(largest, circle.radius);
            }
            capture::BallWeights weights;
            weights.cameraCap = uo->cameraCap * PI / 180.0;
            weights.rimLimit = uo->rimLimit * PI / 180.0;
            // A ball of radius R has about pi R^2 texels over 4 pi sr: a lat-long of width 2 R keeps them.
            const int width =
                uo->to == "latlong"
                    ? (uo->size ? uo->size : std::max(64, 2 * static_cast<int>(std::ceil(largest))))
                    : 4 * std::max(64, 2 * static_cast<int>(std::ceil(largest)));
            const capture::Unwrapped u = capture::unwrapBalls(views, width + width % 2, weights);
            envmap::EnvMap env = u.env;
            ImageRGB weightImage(u.weight.width(), u.weight.height());
            for (std::size_t k = 0; k < u.weight.size(); ++k)
                weightImage.data()[k] = glm::vec3(u.weight.data()[k]);
            envmap::EnvMap weight(std::move(weightImage), envmap::Projection::LatLong);
            if (uo->to == "cross") {
                const int face = uo->size ? uo->size : std::max(16, width / 4);
                env = env.convert(envmap::Projection::HorizontalCross, face);
                weight = weight.convert(envmap::Projection::HorizontalCross, face);
            }
            ImageRGBA rgba(env.width(), env.height());
            // The confidence as alpha in EXR; PNG and HDR stay opaque.
            for (std::size_t k = 0; k < rgba.size(); ++k)
                rgba.data()[k] = glm::vec4(env.image().data()[k],
                                           ext == ".exr" ? std::min(1.0f, weight.image().data()[k].r) : 1.0f);
            io::writeImage(out, rgba, io::ExrPixelType::Half);
            std::printf("%s\n", out.string().c_str());
            return 0;
        }
        if (merge->parsed()) {
            const std::filesystem::path out = mo->output;
            const std::string ext = out.extension().string();
            if (ext != ".exr" && ext != ".hdr") fail(mo->output, "output must be .exr or .hdr");
            if (!mo->times.empty() && mo->times.size() != mo->images.size())
                throw Error("--times: " + std::to_string(mo->times.size()) + " times for " +
                            std::to_string(mo->images.size()) + " images");
            std::vector<capture::LdrImage> brackets;
            std::vector<double> times = mo->times;
            for (const std::string& path : mo->images) {
                brackets.push_back(capture::readLdr(path));
                if (mo->times.empty()) {
                    const std::optional<double> t = capture::exifExposureTime(path);
                    if (!t) fail(path, "has no EXIF exposure time; give every image's with --times");
                    times.push_back(*t);
                }
            }
            if (mo->align) capture::alignBrackets(brackets);
            const capture::ResponseCurve response =
                mo->responseIn.empty() ? capture::calibrateResponse(brackets, times, mo->samples, mo->lambda)
                                       : capture::loadResponse(mo->responseIn);
            const ImageRGB hdr = capture::mergeBrackets(brackets, times, response);
            ImageRGBA rgba(hdr.width(), hdr.height());
            for (std::size_t i = 0; i < rgba.size(); ++i) rgba.data()[i] = glm::vec4(hdr.data()[i], 1.0f);
            if (!mo->responseOut.empty()) capture::saveResponse(mo->responseOut, response);
            io::writeImage(out, rgba, io::ExrPixelType::Float);
            std::printf("%s\n", out.string().c_str());
            return 0;
        }
        if (lights->parsed() || irr->parsed()) {
            const sh::LightOptions options = sh::parseLights(lo->lights);
            const std::vector<glm::vec3> normals =
                irr->parsed() ? readNormals(lo->normals) : std::vector<glm::vec3>{};
            const envmap::EnvMap env =
                envmap::loadEnvMap(lo->env, envmap::parseProjectionOrAuto(lo->projection, "--projection"));
            const sh::LightExtraction x = sh::extractLights(env, options);
            if (irr->parsed()) {
                const sh::ShCoeffs E = sh::convolveCosine(sh::projectExact(x.residual));
                nlohmann::json out = nlohmann::json::array();
                for (const glm::vec3& n : normals) {
                    const glm::vec3 e = sh::irradianceWithLights(E, x.lights, n);
                    out.push_back({e.r, e.g, e.b});
                }
                std::printf("%s\n", out.dump().c_str());
                return 0;
            }
            if (lo->json) {
                nlohmann::ordered_json j;
                j["env"] = lo->env;
                j["threshold"] = x.threshold;
                j["lights"] = nlohmann::ordered_json::array();
                for (const sh::Light& l : x.lights) j["lights"].push_back(lightJson(l));
                std::printf("%s\n", j.dump(2).c_str());
                return 0;
            }
            std::printf("%s: %zu light(s), threshold %.4g (luminance, probe units)\n", lo->env.c_str(),
                        x.lights.size(), x.threshold);
            std::printf("  %-3s %-26s %10s %10s %-32s\n", "#", "direction", "half-angle", "solid ang.",
                        "power (RGB)");
            for (std::size_t i = 0; i < x.lights.size(); ++i) {
                const sh::Light& l = x.lights[i];
                std::printf("  %-3zu (%7.4f %7.4f %7.4f) %9.2f° %9.5f  (%.4g %.4g %.4g)\n", i, l.direction.x,
                            l.direction.y, l.direction.z, l.halfAngle() * 180.0 / PI, l.solidAngle, l.power.r,
                            l.power.g, l.power.b);
            }
            return 0;
        }
        if (o->to == "auto") throw Error("--to: name a projection");
        const envmap::Projection to = *envmap::parseProjectionOrAuto(o->to, "--to");
        const std::optional<envmap::Projection> from = envmap::parseProjectionOrAuto(o->from, "--from");
        const envmap::EnvMap in = envmap::loadEnvMap(o->input, from);
        int size = o->size;
        if (size == 0) {
            // Keep about as many texels as the input has.
            const int latlongWidth = in.projection() == envmap::Projection::LatLong           ? in.width()
                                     : in.projection() == envmap::Projection::HorizontalCross ? in.width()
                                     : in.projection() == envmap::Projection::VerticalCross
                                         ? 4 * in.width() / 3
                                         : 2 * in.width();
            switch (to) {
                case envmap::Projection::LatLong:
                    size = latlongWidth;
                    break;
                case envmap::Projection::HorizontalCross:
                case envmap::Projection::VerticalCross:
                    size = std::max(1, latlongWidth / 4);
                    break;
                default:
                    size = std::max(1, latlongWidth / 2);
                    break;
            }
        }
        const envmap::EnvMap out = in.convert(to, size);
        const bool faces = o->output.find("{face}") != std::string::npos;
        if (faces && to != envmap::Projection::HorizontalCross && to != envmap::Projection::VerticalCross)
            throw Error(o->output + ": a {face} output needs --to cross");
        envmap::saveEnvMap(o->output, out);
        std::printf("%s\n", o->output.c_str());
        return 0;
    };
}

}  // namespace arlight::tool
