#include "arlight/sh/Lights.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <numeric>
#include <optional>

#include "arlight/core/Color.h"
#include "arlight/core/Error.h"
#include "arlight/core/Math.h"
#include "arlight/envmap/Projection.h"
#include "arlight/sh/Irradiance.h"
#include "arlight/sh/Projection.h"

namespace arlight::sh {

namespace {

float lum(const glm::vec3& c) {
    return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

// Union-find over texel indices.
struct DisjointSets {
    std::vector<int> parent;
    explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    int find(int i) {
        while (parent[static_cast<std::size_t>(i)] != i) {
            parent[static_cast<std::size_t>(i)] =
                parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
            i = parent[static_cast<std::size_t>(i)];
        }
        return i;
    }
    void unite(int a, int b) {
        a = find(a), b = find(b);
        if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
};

}  // namespace

LightOptions parseLights(const std::string& text, const std::string& what) {
    LightOptions o;
    if (text == "auto") return o;
    if (text == "off") {
        o.maxLights = 0;
        return o;
    }
    std::size_t used = 0;
    int n = -1;
    try {
        n = std::stoi(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != text.size() || n < 0 || n > 64)
        throw Error(what + ": expected off, auto or a light count 0 to 64, got '" + text + "'");
    o.maxLights = n;
    return o;
}

double Light::halfAngle() const {
    return std::acos(std::clamp(1.0 - solidAngle / TWO_PI, -1.0, 1.0));
}

namespace {

// A connected region of texels brighter than the threshold, and the radiance of the non-bright ring
// around it (weighted by solid angle).
struct Region {
    std::vector<int> texels;
    glm::dvec3 ring{0.0};
    double ringWeight = 0.0;
};

// The regions of texels brighter than `threshold`, connected across the seam and the poles.
std::vector<Region> brightRegions(const envmap::EnvMap& env, const std::vector<double>& solid,
                                  float threshold) {
    const int w = env.width(), h = env.height();
    const ImageRGB& img = env.image();
    auto index = [w](int x, int y) { return y * w + x; };
    std::vector<char> bright(static_cast<std::size_t>(w * h), 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            bright[static_cast<std::size_t>(index(x, y))] = lum(img.at(x, y)) > threshold;
    DisjointSets sets(static_cast<std::size_t>(w * h));
    auto isBright = [&](int x, int y) { return bright[static_cast<std::size_t>(index(x, y))] != 0; };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (!isBright(x, y)) continue;
            // Right neighbour (wrapping the seam) and the three below.
            const int xr = (x + 1) % w;
            if (isBright(xr, y)) sets.unite(index(x, y), index(xr, y));
            // Not across the horizon: light from above it and from below it reaches different surfaces
            // (a ground sees only the upper), so a window and the floor it lights are two regions.
            if (y + 1 < h && y + 1 != h / 2)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int xn = (x + dx + w) % w;
                    if (isBright(xn, y + 1)) sets.unite(index(x, y), index(xn, y + 1));
                }
            // Across the pole.
            if (y == 0 || y == h - 1) {
                const int xo = (x + w / 2) % w;
                if (isBright(xo, y)) sets.unite(index(x, y), index(xo, y));
            }
        }

    // Per region: its texels, then the surrounding ring's mean.
    std::vector<int> regionOf(static_cast<std::size_t>(w * h), -1);
    std::vector<Region> regions;
    for (int i = 0; i < w * h; ++i) {
        if (!bright[static_cast<std::size_t>(i)]) continue;
        const int root = sets.find(i);
        if (regionOf[static_cast<std::size_t>(root)] < 0) {
            regionOf[static_cast<std::size_t>(root)] = static_cast<int>(regions.size());
            regions.emplace_back();
        }
        const int r = regionOf[static_cast<std::size_t>(root)];
        regionOf[static_cast<std::size_t>(i)] = r;
        regions[static_cast<std::size_t>(r)].texels.push_back(i);
    }
    for (Region& region : regions) {
        // The ring: non-bright 8-neighbours (each counted once per region).
        std::vector<int> ring;
        for (int t : region.texels) {
            const int x = t % w, y = t / w;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int yn = y + dy;
                    if (yn < 0 || yn >= h) continue;
                    const int n = index((x + dx + w) % w, yn);
                    if (!bright[static_cast<std::size_t>(n)]) ring.push_back(n);
                }
        }
        std::sort(ring.begin(), ring.end());
        ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
        for (int n : ring) {
            const double sa = solid[static_cast<std::size_t>(n / w)];
            region.ring += glm::dvec3(img.data()[n]) * sa;
            region.ringWeight += sa;
        }
    }

    return regions;
}

// The light a region holds above its ring's radiance `fill`; `lumSum` its luminance power. Nothing when
// the region holds no light or is not disc-like.
std::optional<Light> regionLight(const envmap::EnvMap& env, const Region& region,
                                 const std::vector<double>& solid, glm::vec3 fill, double& lumSum) {
    const int w = env.width();
    Light l;
    glm::dvec3 dirSum(0.0);
    double lumSq = 0.0;
    lumSum = 0.0;
    for (int t : region.texels) {
        const int x = t % w, y = t / w;
        const double sa = solid[static_cast<std::size_t>(y)];
        const glm::vec3 c = env.image().data()[t];
        const glm::vec3 excess = c - glm::min(c, fill);
        const double dl = lum(excess);
        l.power += glm::dvec3(excess) * sa;
        glm::vec3 d;
        env.texelDirection(x, y, d);
        dirSum += glm::dvec3(d) * (dl * sa);
        lumSum += dl * sa;
        lumSq += dl * dl * sa;
    }
    if (!(lumSum > 0.0) || glm::length(dirSum) == 0.0) return std::nullopt;
    l.direction = glm::vec3(glm::normalize(dirSum));
    l.solidAngle = lumSum * lumSum / lumSq;
    l.radiance = glm::vec3(l.power / l.solidAngle);
    l.texels = static_cast<int>(region.texels.size());
    // Disc-like: the region's light is centred on the region. Two sources joined by a thin bright bridge,
    // or a crescent, would be a cap between them, lighting from where there is no light; so the texel at
    // the light's direction (or one of its 8 neighbours) must belong to the region (texels are sorted).
    const glm::vec2 uv = envmap::directionToUv(envmap::Projection::LatLong, l.direction);
    const int h = env.height();
    const int cx = std::clamp(static_cast<int>(uv.x * static_cast<float>(w)), 0, w - 1);
    const int cy = std::clamp(static_cast<int>(uv.y * static_cast<float>(h)), 0, h - 1);
    bool centred = false;
    for (int dy = -1; dy <= 1 && !centred; ++dy)
        for (int dx = -1; dx <= 1 && !centred; ++dx) {
            const int y = cy + dy;
            if (y < 0 || y >= h) continue;
            centred =
                std::binary_search(region.texels.begin(), region.texels.end(), y * w + (cx + dx + w) % w);
        }
    if (!centred) return std::nullopt;
    return l;
}

// kShapeSamples directions of a region's texels, at the quantiles (k + 1/2) / kShapeSamples of its
// luminance power above `fill` (`power` in all), in the texels' order: the region's light in equal shares.
std::vector<glm::vec3> regionShape(const envmap::EnvMap& env, const Region& region,
                                   const std::vector<double>& solid, glm::vec3 fill, double power) {
    const int w = env.width();
    std::vector<glm::vec3> shape;
    shape.reserve(kShapeSamples);
    double below = 0.0;  // the power of the texels before this one
    for (int t : region.texels) {
        const glm::vec3 c = env.image().data()[t];
        const double share = lum(c - glm::min(c, fill)) * solid[static_cast<std::size_t>(t / w)];
        glm::vec3 d;
        env.texelDirection(t % w, t / w, d);
        while (static_cast<int>(shape.size()) < kShapeSamples &&
               (static_cast<double>(shape.size()) + 0.5) / kShapeSamples * power < below + share)
            shape.push_back(d);
        below += share;
    }
    // (Rounding can leave the last quantiles past the sum: they are the last texel's.)
    while (!shape.empty() && static_cast<int>(shape.size()) < kShapeSamples) shape.push_back(shape.back());
    return shape;
}

// Extraction at one threshold factor (times the mean luminance), steps 1-6.
LightExtraction extractAt(const envmap::EnvMap& env, float factor, const LightOptions& o) {
    LightExtraction out;
    const int w = env.width(), h = env.height();
    const ImageRGB& img = env.image();
    ImageRGB residual = img;
    std::vector<double> solid(static_cast<std::size_t>(h));
    for (int y = 0; y < h; ++y) solid[static_cast<std::size_t>(y)] = env.texelSolidAngle(0, y);

    // 1. Threshold relative to the mean luminance.
    double total = 0.0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) total += lum(img.at(x, y)) * solid[static_cast<std::size_t>(y)];
    const double mean = total / FOUR_PI;
    out.threshold = static_cast<float>(factor * mean);
    if (o.maxLights == 0 || !(total > 0.0)) {
        out.residual = envmap::EnvMap(residual, envmap::Projection::LatLong);
        return out;
    }

    // 2. Connected bright regions on the sphere, each with the mean of its surrounding ring.
    const std::vector<Region> regions = brightRegions(env, solid, out.threshold);

    struct Candidate {
        Light light;
        int region;
        double luminancePower;
    };
    std::vector<Candidate> candidates;
    for (std::size_t r = 0; r < regions.size(); ++r) {
        const Region& region = regions[r];
        const glm::vec3 fill =
            region.ringWeight > 0.0 ? glm::vec3(region.ring / region.ringWeight) : glm::vec3(out.threshold);
        double lumSum = 0.0;
        const std::optional<Light> l = regionLight(env, region, solid, fill, lumSum);
        if (!l) continue;
        if (l->solidAngle > o.maxSolidAngle || lumSum < o.minShare * total) continue;
        candidates.push_back({*l, static_cast<int>(r), lumSum});
    }

    // 5. Brightest first; the kept regions leave the residual.
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& a, const Candidate& b) { return a.luminancePower > b.luminancePower; });
    if (candidates.size() > static_cast<std::size_t>(o.maxLights))
        candidates.resize(static_cast<std::size_t>(o.maxLights));
    for (const Candidate& c : candidates) {
        const Region& region = regions[static_cast<std::size_t>(c.region)];
        const glm::vec3 fill =
            region.ringWeight > 0.0 ? glm::vec3(region.ring / region.ringWeight) : glm::vec3(out.threshold);
        // (5.) The region's shape; 6. what it gives up, projected, less the cap that replaces it.
        Light light = c.light;
        light.shape = regionShape(env, region, solid, fill, c.luminancePower);
        for (int t : region.texels) {
            residual.data()[t] = glm::min(img.data()[t], fill);
            glm::vec3 d;
            env.texelDirection(t % w, t / w, d);
            const std::array<float, 9> b = basis(d);
            const glm::vec3 delta = (img.data()[t] - residual.data()[t]) *
                                    static_cast<float>(solid[static_cast<std::size_t>(t / w)]);
            for (std::size_t k = 0; k < 9; ++k) out.capMismatch[k] += delta * b[k];
        }
        const ShCoeffs cap = capProjection(c.light);
        for (std::size_t k = 0; k < 9; ++k) out.capMismatch[k] -= cap[k];
        out.lights.push_back(std::move(light));
    }
    out.residual = envmap::EnvMap(residual, envmap::Projection::LatLong);
    return out;
}

}  // namespace

