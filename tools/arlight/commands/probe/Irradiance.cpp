// `arlight probe irradiance`: the diffuse irradiance the renderer uses at each normal of a list.
#include "arlight/sh/Irradiance.h"

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../../Commands.h"
#include "arlight/core/Error.h"
#include "arlight/envmap/EnvMap.h"
#include "arlight/io/JsonFile.h"
#include "arlight/sh/Lights.h"
#include "arlight/sh/Projection.h"

namespace arlight::tool {

namespace {
struct IrradianceOptions {
    std::string env, projection = "auto", lights = "auto", normals;
};

}  // namespace

Action addProbeIrradianceCommand(CLI::App& probe) {
    auto o = std::make_shared<IrradianceOptions>();
    CLI::App* irr = probe.add_subcommand(
        "irradiance",
        "Print, as JSON, the diffuse irradiance (RGB) the renderer uses at each normal of a list:\n"
        "SH9 of the residual probe plus each light's cap (world axes, +Y up)");
    irr->add_option("env", o->env, "Environment file")->required();
    irr->add_option("--projection", o->projection,
                    "Projection of the file: auto, latlong, mirrorball, angular, hcross, vcross")
        ->capture_default_str();
    irr->add_option("--lights", o->lights,
                    "off (nine coefficients of the whole probe), auto, or at most N lights")
        ->capture_default_str();
    irr->add_option("--normals", o->normals, "JSON file: [[x, y, z], ...]")->required();
    return [o]() {
        const sh::LightOptions options = sh::parseLights(o->lights);
        const std::vector<glm::vec3> normals = io::readDirectionList(o->normals);
        const envmap::EnvMap env =
            envmap::loadEnvMap(o->env, envmap::parseProjectionOrAuto(o->projection, "--projection"));
        const sh::LightExtraction x = sh::extractLights(env, options);
        const sh::Irradiance E = sh::residualIrradiance(x);
        nlohmann::json out = nlohmann::json::array();
        for (const glm::vec3& n : normals) {
            const glm::vec3 e = sh::irradianceWithLights(E, x.lights, n);
            out.push_back({e.r, e.g, e.b});
        }
        std::printf("%s\n", out.dump().c_str());
        return 0;
    };
}

}  // namespace arlight::tool
