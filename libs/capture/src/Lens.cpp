#include "arlight/capture/Lens.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "arlight/core/Error.h"
#include "arlight/core/Parallel.h"

namespace arlight::capture {

namespace {

cv::Mat cameraMatrix(double fx, double fy, double cx, double cy) {
    return (cv::Mat_<double>(3, 3) << fx, 0, cx, 0, fy, cy, 0, 0, 1);
}

// Every plate pixel's ray, undistorted to normalised pinhole coordinates (x/z, y/z), NaN where the model
// has no inverse there: the iteration's result is projected back and must land on the pixel.
std::vector<cv::Point2d> undistortedRays(const Calibration& c) {
    const int w = c.width, h = c.height;
    std::vector<cv::Point2d> pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) pixels[static_cast<std::size_t>(y) * w + x] = cv::Point2d(x, y);
    const cv::Mat k = cameraMatrix(c.fx, c.fy, c.cx, c.cy), d(c.distortion);
    std::vector<cv::Point2d> rays(pixels.size());
    // In row chunks over the threads (the iteration is per point).
    const std::int64_t rows = h;
    parallelForChunks(
        rows,
        [&](std::int64_t b, std::int64_t e) {
            const std::size_t first = static_cast<std::size_t>(b) * w,
                              count = static_cast<std::size_t>(e - b) * w;
            const cv::Mat in(static_cast<int>(count), 1, CV_64FC2, &pixels[first]);
            cv::Mat out(static_cast<int>(count), 1, CV_64FC2, &rays[first]);
            cv::undistortPoints(in, out, k, d, cv::noArray(), cv::noArray(),
                                cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-9));
            std::vector<cv::Point3d> points(count);
            for (std::size_t i = 0; i < count; ++i)
                points[i] = cv::Point3d(rays[first + i].x, rays[first + i].y, 1.0);
            std::vector<cv::Point2d> back;
            cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k, d, back);
            for (std::size_t i = 0; i < count; ++i) {
                const cv::Point2d err = back[i] - pixels[first + i];
                if (!(std::abs(err.x) < 0.01 && std::abs(err.y) < 0.01))
                    rays[first + i] = cv::Point2d(std::numeric_limits<double>::quiet_NaN(), 0.0);
            }
        },
        16);
    return rays;
}

}  // namespace

LensMap lensMap(const Calibration& c) {
    if (c.width < 1 || c.height < 1) throw Error("lens map: the calibration has no image size");
    LensMap lens;
    lens.width = c.width, lens.height = c.height;
    const std::vector<cv::Point2d> rays = undistortedRays(c);
    // The margin: the plate's border, undistorted, in the plate's pixels.
    double minX = 0.0, minY = 0.0, maxX = c.width - 1.0, maxY = c.height - 1.0;
    const auto border = [&](int x, int y) {
        const cv::Point2d r = rays[static_cast<std::size_t>(y) * c.width + x];
        if (std::isnan(r.x)) return;
        const double u = c.fx * r.x + c.cx, v = c.fy * r.y + c.cy;
        minX = std::min(minX, u), maxX = std::max(maxX, u), minY = std::min(minY, v),
        maxY = std::max(maxY, v);
    };
    for (int x = 0; x < c.width; ++x) border(x, 0), border(x, c.height - 1);
    for (int y = 0; y < c.height; ++y) border(0, y), border(c.width - 1, y);
    const auto margin = [](double over, int size) {
        return static_cast<int>(std::ceil(std::clamp(over, 0.0, 0.5 * size)));
    };
    const int left = margin(-minX, c.width), right = margin(maxX - (c.width - 1.0), c.width);
    const int top = margin(-minY, c.height), bottom = margin(maxY - (c.height - 1.0), c.height);
    lens.fx = c.fx, lens.fy = c.fy, lens.cx = c.cx + left, lens.cy = c.cy + top;
    lens.renderWidth = c.width + left + right, lens.renderHeight = c.height + top + bottom;
    lens.source.resize(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const cv::Point2d r = rays[i];
        lens.source[i] = std::isnan(r.x) ? glm::vec2(std::numeric_limits<float>::quiet_NaN())
                                         : glm::vec2(static_cast<float>(lens.fx * r.x + lens.cx),
                                                     static_cast<float>(lens.fy * r.y + lens.cy));
    }
    cv::Mat map(lens.renderHeight, lens.renderWidth, CV_32FC2), unused;
    cv::initUndistortRectifyMap(cameraMatrix(c.fx, c.fy, c.cx, c.cy), cv::Mat(c.distortion), cv::Mat(),
                                cameraMatrix(lens.fx, lens.fy, lens.cx, lens.cy),
                                cv::Size(lens.renderWidth, lens.renderHeight), CV_32FC2, map, unused);
    lens.plateSource.assign(map.ptr<glm::vec2>(), map.ptr<glm::vec2>() + map.total());
    return lens;
}

