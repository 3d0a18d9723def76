#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "../Commands.h"
#include "../SettingFlags.h"
#include "arlight/core/AtomicFile.h"
#include "arlight/core/Error.h"
#include "arlight/core/Log.h"
#include "arlight/io/ImageIO.h"
#include "arlight/post/Post.h"

namespace arlight::tool {
namespace fs = std::filesystem;

namespace {

struct TonemapOptions {
    std::string input, output;
    float exposure = 0.0f;
    SettingFlags flags;  // the post chain's settings with a flag (--operator, --key, --bloom, ...)
};

// The post chain's one section, bound to `options`.
std::vector<settings::Section> postSection(post::PostOptions& options) {
    return {{"post", post::postSchema().bind(options)}};
}

}  // namespace

Action addTonemapCommand(CLI::App& app) {
    auto o = std::make_shared<TonemapOptions>();
    CLI::App* cmd = app.add_subcommand(
        "tonemap",
        "Apply the post chain (exposure, bloom, glare, tone curve) to an HDR image, as arlight render does\n"
        "to its frames. PNG output is sRGB-encoded; EXR output is the display-linear result.");
    cmd->add_option("input", o->input, "HDR image: .exr or .hdr")->required();
    cmd->add_option("-o,--output", o->output, "Output: .png or .exr")->required();
    auto* ev = cmd->add_option("--exposure", o->exposure,
                               "Manual exposure in EV: the image is multiplied by 2^EV (no metering)");
    post::PostOptions defaults;
    o->flags.add(cmd, postSection(defaults), {"--post"});
    return [o, ev]() {
        const fs::path in = o->input, out = o->output;
        refuseInputAsOutput(out, std::array{in});
        const std::string inExt = in.extension().string(), outExt = out.extension().string();
        if (inExt != ".exr" && inExt != ".hdr")
            fail(in.string(),
                 "tonemap needs an HDR image (.exr or .hdr); 8-bit images are already display-encoded");
        if (outExt != ".png" && outExt != ".exr") fail(out.string(), "output must be .png or .exr");
        const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
        if (!fs::is_directory(dir))
            fail(out.string(), "cannot write: folder '" + dir.string() + "' does not exist");
        post::PostOptions options;
        o->flags.apply(postSection(options));
        post::PostSettings s = options.settings;
        if (ev->count()) s.exposure.manual = true, s.exposure.ev = o->exposure;
        const ImageRGBA hdr = io::readImage(in);
        const post::LuminanceStats stats = post::measureLuminance(hdr, s.exposure.sampleGrid);
        const post::Exposure exposure = post::computeExposure(stats, s.exposure);
        log::info("tonemap: log-average luminance " + std::to_string(stats.logAverage) + ", exposure scale " +
                  std::to_string(exposure.scale) + ", white " + std::to_string(exposure.white));
        const ImageRGBA display = post::applyPost(hdr, s, exposure);
        io::writeImage(out, display, io::ExrPixelType::Float);
        std::printf("%s\n", fs::absolute(out).string().c_str());
        return 0;
    };
}

}  // namespace arlight::tool
