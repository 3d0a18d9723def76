#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "../Commands.h"
#include "../LightJson.h"
#include "arlight/core/Error.h"
#include "arlight/envmap/EnvMap.h"
#include "arlight/io/ImageIO.h"
#include "arlight/sh/Interchange.h"
#include "arlight/sh/Irradiance.h"
#include "arlight/sh/Lights.h"
#include "arlight/sh/Projection.h"

namespace arlight::tool {

namespace {
struct ShOptions {
    std::string env, projection = "auto", window = "off", diem, lights = "auto";
    int samples = 0;
    bool exact = false, json = false;
};

nlohmann::json toJson(const sh::ShCoeffs& c) {
    nlohmann::json a = nlohmann::json::array();
    for (const glm::vec3& v : c) a.push_back({v.r, v.g, v.b});
    return a;
}
}  // namespace

Action addShCommand(CLI::App& app) {
    auto o = std::make_shared<ShOptions>();
    CLI::App* cmd =
        app.add_subcommand("sh",
                           "Project an environment onto 9 SH coefficients and print radiance and irradiance\n"
                           "(E_lm = A_l L_lm) coefficients, index l(l+1)+m, world axes, +Y up.");
    cmd->add_option("env", o->env, "Environment file")->required();
    auto* samples = cmd->add_option("--samples", o->samples, "The paper's uniform N x N sampling with this N")
                        ->check(CLI::Range(1, 16384));
    cmd->add_flag("--exact", o->exact, "Exact sum over every texel weighted by its solid angle (default)")
        ->excludes(samples);
    cmd->add_option("--window", o->window, "Lanczos deringing window: off, auto, or a width W > 0")
        ->capture_default_str();
    cmd->add_option("--projection", o->projection,
                    "Projection of the file: auto, latlong, mirrorball, angular, hcross, vcross")
        ->capture_default_str();
    cmd->add_option("--diem", o->diem,
                    "Also write the diffuse irradiance map E(n) (lat-long, 128 x 64) to this EXR/HDR file");
    cmd->add_option("--lights", o->lights,
                    "Also report the lights extracted from the probe and the residual's coefficients:\n"
                    "off, auto, or at most N lights")
        ->capture_default_str();
    cmd->add_flag("--json", o->json, "Print JSON (the default output is JSON too; kept for scripts)");
    return [o]() {
        const std::optional<envmap::Projection> projection =
            envmap::parseProjectionOrAuto(o->projection, "--projection");
        const envmap::EnvMap env = envmap::loadEnvMap(o->env, projection);
        const bool uniform = o->samples > 0;
        sh::ShCoeffs L = uniform ? sh::projectUniform(env, o->samples) : sh::projectExact(env);
        double w = 0.0;
        if (o->window == "auto") {
            w = sh::autoWindow(L);
        } else if (o->window != "off") {
            try {
                w = std::stod(o->window);
            } catch (const std::exception&) {
                throw Error("--window: expected off, auto or a positive number, got '" + o->window + "'");
            }
            if (!(w > 0)) throw Error("--window: the width must be positive");
        }
        if (w > 0) L = sh::windowed(L, w);
        const sh::LightOptions lightOptions = sh::parseLights(o->lights);
        const sh::ShCoeffs E = sh::convolveCosine(L);
        nlohmann::json j;
        j["radiance"] = toJson(L);
        j["arcore"] = sh::toArcore(L);  // the radiance coefficients in ARCore's layout (sh/Interchange.h)
        j["irradiance"] = toJson(E);
        j["samples"] =
            uniform ? nlohmann::json(o->samples * o->samples) : nlohmann::json(env.width() * env.height());
        j["method"] = uniform ? "uniform" : "exact";
        j["window"] = w;
        if (lightOptions.maxLights > 0) {
            // The probe without its lights, projected the same way (what the renderer lights with).
            const sh::LightExtraction x = sh::extractLights(env, lightOptions);
            sh::ShCoeffs R = sh::withCapMismatch(
                uniform ? sh::projectUniform(x.residual, o->samples) : sh::projectExact(x.residual),
                x.capMismatch);
            if (w > 0) R = sh::windowed(R, w);
            j["residual"] = {{"radiance", toJson(R)}, {"irradiance", toJson(sh::convolveCosine(R))}};
            nlohmann::json ls = nlohmann::json::array();
            for (const sh::Light& l : x.lights) ls.push_back(nlohmann::json(lightJson(l)));
            j["lights"] = ls;
        }
        if (!o->diem.empty()) {
            const envmap::EnvMap diem = sh::diffuseIrradianceMap(E, envmap::Projection::LatLong, 128);
            envmap::saveEnvMap(o->diem, diem);
            j["diem"] = o->diem;
        }
        std::printf("%s\n", j.dump(2).c_str());
        return 0;
    };
}

}  // namespace arlight::tool