LightExtraction extractLights(const envmap::EnvMap& input, const LightOptions& o) {
    if (o.maxLights < 0) throw Error("lights: the light count must be 0 or more");
    if (!(o.minShare >= 0.0f) || !(o.maxSolidAngle > 0.0f))
        throw Error("lights: bad share or solid-angle limit");
    const envmap::EnvMap env =
        input.projection() == envmap::Projection::LatLong
            ? input
            : input.convert(envmap::Projection::LatLong, std::max(64, 2 * input.sizeParameter()));
    if (o.threshold > 0.0f || o.maxLights == 0)
        return extractAt(env, o.threshold > 0.0f ? o.threshold : 8.0f, o);

    // Automatic threshold: the candidate whose SH9(residual + mismatch) + lights irradiance is closest to
    // the cosine integral of the probe, at 576 normals. The search runs on a copy at most 512 texels wide,
    // the reference integral on one at most 256 wide (irradiance is smooth: the copies change it by far less
    // than the errors compared); each candidate's residual coefficients (with the mismatch) are the copy's
    // minus its caps' projections. Then the chosen factor is applied to the probe itself.
    const envmap::EnvMap search = env.width() > 512 ? env.convert(envmap::Projection::LatLong, 512) : env;
    const envmap::EnvMap small =
        search.width() > 256 ? search.convert(envmap::Projection::LatLong, 256) : search;
    std::vector<glm::vec3> normals;
    for (int i = 0; i < 576; ++i) normals.push_back(uniformSampleDirection(i, 24));
    std::vector<glm::dvec3> reference(normals.size(), glm::dvec3(0.0));
    for (int y = 0; y < small.height(); ++y)
        for (int x = 0; x < small.width(); ++x) {
            glm::vec3 d;
            small.texelDirection(x, y, d);
            const glm::dvec3 v = glm::dvec3(small.image().at(x, y)) * small.texelSolidAngle(x, y);
            for (std::size_t i = 0; i < normals.size(); ++i)
                reference[i] += v * std::max(0.0, static_cast<double>(glm::dot(normals[i], d)));
        }
    const ShCoeffs whole = projectExact(search);
    const auto error = [&](const ShCoeffs& residual, const std::vector<Light>& lights) {
        const ShCoeffs e = convolveCosine(residual);
        double err = 0.0;
        for (std::size_t i = 0; i < normals.size(); ++i)
            err += glm::length(glm::dvec3(irradianceWithLights(e, lights, normals[i])) - reference[i]) /
                   std::max(glm::length(reference[i]), 1e-30);
        return err;
    };
    // No lights is a candidate too: the choice never does worse than SH9 of the probe alone. Among the
    // candidates within `kMargin` of the best error, the highest threshold wins (no lights the highest):
    // fewer and smaller lights, for sharper and cheaper shadows, at an irradiance error that is the same.
    // 10% is about how far the search's estimate (576 normals, a reduced copy) is from the full one's.
    constexpr double kMargin = 0.1;
    struct Tried {
        float factor;
        double error;
        LightExtraction extraction;
    };
    std::vector<Tried> tried;
    for (float factor : {2.0f, 3.0f, 4.0f, 6.0f, 8.0f, 12.0f, 16.0f, 32.0f}) {
        LightExtraction x = extractAt(search, factor, o);
        ShCoeffs residual = whole;
        for (const Light& l : x.lights) {
            const ShCoeffs cap = capProjection(l);
            for (std::size_t k = 0; k < 9; ++k) residual[k] -= cap[k];
        }
        const double err = error(residual, x.lights);
        tried.push_back({factor, err, std::move(x)});
    }
    tried.push_back({0.0f, error(whole, {}), LightExtraction{{}, env}});
    double least = tried.back().error;
    for (const Tried& t : tried) least = std::min(least, t.error);
    std::size_t chosen = tried.size() - 1;
    while (tried[chosen].error > least * (1.0 + kMargin)) --chosen;
    const float bestFactor = tried[chosen].factor;
    LightExtraction& best = tried[chosen].extraction;
    if (bestFactor == 0.0f) return best;
    return search.width() == env.width() ? best : extractAt(env, bestFactor, o);
}

