// `arlight probe lights`: the probe's bright sources (sun, lamps, windows) as lights.
#include "arlight/sh/Lights.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "../../Commands.h"
#include "../../LightJson.h"
#include "arlight/core/Error.h"
#include "arlight/core/Math.h"
#include "arlight/envmap/EnvMap.h"

namespace arlight::tool {

namespace {
struct LightsOptions {
    std::string env, projection = "auto", lights = "auto";
    bool json = false;
};

}  // namespace

Action addProbeLightsCommand(CLI::App& probe) {
    auto lo = std::make_shared<LightsOptions>();
    CLI::App* lights = probe.add_subcommand(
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

    return [lo]() {
        const sh::LightOptions options = sh::parseLights(lo->lights);
        const envmap::EnvMap env =
            envmap::loadEnvMap(lo->env, envmap::parseProjectionOrAuto(lo->projection, "--projection"));
        const sh::LightExtraction x = sh::extractLights(env, options);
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
    };
}

}  // namespace arlight::tool
