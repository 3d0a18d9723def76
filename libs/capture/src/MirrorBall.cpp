#include "arlight/capture/MirrorBall.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>

#include "arlight/core/Color.h"
#include "arlight/core/Error.h"
#include "arlight/core/Math.h"

namespace arlight::capture {

namespace {

// Bilinear sample of a photo at continuous pixel coordinates (pixel centres at +0.5), edges clamped.
glm::vec3 samplePhoto(const ImageRGB& img, double x, double y) {
    const double fx = std::clamp(x - 0.5, 0.0, static_cast<double>(img.width() - 1));
    const double fy = std::clamp(y - 0.5, 0.0, static_cast<double>(img.height() - 1));
    const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
    const int x1 = std::min(x0 + 1, img.width() - 1), y1 = std::min(y0 + 1, img.height() - 1);
    const float ax = static_cast<float>(fx - x0), ay = static_cast<float>(fy - y0);
    return (1 - ay) * ((1 - ax) * img.at(x0, y0) + ax * img.at(x1, y0)) +
           ay * ((1 - ax) * img.at(x0, y1) + ax * img.at(x1, y1));
}

// Mean gradient magnitude across a circle (radial derivative of the luminance, sampled at 360 angles).
double edgeStrength(const cv::Mat& lum, double cx, double cy, double r) {
    double s = 0.0;
    for (int k = 0; k < 360; ++k) {
        const double a = k * TWO_PI / 360.0, c = std::cos(a), sn = std::sin(a);
        auto at = [&](double rr) {
            const int x = std::clamp(static_cast<int>(cx + rr * c), 0, lum.cols - 1),
                      y = std::clamp(static_cast<int>(cy + rr * sn), 0, lum.rows - 1);
            return static_cast<double>(lum.at<float>(y, x));
        };
        s += std::abs(at(r - 1.5) - at(r + 1.5));
    }
    return s / 360.0;
}

}  // namespace

Circle parseCircle(const std::string& text, const std::string& what) {
    Circle c;
    char a = 0, b = 0;
    std::istringstream in(text);
    if (!(in >> c.cx >> a >> c.cy >> b >> c.radius) || a != ',' || b != ',' || !(in >> std::ws).eof())
        throw Error(what + ": expected CX,CY,R in pixels, got '" + text + "'");
    return c;
}

Circle detectBall(const ImageRGB& photo, const std::string& howToGive) {
    if (photo.width() < 16 || photo.height() < 16)
        throw Error("ball detection needs an image of at least 16x16 pixels");
    // Luminance, log-compressed so that an HDR ball's bright reflections do not dominate the edges.
    cv::Mat lum(photo.height(), photo.width(), CV_32F);
    for (int y = 0; y < photo.height(); ++y)
        for (int x = 0; x < photo.width(); ++x)
            lum.at<float>(y, x) = std::log1p(std::max(0.0f, luminance(photo.at(x, y))));
    double lo, hi;
    cv::minMaxLoc(lum, &lo, &hi);
    cv::Mat grey;
    lum.convertTo(grey, CV_8U, hi > lo ? 255.0 / (hi - lo) : 1.0, hi > lo ? -lo * 255.0 / (hi - lo) : 0.0);
    cv::equalizeHist(grey, grey);  // a dark ball on a dark backdrop still has an outline
    cv::GaussianBlur(grey, grey, cv::Size(5, 5), 1.5);
    const int side = std::min(photo.width(), photo.height());
    std::vector<cv::Vec3f> circles;
    cv::HoughCircles(grey, circles, cv::HOUGH_GRADIENT, 1.0, side / 2.0, 120.0, 30.0, side / 6, side / 2 + 2);
    if (circles.empty())
        throw Error(
            "no mirror ball found in the image (no circle between a sixth of and the whole shorter side); " +
            howToGive);
    // Refine the strongest around its Hough estimate: centre and radius in quarter-pixel steps.
    Circle best{circles[0][0] + 0.5, circles[0][1] + 0.5, circles[0][2]};
    // Hough's estimate may reach past the edge when the ball fills the frame.
    best.radius = std::min({best.radius, best.cx + 0.5, best.cy + 0.5, photo.width() + 0.5 - best.cx,
                            photo.height() + 0.5 - best.cy});
    double bestScore = edgeStrength(lum, best.cx, best.cy, best.radius);
    for (double step : {2.0, 1.0, 0.5, 0.25}) {
        bool improved = true;
        while (improved) {
            improved = false;
            for (const glm::dvec3& d :
                 {glm::dvec3(step, 0, 0), glm::dvec3(-step, 0, 0), glm::dvec3(0, step, 0),
                  glm::dvec3(0, -step, 0), glm::dvec3(0, 0, step), glm::dvec3(0, 0, -step)}) {
                const Circle c{best.cx + d.x, best.cy + d.y, best.radius + d.z};
                // The ball stays inside the photograph (as cropBall requires).
                if (c.cx - c.radius < -0.5 || c.cy - c.radius < -0.5 ||
                    c.cx + c.radius > photo.width() + 0.5 || c.cy + c.radius > photo.height() + 0.5)
                    continue;
                const double s = edgeStrength(lum, c.cx, c.cy, c.radius);
                if (s > bestScore + 1e-9) {
                    best = c;
                    bestScore = s;
                    improved = true;
                }
            }
        }
    }
    return best;
}

envmap::EnvMap cropBall(const ImageRGB& photo, const Circle& c, int side) {
    if (!(c.radius >= 2.0))
        throw Error("the ball's radius must be at least 2 pixels (got " + std::to_string(c.radius) + ")");
    if (c.cx - c.radius < -0.5 || c.cy - c.radius < -0.5 || c.cx + c.radius > photo.width() + 0.5 ||
        c.cy + c.radius > photo.height() + 0.5) {
        char text[160];
        std::snprintf(text, sizeof text,
                      "the ball's circle (centre %.2f, %.2f, radius %.2f) leaves the %dx%d image", c.cx, c.cy,
                      c.radius, photo.width(), photo.height());
        throw Error(text);
    }
    const int n = side > 0 ? side : static_cast<int>(std::ceil(2.0 * c.radius));
    ImageRGB ball(n, n, glm::vec3(0.0f));
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const double u = 2.0 * (x + 0.5) / n - 1.0, v = 2.0 * (y + 0.5) / n - 1.0;
            if (u * u + v * v > 1.0) continue;
            ball.at(x, y) = samplePhoto(photo, c.cx + u * c.radius, c.cy + v * c.radius);
        }
    return envmap::EnvMap(std::move(ball), envmap::Projection::MirrorBall);
}

