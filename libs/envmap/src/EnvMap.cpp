#include "arlight/envmap/EnvMap.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <string>

#include "arlight/core/Error.h"
#include "arlight/core/Math.h"
#include "arlight/core/Parallel.h"
#include "arlight/io/ImageIO.h"

namespace arlight::envmap {
namespace fs = std::filesystem;

namespace {

// Area of {X in [0, x], Y in [0, y]} inside the unit disc, for x, y >= 0.
double quadrantDiscArea(double x, double y) {
    x = std::min(x, 1.0);
    y = std::min(y, 1.0);
    auto S = [](double t) {
        return 0.5 * (t * std::sqrt(std::max(0.0, 1.0 - t * t)) + std::asin(t));
    };                                                        // int_0^t sqrt(1-X^2)
    const double xc = std::sqrt(std::max(0.0, 1.0 - y * y));  // where the circle's height equals y
    const double m = std::min(x, xc);
    return y * m + S(x) - S(m);
}

// Signed extension so that rectangle areas follow by inclusion-exclusion.
double discAreaBelow(double x, double y) {
    const double s = (x < 0 ? -1.0 : 1.0) * (y < 0 ? -1.0 : 1.0);
    return s * quadrantDiscArea(std::abs(x), std::abs(y));
}

// Exact area of [x0, x1] x [y0, y1] inside the unit disc.
double rectDiscArea(double x0, double y0, double x1, double y1) {
    return discAreaBelow(x1, y1) - discAreaBelow(x0, y1) - discAreaBelow(x1, y0) + discAreaBelow(x0, y0);
}

// Solid angle subtended by the part of a cube face [0, a] x [0, b] (face at distance 1).
double cubeCornerSolidAngle(double a, double b) {
    return std::atan2(a * b, std::sqrt(a * a + b * b + 1.0));
}

// Solid angle of the rectangle [x0, x1] x [y0, y1] clipped to the unit disc, in the angular map. There
// dOmega = pi sin(pi r) dr dphi = dG dphi with G(r) = 1 - cos(pi r), so by Green's theorem the solid
// angle is the boundary integral of G dphi. On the rim G = 2, and the rim arcs' total angle is the
// region's winding angle minus the straight edges' angle, so only the (smooth) straight edges inside
// the disc need a quadrature.
double angularTexelSolidAngle(double x0, double y0, double x1, double y1, int depth = 0) {
    const bool allInside = x0 * x0 + y0 * y0 <= 1.0 && x1 * x1 + y0 * y0 <= 1.0 && x0 * x0 + y1 * y1 <= 1.0 &&
                           x1 * x1 + y1 * y1 <= 1.0;
    const bool touchesOrigin = x0 <= 0.0 && 0.0 <= x1 && y0 <= 0.0 && 0.0 <= y1;
    if (!allInside && touchesOrigin && depth < 8) {
        // A texel that reaches both the centre and the rim (images of a few texels): split it.
        const double mx = 0.5 * (x0 + x1), my = 0.5 * (y0 + y1);
        return angularTexelSolidAngle(x0, y0, mx, my, depth + 1) +
               angularTexelSolidAngle(mx, y0, x1, my, depth + 1) +
               angularTexelSolidAngle(x0, my, mx, y1, depth + 1) +
               angularTexelSolidAngle(mx, my, x1, y1, depth + 1);
    }
    static const double gx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                 -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                 0.7966664774136267,  0.9602898564975363};
    static const double gw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                 0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                 0.2223810344533745, 0.1012285362903763};
    const double px[5] = {x0, x1, x1, x0, x0}, py[5] = {y0, y0, y1, y1, y0};  // counter-clockwise
    double edgeG = 0.0, edgeAngle = 0.0;
    bool anyInside = false;
    for (int e = 0; e < 4; ++e) {
        const double ax = px[e], ay = py[e], dx = px[e + 1] - ax, dy = py[e + 1] - ay;
        // Part of the edge inside the disc: |A + t D|^2 <= 1.
        const double qa = dx * dx + dy * dy, qb = 2.0 * (ax * dx + ay * dy), qc = ax * ax + ay * ay - 1.0;
        const double disc = qb * qb - 4.0 * qa * qc;
        if (disc <= 0.0) continue;
        const double sq = std::sqrt(disc);
        const double t0 = std::max(0.0, (-qb - sq) / (2.0 * qa)), t1 = std::min(1.0, (-qb + sq) / (2.0 * qa));
        if (t1 <= t0) continue;
        anyInside = true;
        const double sx = ax + t0 * dx, sy = ay + t0 * dy, ex = ax + t1 * dx, ey = ay + t1 * dy;
        edgeAngle += std::atan2(sx * ey - sy * ex, sx * ex + sy * ey);
        const double cross = ax * dy - ay * dx;  // x y' - y x', constant along the edge
        double sum = 0.0;
        for (int i = 0; i < 8; ++i) {
            const double t = 0.5 * (t0 + t1) + 0.5 * (t1 - t0) * gx[i];
            const double qx = ax + t * dx, qy = ay + t * dy, r2 = qx * qx + qy * qy;
            const double r = std::sqrt(r2);
            const double g = r2 < 1e-12 ? PI * PI / 2.0 : (1.0 - std::cos(PI * r)) / r2;
            sum += gw[i] * g * cross;
        }
        edgeG += 0.5 * (t1 - t0) * sum;
    }
    if (allInside) return edgeG;                           // no rim arc
    if (!anyInside) return touchesOrigin ? FOUR_PI : 0.0;  // a texel larger than the disc, or outside it
    const double winding = touchesOrigin ? TWO_PI : 0.0;
    return edgeG + 2.0 * (winding - edgeAngle);
}

}  // namespace

