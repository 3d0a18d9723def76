// `arlight probe unwrap`: mirror-ball photographs unwrapped into an environment.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "../../Commands.h"
#include "arlight/capture/MirrorBall.h"
#include "arlight/core/AtomicFile.h"
#include "arlight/core/Error.h"
#include "arlight/core/Math.h"
#include "arlight/envmap/EnvMap.h"
#include "arlight/io/ImageIO.h"

namespace arlight::tool {

namespace {
struct UnwrapOptions {
    std::vector<std::string> balls, circles;
    std::vector<double> yaws;
    bool detect = false;
    std::string output, to = "latlong";
    int size = 0;
    double cameraCap = 15.0, rimLimit = 170.0;
};

// The balls cropped from the photographs, each with its camera's yaw; `largest` their largest radius.
std::vector<capture::BallView> cropBalls(const UnwrapOptions& o, double& largest) {
    std::vector<capture::BallView> views;
    largest = 0.0;
    for (std::size_t i = 0; i < o.balls.size(); ++i) {
        const ImageRGBA rgba = io::readImage(o.balls[i]);
        ImageRGB photo(rgba.width(), rgba.height());
        for (std::size_t k = 0; k < photo.size(); ++k) photo.data()[k] = glm::vec3(rgba.data()[k]);
        capture::Circle circle;
        try {
            circle = o.detect ? capture::detectBall(photo, "give it with --circle CX,CY,R")
                              : capture::parseCircle(o.circles[i], "--circle");
            views.push_back(
                {capture::cropBall(photo, circle),
                 static_cast<float>((o.yaws.empty() ? 360.0 * i / o.balls.size() : o.yaws[i]) * PI / 180.0)});
        } catch (const Error& e) {
            fail(o.balls[i], e.what());
        }
        if (o.detect)
            std::fprintf(stderr, "arlight: %s: ball at %.2f,%.2f radius %.2f\n", o.balls[i].c_str(),
                         circle.cx, circle.cy, circle.radius);
        largest = std::max(largest, circle.radius);
    }
    return views;
}

int runUnwrap(const UnwrapOptions& o) {
    if (o.detect == !o.circles.empty())
        throw Error("--circle or --detect: give one circle per photograph, or --detect");
    if (!o.circles.empty() && o.circles.size() != o.balls.size())
        throw Error("--circle: " + std::to_string(o.circles.size()) + " circles for " +
                    std::to_string(o.balls.size()) + " photographs");
    if (!o.yaws.empty() && o.yaws.size() != o.balls.size())
        throw Error("--yaw: " + std::to_string(o.yaws.size()) + " angles for " +
                    std::to_string(o.balls.size()) + " photographs");
    const std::filesystem::path out = o.output;
    refuseInputAsOutput(out, std::vector<std::filesystem::path>(o.balls.begin(), o.balls.end()));
    const std::string ext = out.extension().string();
    if (ext != ".exr" && ext != ".hdr" && ext != ".png") fail(o.output, "output must be .exr, .hdr or .png");
    double largest = 0.0;
    const std::vector<capture::BallView> views = cropBalls(o, largest);
    capture::BallWeights weights;
    weights.cameraCap = o.cameraCap * PI / 180.0;
    weights.rimLimit = o.rimLimit * PI / 180.0;
    // A ball of radius R has about pi R^2 texels over 4 pi sr: a lat-long of width 2 R keeps them.
    const int width = o.to == "latlong"
                          ? (o.size ? o.size : std::max(64, 2 * static_cast<int>(std::ceil(largest))))
                          : 4 * std::max(64, 2 * static_cast<int>(std::ceil(largest)));
    const capture::Unwrapped u = capture::unwrapBalls(views, width + width % 2, weights);
    envmap::EnvMap env = u.env;
    ImageRGB weightImage(u.weight.width(), u.weight.height());
    for (std::size_t k = 0; k < u.weight.size(); ++k) weightImage.data()[k] = glm::vec3(u.weight.data()[k]);
    envmap::EnvMap weight(std::move(weightImage), envmap::Projection::LatLong);
    if (o.to == "cross") {
        const int face = o.size ? o.size : std::max(16, width / 4);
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

}  // namespace

Action addProbeUnwrapCommand(CLI::App& probe) {
    auto uo = std::make_shared<UnwrapOptions>();
    CLI::App* unwrap = probe.add_subcommand(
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

    return [uo]() { return runUnwrap(*uo); };
}

}  // namespace arlight::tool
