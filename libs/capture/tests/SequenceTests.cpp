// Per-frame environment sources: numbered probe files, and a video of a mirror ball.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <opencv2/videoio.hpp>

#include "arlight/capture/Sequence.h"
#include "arlight/core/Color.h"
#include "arlight/core/Error.h"
#include "arlight/core/Math.h"

namespace fs = std::filesystem;
using namespace arlight;

namespace {
fs::path outDir() {
    const fs::path d = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "capture" / "sequence";
    fs::create_directories(d);
    return d;
}

// Mean absolute difference of two lat-long maps (resampled to 64 x 32) in [0, 1]-clamped linear units.
double meanDifference(const envmap::EnvMap& a, const envmap::EnvMap& b) {
    const envmap::EnvMap x = a.convert(envmap::Projection::LatLong, 64),
                         y = b.convert(envmap::Projection::LatLong, 64);
    double sum = 0.0;
    for (std::size_t i = 0; i < x.image().size(); ++i)
        sum += glm::length(glm::clamp(x.image().data()[i], 0.0f, 1.0f) -
                           glm::clamp(y.image().data()[i], 0.0f, 1.0f));
    return sum / static_cast<double>(x.image().size());
}
}  // namespace

TEST(Sequence, FileNamesFollowThePattern) {
    EXPECT_EQ(capture::sequenceFileName("probe_%04d.exr", 7), "probe_0007.exr");
    EXPECT_EQ(capture::sequenceFileName("p%d.hdr", 123), "p123.hdr");
    EXPECT_EQ(capture::sequenceFileName("a/%3d.exr", 5), "a/  5.exr");
    EXPECT_THROW(capture::sequenceFileName("probe.exr", 1), Error);
    EXPECT_THROW(capture::sequenceFileName("%d_%d.exr", 1), Error);
}

TEST(Sequence, NumberedProbesAreReadInOrder) {
    const fs::path dir = outDir() / "probes";
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (int k = 1; k <= 3; ++k)
        envmap::saveEnvMap(
            dir / capture::sequenceFileName("frame_%03d.exr", k),
            envmap::EnvMap(ImageRGB(16, 8, glm::vec3(static_cast<float>(k))), envmap::Projection::LatLong));
    const auto source = capture::openProbeSequence((dir / "frame_%03d.exr").string());
    EXPECT_EQ(source->frameCount(), 3);
    envmap::EnvMap env;
    for (int k = 1; k <= 3; ++k) {
        ASSERT_TRUE(source->next(env));
        EXPECT_NEAR(env.image().at(3, 3).g, static_cast<float>(k), 1e-3f);
    }
    EXPECT_FALSE(source->next(env));
    EXPECT_THROW(capture::openProbeSequence((dir / "none_%03d.exr").string()), Error);
}

TEST(Sequence, MirrorBallVideoUnwrapsFrameByFrame) {
    // A turning probe as mirror-ball frames, 8-bit sRGB, written as a Motion-JPEG AVI.
    const envmap::EnvMap probe = envmap::loadEnvMap(fs::path(ARLIGHT_ASSET_DIR) / "hdri" / "apartment.exr");
    const fs::path video = outDir() / "ball.avi";
    const int side = 128, frames = 6;
    std::vector<envmap::EnvMap> truth;
    {
        cv::VideoWriter writer(video.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                               10.0, cv::Size(side + 32, side + 16));
        ASSERT_TRUE(writer.isOpened());
        for (int k = 0; k < frames; ++k) {
            truth.push_back(probe.rotatedY(static_cast<float>(k) * 0.5f));
            const envmap::EnvMap ball = truth.back().convert(envmap::Projection::MirrorBall, side);
            cv::Mat frame(side + 16, side + 32, CV_8UC3, cv::Scalar(20, 20, 20));
            for (int y = 0; y < side; ++y)
                for (int x = 0; x < side; ++x) {
                    const glm::vec3 c = ball.image().at(x, y);
                    const double u = 2.0 * (x + 0.5) / side - 1.0, v = 2.0 * (y + 0.5) / side - 1.0;
                    if (u * u + v * v > 1.0) continue;
                    auto code = [](float l) {
                        return static_cast<unsigned char>(
                            std::lround(255.0f * linearToSrgb(std::clamp(l, 0.0f, 1.0f))));
                    };
                    frame.at<cv::Vec3b>(y + 8, x + 16) = cv::Vec3b(code(c.b), code(c.g), code(c.r));
                }
            writer.write(frame);
        }
    }
    const auto source =
        capture::openBallVideo(video, capture::Circle{16.0 + side / 2.0, 8.0 + side / 2.0, side / 2.0}, 128);
    EXPECT_EQ(source->frameCount(), frames);
    envmap::EnvMap env;
    std::vector<envmap::EnvMap> got;
    while (source->next(env)) got.push_back(env);
    ASSERT_EQ(static_cast<int>(got.size()), frames);
    for (int k = 0; k < frames; ++k) {
        const double own =
            meanDifference(got[static_cast<std::size_t>(k)], truth[static_cast<std::size_t>(k)]);
        const double other = meanDifference(got[static_cast<std::size_t>(k)],
                                            truth[static_cast<std::size_t>((k + 3) % frames)]);
        EXPECT_LT(own, 0.05) << "frame " << k;
        EXPECT_LT(own, 0.5 * other) << "frame " << k << " is the frame it should be";
    }
    EXPECT_THROW(capture::openBallVideo(outDir() / "missing.avi", std::nullopt), Error);
    const fs::path text = outDir() / "text.avi";
    std::ofstream(text) << "not a video";
    EXPECT_THROW(
        {
            auto s = capture::openBallVideo(text, std::nullopt);
            s->next(env);
        },
        Error);
    // A video without a ball: the message says how to give the outline in a scene (it named unwrap's
    // --circle).
    const fs::path flat = outDir() / "flat.avi";
    {
        cv::VideoWriter writer(flat.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                               10.0, cv::Size(96, 64));
        for (int k = 0; k < 2; ++k) writer.write(cv::Mat(64, 96, CV_8UC3, cv::Scalar(90, 90, 90)));
    }
    try {
        capture::openBallVideo(flat, std::nullopt)->next(env);
        ADD_FAILURE() << "a flat video has no ball";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("flat.avi: no mirror ball found"), std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find("environment.ball [cx, cy, r] (flag --ball CX,CY,R)"),
                  std::string::npos)
            << e.what();
    }
}

// A field of a billion digits (it took 5.8 GB and printed 1 GB) or wider than an int (it overflowed), and
// a pattern longer than any path, are refused at once.
TEST(Sequence, PatternsAreBounded) {
    EXPECT_EQ(capture::sequenceFileName("p_%012d.exr", 7), "p_000000000007.exr");
    const auto message = [](const std::string& pattern) {
        try {
            capture::sequenceFileName(pattern, 1);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(message("p_%0999999999d.exr").find("wider than 12 digits"), std::string::npos);
    EXPECT_NE(message("p_%099999999999999999999999d.exr").find("wider than 12 digits"), std::string::npos);
    EXPECT_NE(message(std::string(5000, 'a') + "%d").find("at most 4096"), std::string::npos);
    EXPECT_LT(message(std::string(5000, 'a') + "%d").size(), 200u);
}