EnvMap::EnvMap(ImageRGB image, Projection projection) : mImage(std::move(image)), mProjection(projection) {
    if (mImage.empty()) throw Error("environment map: empty image");
}

bool EnvMap::texelDirection(int x, int y, glm::vec3& d) const {
    glm::vec2 uv((static_cast<float>(x) + 0.5f) / static_cast<float>(width()),
                 (static_cast<float>(y) + 0.5f) / static_cast<float>(height()));
    if (uvToDirection(mProjection, uv, d)) return true;
    if (mProjection != Projection::MirrorBall && mProjection != Projection::Angular) return false;
    // A rim texel whose centre lies just outside the disc still covers part of it: use the rim point.
    if (texelSolidAngle(x, y) <= 0.0) return false;
    const glm::vec2 c = uv - glm::vec2(0.5f);
    uv = glm::vec2(0.5f) + c * (0.4999f / glm::length(c));
    return uvToDirection(mProjection, uv, d);
}

double EnvMap::texelSolidAngle(int x, int y) const {
    const double W = width(), H = height();
    switch (mProjection) {
        case Projection::LatLong: {
            const double t0 = PI * y / H, t1 = PI * (y + 1) / H;
            return (TWO_PI / W) * (std::cos(t0) - std::cos(t1));
        }
        case Projection::MirrorBall: {
            // dOmega = 4 dA in the unit-disc coordinates x = 2u - 1, y = 1 - 2v.
            const double x0 = 2.0 * x / W - 1.0, x1 = 2.0 * (x + 1) / W - 1.0;
            const double y0 = 1.0 - 2.0 * (y + 1) / H, y1 = 1.0 - 2.0 * y / H;
            return 4.0 * rectDiscArea(x0, y0, x1, y1);
        }
        case Projection::Angular: {
            const double x0 = 2.0 * x / W - 1.0, x1 = 2.0 * (x + 1) / W - 1.0;
            const double y0 = 1.0 - 2.0 * (y + 1) / H, y1 = 1.0 - 2.0 * y / H;
            return angularTexelSolidAngle(x0, y0, x1, y1);
        }
        case Projection::HorizontalCross:
        case Projection::VerticalCross: {
            const glm::ivec2 a = projectionAspect(mProjection);
            const int face = width() / a.x;
            glm::vec3 d;
            if (!texelDirection(x, y, d)) return 0.0;
            const int fx = x % face, fy = y % face;
            const double s0 = 2.0 * fx / face - 1.0, s1 = 2.0 * (fx + 1) / face - 1.0;
            const double t0 = 2.0 * fy / face - 1.0, t1 = 2.0 * (fy + 1) / face - 1.0;
            return cubeCornerSolidAngle(s1, t1) - cubeCornerSolidAngle(s0, t1) -
                   cubeCornerSolidAngle(s1, t0) + cubeCornerSolidAngle(s0, t0);
        }
    }
    return 0.0;
}

