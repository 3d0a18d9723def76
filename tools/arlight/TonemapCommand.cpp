#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "Commands.h"
#include "arlight/core/Error.h"
#include "arlight/core/Log.h"
#include "arlight/io/ImageIO.h"
#include "arlight/post/Post.h"

namespace arlight::tool {
namespace fs = std::filesystem;

namespace {

struct TonemapOptions {
    std::string input, output, op = "reinhard", key = "0.18", white = "auto", bloom = "off", glare = "off";
    float exposure = 0.0f, bloomStrength = -1.0f, glareStrength = -1.0f;
    bool manual = false;
    int samples = 0;
};

// "auto" or a positive number, for --key and --white.
std::optional<float> autoOrNumber(const std::string& text, const char* flag) {
    if (text == "auto") return std::nullopt;
    try {
        std::size_t used = 0;
        const float v = std::stof(text, &used);
        if (used == text.size() && v > 0.0f && std::isfinite(v)) return v;
    } catch (const std::exception&) {
    }
    throw Error(std::string(flag) + ": expected auto or a positive number, got '" + text + "'");
}

}  // namespace

static post::PostSettings postSettingsFrom(const std::string& op, const std::string& key,
                                           const std::string& white, std::optional<float> manualEv,
                                           const std::string& bloom, const std::string& glare, int samples) {
    post::PostSettings s;
    s.exposure.op = post::parseToneOperator(op);
    s.exposure.key = autoOrNumber(key, "--key");
    s.exposure.white = autoOrNumber(white, "--white");
    if (manualEv) {
        s.exposure.manual = true;
        s.exposure.ev = *manualEv;
    }
    s.exposure.sampleGrid = samples;
    s.bloom.mode = post::parseBloomMode(bloom);
    s.glare = post::glarePreset(post::parseGlarePreset(glare));
    return s;
}

Action addTonemapCommand(CLI::App& app) {
    auto o = std::make_shared<TonemapOptions>();
    CLI::App* cmd = app.add_subcommand(
        "tonemap",
        "Apply the post chain (exposure, bloom, glare, tone curve) to an HDR image, as arlight render does\n"
        "to its frames. PNG output is sRGB-encoded; EXR output is the display-linear result.");
    cmd->add_option("input", o->input, "HDR image: .exr or .hdr")->required();
    cmd->add_option("-o,--output", o->output, "Output: .png or .exr")->required();
    cmd->add_option("--operator", o->op, "Tone curve: reinhard, aces, neutral or linear")
        ->check(CLI::IsMember({"reinhard", "aces", "neutral", "linear"}))
        ->capture_default_str();
    cmd->add_option("--key", o->key, "Reinhard's key a (the log-average maps to it), or auto (JGT 2002)")
        ->capture_default_str();
    cmd->add_option("--white", o->white, "White point in exposed units (Reinhard), or auto")
        ->capture_default_str();
    auto* ev = cmd->add_option("--exposure", o->exposure,
                               "Manual exposure in EV: the image is multiplied by 2^EV (no metering)");
    cmd->add_option("--samples", o->samples,
                    "Meter on an N x N grid of samples (the paper's 64) instead of every pixel")
        ->check(CLI::Range(1, 4096));
    cmd->add_option("--bloom", o->bloom, "Bloom: off, paper or modern")
        ->check(CLI::IsMember({"off", "paper", "modern"}))
        ->capture_default_str();
    cmd->add_option("--glare", o->glare, "Glare streaks: off, cross, snow or sunny")
        ->check(CLI::IsMember({"off", "cross", "snow", "sunny"}))
        ->capture_default_str();
    return [o, ev]() {
        const fs::path in = o->input, out = o->output;
        const std::string inExt = in.extension().string(), outExt = out.extension().string();
        if (inExt != ".exr" && inExt != ".hdr")
            fail(in.string(),
                 "tonemap needs an HDR image (.exr or .hdr); 8-bit images are already display-encoded");
        if (outExt != ".png" && outExt != ".exr") fail(out.string(), "output must be .png or .exr");
        const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
        if (!fs::is_directory(dir))
            fail(out.string(), "cannot write: folder '" + dir.string() + "' does not exist");
        const post::PostSettings s = postSettingsFrom(
            o->op, o->key, o->white, ev->count() ? std::optional<float>(o->exposure) : std::nullopt, o->bloom,
            o->glare, o->samples);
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