ImageRGBA undistortPlate(const ImageRGBA& plate, const Calibration& c, const LensMap& lens) {
    if (plate.width() != c.width || plate.height() != c.height)
        throw Error("the plate is " + std::to_string(plate.width()) + "x" + std::to_string(plate.height()) +
                    " but the calibration is for " + std::to_string(c.width) + "x" +
                    std::to_string(c.height));
    const cv::Mat map(lens.renderHeight, lens.renderWidth, CV_32FC2,
                      const_cast<glm::vec2*>(lens.plateSource.data()));
    const cv::Mat in(plate.height(), plate.width(), CV_32FC4, const_cast<glm::vec4*>(plate.data()));
    ImageRGBA result(lens.renderWidth, lens.renderHeight);
    cv::Mat out(result.height(), result.width(), CV_32FC4, result.data());
    cv::remap(in, out, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0, 0));
    return result;
}

namespace {

template <class T, class Sample>
Image<T> warp(const Image<T>& render, const LensMap& lens, const T& outside, Sample sample) {
    if (render.width() != lens.renderWidth || render.height() != lens.renderHeight)
        throw Error("redistort: the render is " + std::to_string(render.width()) + "x" +
                    std::to_string(render.height()) + " but the lens map's is " +
                    std::to_string(lens.renderWidth) + "x" + std::to_string(lens.renderHeight));
    Image<T> out(lens.width, lens.height, outside);
    parallelFor(
        lens.height,
        [&](std::int64_t y) {
            for (int x = 0; x < lens.width; ++x) {
                const glm::vec2 s = lens.source[static_cast<std::size_t>(y) * lens.width + x];
                if (!(s.x >= 0.0f && s.y >= 0.0f && s.x <= static_cast<float>(render.width() - 1) &&
                      s.y <= static_cast<float>(render.height() - 1)))
                    continue;
                out.at(x, static_cast<int>(y)) = sample(render, s);
            }
        },
        8);
    return out;
}

}  // namespace

glm::vec4 sampleBilinear(const ImageRGBA& img, glm::vec2 s) {
    const int x0 = std::clamp(static_cast<int>(s.x), 0, std::max(0, img.width() - 2));
    const int y0 = std::clamp(static_cast<int>(s.y), 0, std::max(0, img.height() - 2));
    const int x1 = std::min(x0 + 1, img.width() - 1), y1 = std::min(y0 + 1, img.height() - 1);
    const float fx = std::clamp(s.x - static_cast<float>(x0), 0.0f, 1.0f);
    const float fy = std::clamp(s.y - static_cast<float>(y0), 0.0f, 1.0f);
    // a + t (b - a): exact where the neighbours are equal.
    const glm::vec4 top = img.at(x0, y0) + fx * (img.at(x1, y0) - img.at(x0, y0));
    const glm::vec4 bottom = img.at(x0, y1) + fx * (img.at(x1, y1) - img.at(x0, y1));
    return top + fy * (bottom - top);
}

ImageRGBA redistort(const ImageRGBA& render, const LensMap& lens, const glm::vec4& outside) {
    return warp(render, lens, outside,
                [](const ImageRGBA& img, glm::vec2 s) { return sampleBilinear(img, s); });
}

Image<float> redistortNearest(const Image<float>& render, const LensMap& lens, float outside) {
    return warp(render, lens, outside, [](const Image<float>& img, glm::vec2 s) {
        return img.at(static_cast<int>(std::lround(s.x)), static_cast<int>(std::lround(s.y)));
    });
}

}  // namespace arlight::capture