glm::vec3 EnvMap::sample(const glm::vec3& dir) const {
    const int W = width(), H = height();
    if (mProjection == Projection::HorizontalCross || mProjection == Projection::VerticalCross) {
        // Bilinear inside the face, clamped at the face's edges.
        const glm::vec3 d = glm::normalize(dir);
        const glm::vec2 uv = directionToUv(mProjection, d);
        const glm::ivec2 a = projectionAspect(mProjection);
        const int side = W / a.x;
        const int col = std::min(static_cast<int>(uv.x * a.x), a.x - 1),
                  row = std::min(static_cast<int>(uv.y * a.y), a.y - 1);
        const float fx = uv.x * W - 0.5f - static_cast<float>(col * side),
                    fy = uv.y * H - 0.5f - static_cast<float>(row * side);
        const float cx = std::clamp(fx, 0.0f, static_cast<float>(side - 1)),
                    cy = std::clamp(fy, 0.0f, static_cast<float>(side - 1));
        const int x0 = static_cast<int>(cx), y0 = static_cast<int>(cy);
        const int x1 = std::min(x0 + 1, side - 1), y1 = std::min(y0 + 1, side - 1);
        const float tx = cx - static_cast<float>(x0), ty = cy - static_cast<float>(y0);
        auto at = [&](int x, int y) { return mImage.at(col * side + x, row * side + y); };
        return (1 - ty) * ((1 - tx) * at(x0, y0) + tx * at(x1, y0)) +
               ty * ((1 - tx) * at(x0, y1) + tx * at(x1, y1));
    }
    const glm::vec2 uv = directionToUv(mProjection, dir);
    const float fx = uv.x * static_cast<float>(W) - 0.5f, fy = uv.y * static_cast<float>(H) - 0.5f;
    const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
    const float tx = fx - static_cast<float>(x0), ty = fy - static_cast<float>(y0);
    const bool wrap = mProjection == Projection::LatLong;
    auto at = [&](int x, int y) {
        x = wrap ? ((x % W) + W) % W : std::clamp(x, 0, W - 1);
        y = std::clamp(y, 0, H - 1);
        return mImage.at(x, y);
    };
    return (1 - ty) * ((1 - tx) * at(x0, y0) + tx * at(x0 + 1, y0)) +
           ty * ((1 - tx) * at(x0, y0 + 1) + tx * at(x0 + 1, y0 + 1));
}

int EnvMap::sizeParameter() const {
    switch (mProjection) {
        case Projection::HorizontalCross:
            return width() / 4;
        case Projection::VerticalCross:
            return width() / 3;
        default:
            return width();
    }
}

glm::ivec2 imageSizeFor(Projection p, int size) {
    switch (p) {
        case Projection::LatLong:
            return {size, std::max(1, size / 2)};
        case Projection::HorizontalCross:
            return {4 * size, 3 * size};
        case Projection::VerticalCross:
            return {3 * size, 4 * size};
        default:
            return {size, size};
    }
}

EnvMap EnvMap::convert(Projection to, int size) const {
    if (size < 1 || size > 16384)
        throw Error("environment conversion: size " + std::to_string(size) + " is out of range (1..16384)");
    const glm::ivec2 dims = imageSizeFor(to, size);
    const std::int64_t pixels = static_cast<std::int64_t>(dims.x) * dims.y, budget = io::pixelBudget();
    if (pixels > budget)
        throw Error("environment conversion: a " + std::string(projectionName(to)) + " map of " +
                    std::to_string(dims.x) + "x" + std::to_string(dims.y) +
                    " is beyond the pixel budget of " + std::to_string(budget) + " (ARLIGHT_MAX_PIXELS)");
    ImageRGB out(dims.x, dims.y, glm::vec3(0.0f));
    // Supersampling: enough samples per output texel to cover the input texels it spans.
    const double ratio = static_cast<double>(width()) * height() / (static_cast<double>(dims.x) * dims.y);
    const int k = std::clamp(static_cast<int>(std::ceil(std::sqrt(ratio) * 1.5)), 1, 8);
    parallelFor(dims.y, [&](std::int64_t yy) {
        const int y = static_cast<int>(yy);
        for (int x = 0; x < dims.x; ++x) {
            glm::vec3 sum(0.0f);
            int n = 0;
            for (int j = 0; j < k; ++j)
                for (int i = 0; i < k; ++i) {
                    const glm::vec2 uv(
                        (static_cast<float>(x) + (static_cast<float>(i) + 0.5f) / static_cast<float>(k)) /
                            static_cast<float>(dims.x),
                        (static_cast<float>(y) + (static_cast<float>(j) + 0.5f) / static_cast<float>(k)) /
                            static_cast<float>(dims.y));
                    glm::vec3 d;
                    if (!uvToDirection(to, uv, d)) continue;
                    sum += sample(d);
                    ++n;
                }
            out.at(x, y) = n > 0 ? sum / static_cast<float>(n) : glm::vec3(0.0f);
        }
    });
    return EnvMap(std::move(out), to);
}

EnvMap EnvMap::rotatedY(float radians) const {
    ImageRGB out(width(), height(), glm::vec3(0.0f));
    parallelFor(height(), [&](std::int64_t yy) {
        const int y = static_cast<int>(yy);
        for (int x = 0; x < width(); ++x) {
            glm::vec3 d;
            if (texelDirection(x, y, d)) out.at(x, y) = sample(rotateY(d, -radians));
        }
    });
    return EnvMap(std::move(out), mProjection);
}

