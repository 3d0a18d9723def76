#include "arlight/envmap/Projection.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "arlight/core/Error.h"
#include "arlight/core/Math.h"

namespace arlight::envmap {

namespace {

struct CrossCell {
    int col, row;
    bool rotated;  // 180 degrees (the +Z face of the vertical cross)
};

// Cell of each face in a cross, in face order +X, -X, +Y, -Y, +Z, -Z.
constexpr std::array<CrossCell, 6> kHorizontal = {
    {{2, 1, false}, {0, 1, false}, {1, 0, false}, {1, 2, false}, {3, 1, false}, {1, 1, false}}};
constexpr std::array<CrossCell, 6> kVertical = {
    {{2, 1, false}, {0, 1, false}, {1, 0, false}, {1, 2, false}, {1, 3, true}, {1, 1, false}}};

const std::array<CrossCell, 6>& cells(Projection p) {
    return p == Projection::HorizontalCross ? kHorizontal : kVertical;
}

}  // namespace

std::string_view cubeFaceTag(CubeFace face) {
    static constexpr std::string_view tags[] = {"px", "nx", "py", "ny", "pz", "nz"};
    return tags[static_cast<int>(face)];
}

std::string_view projectionName(Projection p) {
    switch (p) {
        case Projection::LatLong:
            return "latlong";
        case Projection::MirrorBall:
            return "mirrorball";
        case Projection::Angular:
            return "angular";
        case Projection::HorizontalCross:
            return "hcross";
        case Projection::VerticalCross:
            return "vcross";
    }
    return "?";
}

bool parseProjection(std::string_view name, Projection& out) {
    if (name == "latlong" || name == "equirect")
        out = Projection::LatLong;
    else if (name == "mirrorball" || name == "ball")
        out = Projection::MirrorBall;
    else if (name == "angular")
        out = Projection::Angular;
    else if (name == "hcross" || name == "cross")
        out = Projection::HorizontalCross;
    else if (name == "vcross")
        out = Projection::VerticalCross;
    else
        return false;
    return true;
}

std::optional<Projection> parseProjectionOrAuto(std::string_view name, std::string_view what) {
    if (name == "auto") return std::nullopt;
    Projection p;
    if (!parseProjection(name, p))
        throw Error(std::string(what) + ": unknown projection '" + std::string(name) + "'");
    return p;
}

glm::ivec2 projectionAspect(Projection p) {
    switch (p) {
        case Projection::LatLong:
            return {2, 1};
        case Projection::HorizontalCross:
            return {4, 3};
        case Projection::VerticalCross:
            return {3, 4};
        default:
            return {1, 1};
    }
}

void cubeFaceBasis(CubeFace face, glm::vec3& f, glm::vec3& r, glm::vec3& u) {
    f = {0, 0, -1};
    r = {1, 0, 0};
    u = {0, 1, 0};
    switch (face) {
        case CubeFace::PosX:
            f = {1, 0, 0};
            r = {0, 0, 1};
            u = {0, 1, 0};
            break;
        case CubeFace::NegX:
            f = {-1, 0, 0};
            r = {0, 0, -1};
            u = {0, 1, 0};
            break;
        case CubeFace::PosY:
            f = {0, 1, 0};
            r = {1, 0, 0};
            u = {0, 0, 1};
            break;
        case CubeFace::NegY:
            f = {0, -1, 0};
            r = {1, 0, 0};
            u = {0, 0, -1};
            break;
        case CubeFace::PosZ:
            f = {0, 0, 1};
            r = {-1, 0, 0};
            u = {0, 1, 0};
            break;
        case CubeFace::NegZ:
            f = {0, 0, -1};
            r = {1, 0, 0};
            u = {0, 1, 0};
            break;
    }
}

glm::vec3 cubeFaceDirection(CubeFace face, float s, float t) {
    glm::vec3 f(0.0f), r(0.0f), u(0.0f);
    cubeFaceBasis(face, f, r, u);
    return glm::normalize(f + (2.0f * s - 1.0f) * r + (1.0f - 2.0f * t) * u);
}

CubeFace directionToCubeFace(const glm::vec3& d, float& s, float& t) {
    const glm::vec3 a = glm::abs(d);
    CubeFace face;
    if (a.x >= a.y && a.x >= a.z)
        face = d.x >= 0 ? CubeFace::PosX : CubeFace::NegX;
    else if (a.y >= a.z)
        face = d.y >= 0 ? CubeFace::PosY : CubeFace::NegY;
    else
        face = d.z >= 0 ? CubeFace::PosZ : CubeFace::NegZ;
    glm::vec3 f(0.0f), r(0.0f), u(0.0f);
    cubeFaceBasis(face, f, r, u);
    const float m = glm::dot(d, f);
    s = std::clamp(0.5f * (glm::dot(d, r) / m + 1.0f), 0.0f, 1.0f);
    t = std::clamp(0.5f * (1.0f - glm::dot(d, u) / m), 0.0f, 1.0f);
    return face;
}

glm::vec2 directionToUv(Projection p, const glm::vec3& dIn) {
    const glm::vec3 d = glm::normalize(dIn);
    switch (p) {
        case Projection::LatLong: {
            const float u = 0.5f + std::atan2(d.z, d.x) / static_cast<float>(TWO_PI);
            return {u, std::acos(std::clamp(d.y, -1.0f, 1.0f)) / PI_F};
        }
        case Projection::MirrorBall: {
            const glm::vec3 h = d + glm::vec3(0, 0, 1);
            const float len = glm::length(h);
            if (len < 1e-7f) return {1.0f, 0.5f};  // -Z: the whole rim; pick its right-most point
            const glm::vec3 n = h / len;
            return {0.5f * (n.x + 1.0f), 0.5f * (1.0f - n.y)};
        }
        case Projection::Angular: {
            const float theta = std::acos(std::clamp(-d.z, -1.0f, 1.0f));
            const float rxy = std::sqrt(d.x * d.x + d.y * d.y);
            const float r = theta / PI_F;
            const float x = rxy > 1e-9f ? r * d.x / rxy : (theta > 1.0f ? r : 0.0f);
            const float y = rxy > 1e-9f ? r * d.y / rxy : 0.0f;
            return {0.5f * (x + 1.0f), 0.5f * (1.0f - y)};
        }
        case Projection::HorizontalCross:
        case Projection::VerticalCross: {
            float s, t;
            const CubeFace face = directionToCubeFace(d, s, t);
            const CrossCell c = cells(p)[static_cast<std::size_t>(face)];
            if (c.rotated) {
                s = 1.0f - s;
                t = 1.0f - t;
            }
            const glm::ivec2 a = projectionAspect(p);
            return {(static_cast<float>(c.col) + s) / static_cast<float>(a.x),
                    (static_cast<float>(c.row) + t) / static_cast<float>(a.y)};
        }
    }
    return {0, 0};
}

bool uvToDirection(Projection p, const glm::vec2& uv, glm::vec3& d) {
    switch (p) {
        case Projection::LatLong: {
            const float phi = static_cast<float>(TWO_PI) * (uv.x - 0.5f);
            const float theta = PI_F * std::clamp(uv.y, 0.0f, 1.0f);
            d = {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
            return true;
        }
        case Projection::MirrorBall: {
            const float x = 2.0f * uv.x - 1.0f, y = 1.0f - 2.0f * uv.y;
            const float r2 = x * x + y * y;
            if (r2 > 1.0f) return false;
            const float nz = std::sqrt(1.0f - r2);
            d = glm::normalize(glm::vec3(2.0f * nz * x, 2.0f * nz * y, 2.0f * nz * nz - 1.0f));
            return true;
        }
        case Projection::Angular: {
            const float x = 2.0f * uv.x - 1.0f, y = 1.0f - 2.0f * uv.y;
            const float r = std::sqrt(x * x + y * y);
            if (r > 1.0f) return false;
            if (r < 1e-9f) {
                d = {0, 0, -1};
                return true;
            }
            const float theta = PI_F * r, s = std::sin(theta) / r;
            d = glm::normalize(glm::vec3(x * s, y * s, -std::cos(theta)));
            return true;
        }
        case Projection::HorizontalCross:
        case Projection::VerticalCross: {
            const glm::ivec2 a = projectionAspect(p);
            const float fx = uv.x * static_cast<float>(a.x), fy = uv.y * static_cast<float>(a.y);
            const int col = std::clamp(static_cast<int>(std::floor(fx)), 0, a.x - 1);
            const int row = std::clamp(static_cast<int>(std::floor(fy)), 0, a.y - 1);
            const auto& cs = cells(p);
            for (int f = 0; f < 6; ++f) {
                const CrossCell c = cs[static_cast<std::size_t>(f)];
                if (c.col != col || c.row != row) continue;
                float s = fx - static_cast<float>(col), t = fy - static_cast<float>(row);
                if (c.rotated) {
                    s = 1.0f - s;
                    t = 1.0f - t;
                }
                d = cubeFaceDirection(static_cast<CubeFace>(f), s, t);
                return true;
            }
            return false;
        }
    }
    return false;
}

}  // namespace arlight::envmap