ShCoeffs withCapMismatch(const ShCoeffs& residualProjection, const ShCoeffs& capMismatch) {
    ShCoeffs out = residualProjection;
    for (std::size_t k = 0; k < 9; ++k) out[k] += capMismatch[k];
    return out;
}

ShCoeffs capProjection(const Light& light) {
    // The cap's zonal coefficients about its axis (c = cos half-angle), per unit radiance:
    // z_l = 2 pi Y_l0-norm * integral from c to 1 of P_l(x) dx.
    const double c = std::clamp(1.0 - light.solidAngle / TWO_PI, -1.0, 1.0);
    const std::array<double, 3> zonal = {0.28209479177 * TWO_PI * (1.0 - c),
                                         0.48860251190 * PI * (1.0 - c * c),
                                         0.31539156525 * TWO_PI * c * (1.0 - c * c)};
    // Rotated to the light's direction: f_lm = sqrt(4 pi / (2l + 1)) z_l Y_lm(direction).
    const std::array<float, 9> b = basis(light.direction);
    ShCoeffs out{};
    for (std::size_t k = 0; k < 9; ++k) {
        const int l = bandOf(static_cast<int>(k));
        const double scale = zonal[static_cast<std::size_t>(l)] * std::sqrt(FOUR_PI / (2.0 * l + 1.0));
        out[k] = light.radiance * static_cast<float>(scale * b[k]);
    }
    return out;
}

