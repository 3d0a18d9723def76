// Rendering into a distorted plate's own camera: the lens map against OpenCV's projection.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <random>

#include "arlight/capture/Lens.h"

using namespace arlight;

namespace {

// OpenCV's sample camera (its left01..14 chessboard photos, 640x480): strong barrel distortion.
capture::Calibration sampleCamera() {
    return {536.07, 536.02, 342.37, 235.54, 640, 480, {-0.2651, -0.0467, 0.00183, -0.00031, 0.2523}};
}

// A rational model with tangential terms and thin-prism coefficients (12 of them).
capture::Calibration rationalCamera() {
    return {700.0,
            690.0,
            330.0,
            250.0,
            640,
            480,
            {-0.31, 0.12, 0.002, -0.001, -0.02, 0.05, 0.01, 0.004, 0.001, -0.0005, 0.0008, 0.0003}};
}

glm::vec2 bilinear(const capture::LensMap& lens, double u, double v) {
    const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
    const float fx = static_cast<float>(u - x0), fy = static_cast<float>(v - y0);
    const auto at = [&](int x, int y) { return lens.source[static_cast<std::size_t>(y) * lens.width + x]; };
    const glm::vec2 top = at(x0, y0) + fx * (at(x0 + 1, y0) - at(x0, y0));
    const glm::vec2 bottom = at(x0, y0 + 1) + fx * (at(x0 + 1, y0 + 1) - at(x0, y0 + 1));
    return top + fy * (bottom - top);
}

}  // namespace

// A 3D point seen by the plate's camera lands, through the lens map, where the pinhole render draws it:
// cv::projectPoints (with every coefficient) gives its plate pixel, the render's intrinsics its render pixel.
TEST(Lens, TheMapSendsEveryPlatePixelWhereThePinholeRenderDrawsItsRay) {
    for (const capture::Calibration& cal : {sampleCamera(), rationalCamera()}) {
        SCOPED_TRACE(cal.distortion.size());
        const capture::LensMap lens = capture::lensMap(cal);
        EXPECT_GT(lens.renderWidth, cal.width) << "barrel distortion needs a margin";
        EXPECT_GT(lens.renderHeight, cal.height);
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> xy(-0.75, 0.75), z(0.5, 3.0);
        const cv::Mat k = (cv::Mat_<double>(3, 3) << cal.fx, 0, cal.cx, 0, cal.fy, cal.cy, 0, 0, 1);
        double worst = 0.0;
        int tested = 0;
        for (int i = 0; i < 2000; ++i) {
            const double d = z(rng);
            const cv::Point3d p(xy(rng) * d, xy(rng) * d * 0.75, d);
            std::vector<cv::Point2d> plate;
            cv::projectPoints(std::vector<cv::Point3d>{p}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k,
                              cv::Mat(cal.distortion), plate);
            const cv::Point2d q = plate[0];
            if (!(q.x >= 0.0 && q.y >= 0.0 && q.x < cal.width - 1.0 && q.y < cal.height - 1.0)) continue;
            const glm::vec2 s = bilinear(lens, q.x, q.y);
            const double u = lens.fx * p.x / p.z + lens.cx, v = lens.fy * p.y / p.z + lens.cy;
            worst = std::max({worst, std::abs(s.x - u), std::abs(s.y - v)});
            ++tested;
        }
        EXPECT_GT(tested, 500);
        EXPECT_LT(worst, 0.05) << "render pixels";
        // The margin holds every plate pixel's ray.
        for (const glm::vec2& s : lens.source) {
            ASSERT_FALSE(std::isnan(s.x));
            ASSERT_GE(s.x, -0.5f);
            ASSERT_GE(s.y, -0.5f);
            ASSERT_LE(s.x, lens.renderWidth - 0.5f);
            ASSERT_LE(s.y, lens.renderHeight - 0.5f);
        }
    }
}

// Undistorting a plate into the render's geometry and warping it back gives the plate (away from sharp
// detail, bilinear twice); a constant image warps to exactly itself.
TEST(Lens, UndistortThenRedistortIsTheIdentity) {
    const capture::Calibration cal = sampleCamera();
    const capture::LensMap lens = capture::lensMap(cal);
    ImageRGBA plate(cal.width, cal.height);
    for (int y = 0; y < cal.height; ++y)
        for (int x = 0; x < cal.width; ++x)
            plate.at(x, y) = glm::vec4(0.5f + 0.4f * std::sin(x * 0.05f), 0.5f + 0.4f * std::cos(y * 0.04f),
                                       static_cast<float>(x + y) / 1200.0f, 1.0f);
    const ImageRGBA render = capture::undistortPlate(plate, cal, lens);
    EXPECT_EQ(render.width(), lens.renderWidth);
    const ImageRGBA back = capture::redistort(render, lens, glm::vec4(-1.0f));
    double worst = 0.0;
    for (int y = 4; y < cal.height - 4; ++y)
        for (int x = 4; x < cal.width - 4; ++x)
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, static_cast<double>(std::abs(back.at(x, y)[c] - plate.at(x, y)[c])));
    EXPECT_LT(worst, 0.01);
    const ImageRGBA one = capture::redistort(ImageRGBA(lens.renderWidth, lens.renderHeight, glm::vec4(1.0f)),
                                             lens, glm::vec4(0.0f));
    for (const glm::vec4& p : one.pixels()) ASSERT_EQ(p, glm::vec4(1.0f));
}
