// `arlight probe merge`: bracketed photographs merged into one HDR image.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "../../Commands.h"
#include "../../Progress.h"
#include "arlight/capture/Brackets.h"
#include "arlight/core/AtomicFile.h"
#include "arlight/core/Error.h"
#include "arlight/io/ImageIO.h"

namespace arlight::tool {

namespace {
struct MergeOptions {
    std::vector<std::string> images;
    std::vector<double> times;
    std::string output, responseIn, responseOut;
    bool align = false;
    int samples = 70;
    float lambda = 10.0f;
};

}  // namespace

Action addProbeMergeCommand(CLI::App& probe) {
    auto mo = std::make_shared<MergeOptions>();
    CLI::App* merge = probe.add_subcommand(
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

    return [mo]() {
        const std::filesystem::path out = mo->output;
        std::vector<std::filesystem::path> inputs(mo->images.begin(), mo->images.end());
        inputs.emplace_back(mo->responseIn);
        refuseInputAsOutput(out, inputs);
        refuseInputAsOutput(mo->responseOut, inputs);
        const std::string ext = out.extension().string();
        if (ext != ".exr" && ext != ".hdr") fail(mo->output, "output must be .exr or .hdr");
        if (!mo->times.empty() && mo->times.size() != mo->images.size())
            throw Error("--times: " + std::to_string(mo->times.size()) + " times for " +
                        std::to_string(mo->images.size()) + " images");
        std::vector<capture::LdrImage> brackets;
        std::vector<double> times = mo->times;
        // The steps: each image read, the alignment, the response, the merge, the file written.
        Progress progress(static_cast<int>(mo->images.size()) + 4, "steps");
        for (const std::string& path : mo->images) {
            progress.step();
            brackets.push_back(capture::readLdr(path));
            if (mo->times.empty()) {
                const std::optional<double> t = capture::exifExposureTime(path);
                if (!t) fail(path, "has no EXIF exposure time; give every image's with --times");
                times.push_back(*t);
            }
        }
        progress.step();
        if (mo->align) capture::alignBrackets(brackets);
        progress.step();
        const capture::ResponseCurve response =
            mo->responseIn.empty() ? capture::calibrateResponse(brackets, times, mo->samples, mo->lambda)
                                   : capture::loadResponse(mo->responseIn);
        progress.step();
        const ImageRGB hdr = capture::mergeBrackets(brackets, times, response);
        progress.step();
        ImageRGBA rgba(hdr.width(), hdr.height());
        for (std::size_t i = 0; i < rgba.size(); ++i) rgba.data()[i] = glm::vec4(hdr.data()[i], 1.0f);
        if (!mo->responseOut.empty()) capture::saveResponse(mo->responseOut, response);
        io::writeImage(out, rgba, io::ExrPixelType::Float);
        progress.print(out.string());
        return 0;
    };
}

}  // namespace arlight::tool