glm::dvec3 EnvMap::integral() const {
    glm::dvec3 sum(0.0);
    for (int y = 0; y < height(); ++y)
        for (int x = 0; x < width(); ++x) sum += glm::dvec3(mImage.at(x, y)) * texelSolidAngle(x, y);
    return sum;
}

std::optional<Projection> guessProjection(int w, int h) {
    if (w == 2 * h) return Projection::LatLong;
    if (w == h) return Projection::MirrorBall;
    if (3 * w == 4 * h) return Projection::HorizontalCross;
    if (4 * w == 3 * h) return Projection::VerticalCross;
    return std::nullopt;
}

namespace {

fs::path facePath(const fs::path& pattern, CubeFace face) {
    std::string s = pattern.string();
    const auto pos = s.find("{face}");
    s.replace(pos, 6, std::string(cubeFaceTag(face)));
    return s;
}

}  // namespace

EnvMap loadEnvMap(const fs::path& path, std::optional<Projection> projection) {
    if (path.string().find("{face}") != std::string::npos) {
        ImageRGB cross;
        int side = 0;
        for (int f = 0; f < 6; ++f) {
            const fs::path fp = facePath(path, static_cast<CubeFace>(f));
            const ImageRGB face = toRgb(io::readImage(fp));
            if (face.width() != face.height()) fail(fp.string(), "cube face is not square");
            if (f == 0) {
                side = face.width();
                cross = ImageRGB(4 * side, 3 * side, glm::vec3(0.0f));
            } else if (face.width() != side) {
                fail(fp.string(), "cube face size differs from " + facePath(path, CubeFace::PosX).string());
            }
            // Faces of the horizontal cross are stored unrotated.
            const glm::vec2 uv = directionToUv(Projection::HorizontalCross,
                                               cubeFaceDirection(static_cast<CubeFace>(f), 0.5f, 0.5f));
            const int col = static_cast<int>(uv.x * 4), row = static_cast<int>(uv.y * 3);
            for (int y = 0; y < side; ++y)
                for (int x = 0; x < side; ++x) cross.at(col * side + x, row * side + y) = face.at(x, y);
        }
        return EnvMap(std::move(cross), Projection::HorizontalCross);
    }
    ImageRGB img = toRgb(io::readImage(path));
    std::optional<Projection> p = projection ? projection : guessProjection(img.width(), img.height());
    if (!p)
        fail(path.string(),
             "cannot tell the projection of a " + std::to_string(img.width()) + "x" +
                 std::to_string(img.height()) +
                 " environment (expected 2:1 lat-long, 1:1 mirror ball or angular, 4:3 or 3:4 cross)");
    const glm::ivec2 a = projectionAspect(*p);
    if (img.width() * a.y != img.height() * a.x)
        fail(path.string(), "a " + std::string(projectionName(*p)) + " environment must be " +
                                std::to_string(a.x) + ":" + std::to_string(a.y) + ", this one is " +
                                std::to_string(img.width()) + "x" + std::to_string(img.height()));
    return EnvMap(std::move(img), *p);
}

void saveEnvMap(const fs::path& path, const EnvMap& env) {
    auto rgba = [](const ImageRGB& img) {
        ImageRGBA out(img.width(), img.height());
        for (std::size_t i = 0; i < img.size(); ++i) out.data()[i] = glm::vec4(img.data()[i], 1.0f);
        return out;
    };
    if (path.string().find("{face}") != std::string::npos) {
        const int faceSide = env.projection() == Projection::LatLong ? env.width() / 4 : env.width() / 2;
        const EnvMap cross = env.projection() == Projection::HorizontalCross
                                 ? env
                                 : env.convert(Projection::HorizontalCross, std::max(1, faceSide));
        const int side = cross.width() / 4;
        for (int f = 0; f < 6; ++f) {
            ImageRGBA face(side, side);
            const glm::vec2 uv = directionToUv(Projection::HorizontalCross,
                                               cubeFaceDirection(static_cast<CubeFace>(f), 0.5f, 0.5f));
            const int col = static_cast<int>(uv.x * 4), row = static_cast<int>(uv.y * 3);
            for (int y = 0; y < side; ++y)
                for (int x = 0; x < side; ++x)
                    face.at(x, y) = glm::vec4(cross.image().at(col * side + x, row * side + y), 1.0f);
            io::writeImage(facePath(path, static_cast<CubeFace>(f)), face, io::ExrPixelType::Float);
        }
        return;
    }
    io::writeImage(path, rgba(env.image()), io::ExrPixelType::Float);
}

}  // namespace arlight::envmap
