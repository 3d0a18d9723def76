#include "arlight/envmap/Prefilter.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "arlight/core/Error.h"
#include "arlight/core/Math.h"
#include "arlight/core/Parallel.h"

namespace arlight::envmap {

glm::vec2 hammersley(unsigned i, unsigned n) {
    unsigned bits = i;
    bits = (bits << 16u) | (bits >> 16u);
    bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
    bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
    bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
    bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
    return {static_cast<float>(i) / static_cast<float>(n),
            static_cast<float>(bits) * 2.3283064365386963e-10f};
}

double ggxD(double NoH, double alpha) {
    const double a2 = alpha * alpha;
    const double d = NoH * NoH * (a2 - 1.0) + 1.0;
    return a2 / (PI * d * d);
}

double smithGgxCorrelatedV(double NoV, double NoL, double alpha) {
    const double a2 = alpha * alpha;
    const double gv = NoL * std::sqrt(NoV * NoV * (1.0 - a2) + a2);
    const double gl = NoV * std::sqrt(NoL * NoL * (1.0 - a2) + a2);
    return 0.5 / (gv + gl);
}

namespace {

// GGX half vector for sample xi around +Z (tangent space).
glm::vec3 importanceSampleGgx(const glm::vec2& xi, float alpha) {
    const float phi = static_cast<float>(TWO_PI) * xi.x;
    const float cosTheta = std::sqrt((1.0f - xi.y) / (1.0f + (alpha * alpha - 1.0f) * xi.y));
    const float sinTheta = std::sqrt(std::max(0.0f, 1.0f - cosTheta * cosTheta));
    return {sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta};
}

void tangentFrame(const glm::vec3& n, glm::vec3& t, glm::vec3& b) {
    const glm::vec3 up = std::abs(n.y) < 0.999f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    t = glm::normalize(glm::cross(up, n));
    b = glm::cross(n, t);
}

ImageRGB downsample2(const ImageRGB& src) {
    const int s = std::max(1, src.width() / 2);
    ImageRGB out(s, s);
    for (int y = 0; y < s; ++y)
        for (int x = 0; x < s; ++x) {
            const int x0 = std::min(2 * x, src.width() - 1), x1 = std::min(2 * x + 1, src.width() - 1);
            const int y0 = std::min(2 * y, src.height() - 1), y1 = std::min(2 * y + 1, src.height() - 1);
            out.at(x, y) = 0.25f * (src.at(x0, y0) + src.at(x1, y0) + src.at(x0, y1) + src.at(x1, y1));
        }
    return out;
}

// A cube level of side `size` whose texel (x, y) of face f is texel(f, x, y); rows in parallel.
template <class F>
CubeLevel makeCubeLevel(int size, F&& texel) {
    CubeLevel faces;
    for (int f = 0; f < 6; ++f) {
        ImageRGB img(size, size);
        parallelFor(size, [&](std::int64_t y) {
            for (int x = 0; x < size; ++x)
                img.at(x, static_cast<int>(y)) = texel(static_cast<CubeFace>(f), x, static_cast<int>(y));
        });
        faces[static_cast<std::size_t>(f)] = std::move(img);
    }
    return faces;
}

}  // namespace

glm::vec3 sampleCube(const CubeLevel& level, const glm::vec3& d) {
    float s, t;
    const CubeFace face = directionToCubeFace(d, s, t);
    const ImageRGB& img = level[static_cast<std::size_t>(face)];
    const int n = img.width();
    const float fx = std::clamp(s * static_cast<float>(n) - 0.5f, 0.0f, static_cast<float>(n - 1));
    const float fy = std::clamp(t * static_cast<float>(n) - 0.5f, 0.0f, static_cast<float>(n - 1));
    const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
    const int x1 = std::min(x0 + 1, n - 1), y1 = std::min(y0 + 1, n - 1);
    const float tx = fx - static_cast<float>(x0), ty = fy - static_cast<float>(y0);
    return (1 - ty) * ((1 - tx) * img.at(x0, y0) + tx * img.at(x1, y0)) +
           ty * ((1 - tx) * img.at(x0, y1) + tx * img.at(x1, y1));
}

CubeLevel toCubeFaces(const EnvMap& env, int size) {
    // Supersample each face texel over the source texels it covers.
    const double texelsPerFaceTexel = static_cast<double>(env.width()) * env.height() / (6.0 * size * size);
    const int k = std::clamp(static_cast<int>(std::ceil(std::sqrt(texelsPerFaceTexel) * 1.5)), 1, 8);
    return makeCubeLevel(size, [&](CubeFace face, int x, int y) {
        glm::vec3 sum(0.0f);
        for (int j = 0; j < k; ++j)
            for (int i = 0; i < k; ++i) {
                const float s =
                    (static_cast<float>(x) + (static_cast<float>(i) + 0.5f) / static_cast<float>(k)) /
                    static_cast<float>(size);
                const float t =
                    (static_cast<float>(y) + (static_cast<float>(j) + 0.5f) / static_cast<float>(k)) /
                    static_cast<float>(size);
                sum += env.sample(cubeFaceDirection(face, s, t));
            }
        return sum / static_cast<float>(k * k);
    });
}

PrefilteredCube prefilterGgx(const EnvMap& env, int baseSize, int levels, int samples) {
    if (baseSize < 1 || (baseSize & (baseSize - 1)) != 0)
        throw Error("prefilter: base size must be a power of two");
    const int maxLevels = static_cast<int>(std::log2(baseSize)) + 1;
    levels = std::clamp(levels, 1, maxLevels);
    samples = std::max(samples, 1);

    // Source pyramid for mip-filtered sampling.
    std::vector<CubeLevel> source{toCubeFaces(env, baseSize)};
    while (source.back()[0].width() > 1) {
        CubeLevel next;
        for (int f = 0; f < 6; ++f)
            next[static_cast<std::size_t>(f)] = downsample2(source.back()[static_cast<std::size_t>(f)]);
        source.push_back(std::move(next));
    }
    const double baseTexelSolidAngle = FOUR_PI / (6.0 * baseSize * baseSize);

    PrefilteredCube out;
    out.levels.push_back(source[0]);
    for (int level = 1; level < levels; ++level) {
        const float roughness = static_cast<float>(level) / static_cast<float>(levels - 1);
        const float alpha = std::max(roughness * roughness, 1e-4f);
        const int size = std::max(1, baseSize >> level);
        CubeLevel faces = makeCubeLevel(size, [&](CubeFace face, int x, int y) {
            const glm::vec3 n =
                cubeFaceDirection(face, (static_cast<float>(x) + 0.5f) / static_cast<float>(size),
                                  (static_cast<float>(y) + 0.5f) / static_cast<float>(size));
            glm::vec3 t, b;
            tangentFrame(n, t, b);
            glm::dvec3 sum(0.0);
            double weight = 0.0;
            for (int i = 0; i < samples; ++i) {
                const glm::vec3 hl = importanceSampleGgx(
                    hammersley(static_cast<unsigned>(i), static_cast<unsigned>(samples)), alpha);
                const glm::vec3 h = hl.x * t + hl.y * b + hl.z * n;
                const float NoH = hl.z;
                const glm::vec3 l = 2.0f * NoH * h - n;  // reflect v = n about h
                const float NoL = glm::dot(n, l);
                if (NoL <= 0.0f) continue;
                // pdf(l) = D(h) NoH / (4 VoH) with v = n, so VoH = NoH: pdf = D / 4.
                const double pdf = ggxD(NoH, alpha) / 4.0;
                const double sampleSolidAngle = 1.0 / (samples * pdf + 1e-12);
                const double lod = std::clamp(0.5 * std::log2(sampleSolidAngle / baseTexelSolidAngle) + 1.0,
                                              0.0, static_cast<double>(source.size() - 1));
                const int l0 = static_cast<int>(lod);
                const int l1 = std::min(l0 + 1, static_cast<int>(source.size()) - 1);
                const float fl = static_cast<float>(lod - l0);
                const glm::vec3 c = (1.0f - fl) * sampleCube(source[static_cast<std::size_t>(l0)], l) +
                                    fl * sampleCube(source[static_cast<std::size_t>(l1)], l);
                sum += glm::dvec3(c) * static_cast<double>(NoL);
                weight += NoL;
            }
            return weight > 0.0 ? glm::vec3(sum / weight) : glm::vec3(0.0f);
        });
        out.levels.push_back(std::move(faces));
    }
    return out;
}

glm::vec2 integrateDfg(float NoV, float roughness, int samples) {
    const float alpha = std::max(roughness * roughness, 1e-4f);
    const glm::vec3 v(std::sqrt(std::max(0.0f, 1.0f - NoV * NoV)), 0.0f, NoV);
    double a = 0.0, b = 0.0;
    for (int i = 0; i < samples; ++i) {
        const glm::vec3 h =
            importanceSampleGgx(hammersley(static_cast<unsigned>(i), static_cast<unsigned>(samples)), alpha);
        const float VoH = glm::dot(v, h);
        const glm::vec3 l = 2.0f * VoH * h - v;
        const float NoL = l.z, NoH = h.z;
        if (NoL <= 0.0f || VoH <= 0.0f) continue;
        // f cos / pdf with pdf = D NoH / (4 VoH): V * 4 NoL VoH / NoH (D cancels).
        const double g = smithGgxCorrelatedV(NoV, NoL, alpha) * 4.0 * NoL * VoH / NoH;
        const double fc = std::pow(1.0 - VoH, 5.0);
        a += (1.0 - fc) * g;
        b += fc * g;
    }
    return {static_cast<float>(a / samples), static_cast<float>(b / samples)};
}

Image<glm::vec2> dfgTable(int size, int samples) {
    Image<glm::vec2> table(size, size);
    parallelFor(size, [&](std::int64_t yy) {
        const int y = static_cast<int>(yy);
        for (int x = 0; x < size; ++x) {
            const float NoV = (static_cast<float>(x) + 0.5f) / static_cast<float>(size);
            const float roughness = (static_cast<float>(y) + 0.5f) / static_cast<float>(size);
            table.at(x, y) = integrateDfg(NoV, roughness, samples);
        }
    });
    return table;
}

}  // namespace arlight::envmap