float ballWeight(const glm::vec3& d, const BallWeights& w) {
    const double theta = std::acos(std::clamp(
        static_cast<double>(d.z) / std::max(1e-12, static_cast<double>(glm::length(d))), -1.0, 1.0));
    if (theta < w.cameraCap || theta > w.rimLimit) return 0.0f;
    return static_cast<float>(std::cos(0.5 * theta));
}

Unwrapped unwrapBalls(const std::vector<BallView>& views, int width, const BallWeights& w) {
    if (views.empty()) throw Error("unwrapping needs at least one mirror ball");
    if (width < 4 || width % 2) throw Error("the unwrapped environment's width must be even and at least 4");
    for (const BallView& v : views)
        if (v.ball.projection() != envmap::Projection::MirrorBall)
            throw Error("unwrapping needs mirror-ball images");
    ImageRGB out(width, width / 2);
    Image<float> weight(width, width / 2, 0.0f);
    const envmap::EnvMap grid(ImageRGB(width, width / 2), envmap::Projection::LatLong);
    for (int y = 0; y < out.height(); ++y)
        for (int x = 0; x < out.width(); ++x) {
            glm::vec3 d;
            grid.texelDirection(x, y, d);
            glm::vec3 sum(0.0f), fallback(0.0f);
            float total = 0.0f, bestOpen = -1.0f;
            for (const BallView& v : views) {
                // The world direction in this ball's camera frame: rotateY(d, -yaw).
                const float c = std::cos(v.yaw), s = std::sin(v.yaw);
                const glm::vec3 local(c * d.x - s * d.z, d.y, s * d.x + c * d.z);
                const glm::vec3 radiance = v.ball.sample(local);
                const float wt = ballWeight(local, w);
                sum += wt * radiance;
                total += wt;
                // Without confidence anywhere: the ball that sees it farthest from its rim.
                const float open = static_cast<float>(local.z);
                if (open > bestOpen) bestOpen = open, fallback = radiance;
            }
            out.at(x, y) = total > 0.0f ? sum / total : fallback;
            weight.at(x, y) = total;
        }
    return {envmap::EnvMap(std::move(out), envmap::Projection::LatLong), std::move(weight)};
}

}  // namespace arlight::capture