glm::vec3 capIrradiance(const Light& light, const glm::vec3& n) {
    const double cosT = std::clamp(static_cast<double>(glm::dot(n, light.direction)), -1.0, 1.0);
    const double cosS = std::clamp(1.0 - light.solidAngle / TWO_PI, -1.0, 1.0);
    const double sin2 = 1.0 - cosS * cosS;
    double f;
    if (cosT * cosT > sin2) {
        f = PI * sin2 * std::max(cosT, 0.0);  // wholly above (or below) the horizon
    } else {
        // Straddling the horizon.
        const double sinT = std::sqrt(std::max(0.0, 1.0 - cosT * cosT));
        const double x = std::sqrt(std::max(1.0 / sin2 - 1.0, 0.0));
        const double y = std::clamp(-x * cosT / std::max(sinT, 1e-12), -1.0, 1.0);
        const double s = sinT * std::sqrt(std::max(0.0, 1.0 - y * y));
        f = (cosT * std::acos(y) - x * s) * sin2 + std::atan2(s, x);
        f = std::max(f, 0.0);
    }
    // f is the cap's projected solid angle; radiance times it is the irradiance.
    return light.radiance * static_cast<float>(f);
}

Irradiance residualIrradiance(const LightExtraction& x) {
    return {convolveCosine(withCapMismatch(projectExact(x.residual), x.capMismatch)),
            convolveCosine(projectBand4(x.residual))};
}

glm::vec3 irradianceWithLights(const Irradiance& residualIrradiance, const std::vector<Light>& lights,
                               const glm::vec3& n) {
    glm::vec3 e = residualIrradiance.at(n);
    for (const Light& l : lights) e += capIrradiance(l, n);
    return e;
}

}  // namespace arlight::sh
