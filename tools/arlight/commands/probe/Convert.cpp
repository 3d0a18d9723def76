// `arlight probe convert`: converts an environment between projections.
#include <cstdio>
#include <memory>
#include <string>

#include "../../Commands.h"
#include "arlight/core/Error.h"
#include "arlight/envmap/EnvMap.h"

namespace arlight::tool {

namespace {
struct ConvertOptions {
    std::string input, output, to, from = "auto";
    int size = 0;
};

}  // namespace

Action addProbeConvertCommand(CLI::App& probe) {
    auto o = std::make_shared<ConvertOptions>();
    CLI::App* convert =
        probe.add_subcommand("convert",
                             "Convert an environment between projections.\n"
                             "A path with {face} is six cube face files (px nx py ny pz nz).");
    convert->add_option("input", o->input, "Input environment (EXR, HDR, PNG, JPEG, or a {face} pattern)")
        ->required();
    convert
        ->add_option(
            "output", o->output,
            "Output file (EXR, HDR or PNG by extension, or a {face} pattern); it may be the input, which is "
            "read whole first")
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

    return [o]() {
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
        const envmap::EnvMap out = [&] {
            try {
                return in.convert(to, size);
            } catch (const Error& e) {
                throw Error(o->output + ": " + e.what());
            }
        }();
        const bool faces = o->output.find("{face}") != std::string::npos;
        if (faces && to != envmap::Projection::HorizontalCross && to != envmap::Projection::VerticalCross)
            throw Error(o->output + ": a {face} output needs --to cross");
        envmap::saveEnvMap(o->output, out);
        std::printf("%s\n", o->output.c_str());
        return 0;
    };
}

}  // namespace arlight::tool
