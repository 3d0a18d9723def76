// `arlight probe from-arcore`: an environment from SH lighting in ARCore's convention.
#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "../../Commands.h"
#include "arlight/core/AtomicFile.h"
#include "arlight/core/Error.h"
#include "arlight/envmap/EnvMap.h"
#include "arlight/sh/Interchange.h"
#include "arlight/sh/Irradiance.h"

namespace arlight::tool {

namespace {
struct ArcoreOptions {
    std::string arcore, output;
    int width = 256;
};
}  // namespace

Action addProbeFromArcoreCommand(CLI::App& probe) {
    auto ao = std::make_shared<ArcoreOptions>();
    CLI::App* fromArcore = probe.add_subcommand(
        "from-arcore",
        "Make an environment from SH lighting in ARCore's convention (27 numbers: a JSON array,\n"
        "or an object with an \"arcore\" key, as arlight sh writes): the radiance the nine\n"
        "coefficients describe, clamped at 0, as a lat-long image");
    fromArcore->add_option("sh", ao->arcore, "JSON file with ARCore's 27 numbers")->required();
    fromArcore->add_option("-o,--output", ao->output, "Output environment (.exr, .hdr)")->required();
    fromArcore->add_option("--width", ao->width, "Lat-long width")
        ->check(CLI::Range(8, 8192))
        ->capture_default_str();

    return [ao]() {
        refuseInputAsOutput(ao->output, std::array{std::filesystem::path(ao->arcore)});
        const std::string ext = std::filesystem::path(ao->output).extension().string();
        if (ext != ".exr" && ext != ".hdr") fail(ao->output, "output must be .exr or .hdr");
        const sh::ShCoeffs L = sh::readArcoreFile(ao->arcore);
        envmap::saveEnvMap(ao->output,
                           sh::evaluateMap(L, envmap::Projection::LatLong, ao->width + ao->width % 2));
        std::printf("%s\n", ao->output.c_str());
        return 0;
    };
}

}  // namespace arlight::tool
