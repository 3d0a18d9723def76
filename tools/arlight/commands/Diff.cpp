// `arlight diff`: how far two pictures are apart (PSNR of the display-encoded values), with a difference
// picture; the golden-image tests use it.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "../Commands.h"
#include "arlight/core/AtomicFile.h"
#include "arlight/core/Error.h"
#include "arlight/core/ImageCompare.h"
#include "arlight/io/ImageIO.h"

namespace arlight::tool {
namespace fs = std::filesystem;

namespace {

struct DiffOptions {
    std::string reference, test, output;
    double minPsnr = 0.0;
};

}  // namespace

Action addDiffCommand(CLI::App& app) {
    auto o = std::make_shared<DiffOptions>();
    CLI::App* cmd = app.add_subcommand(
        "diff",
        "Compare two pictures of the same size: PSNR of the sRGB-encoded, clamped values (alpha as stored),\n"
        "the largest and mean difference, and the pixels apart by more than one 8-bit code.");
    cmd->add_option("reference", o->reference, "The expected picture (PNG, JPEG, EXR, HDR)")->required();
    cmd->add_option("test", o->test, "The picture to check")->required();
    cmd->add_option("--min-psnr", o->minPsnr, "Fail (exit 1) when the PSNR is below this many dB")
        ->check(CLI::Range(0.0, 1000.0));
    cmd->add_option("-o,--output", o->output,
                    "Write the difference picture (10x the difference, PNG or EXR)");
    return [o]() {
        refuseInputAsOutput(o->output, std::array{fs::path(o->reference), fs::path(o->test)});
        const ImageRGBA a = io::readImage(o->reference), b = io::readImage(o->test);
        ImageDifference d;
        try {
            d = compareImages(a, b);
        } catch (const Error& e) {
            fail(o->test, std::string(e.what()) + " against " + o->reference);
        }
        if (!o->output.empty()) io::writeImage(o->output, d.picture);
        const std::string psnr = std::isinf(d.psnr) ? std::string("inf") : std::to_string(d.psnr);
        std::printf("{\"psnr_db\": %s, \"max_abs\": %.6f, \"mean_abs\": %.6f, \"differing_pixels\": %d}\n",
                    std::isinf(d.psnr) ? "\"inf\"" : psnr.c_str(), d.maxAbs, d.meanAbs, d.differingPixels);
        if (d.psnr < o->minPsnr)
            fail(o->test, "differs from " + o->reference + ": PSNR " + psnr + " dB is below " +
                              std::to_string(o->minPsnr) + " dB");
        return 0;
    };
}

}  // namespace arlight::tool
