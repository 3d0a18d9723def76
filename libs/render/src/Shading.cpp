#include "arlight/render/Shading.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "arlight/core/Math.h"

namespace arlight::render {

namespace {
glm::vec2 sampleDfg(const Image<glm::vec2>& t, float NoV, float roughness) {
    const float fx =
        std::clamp(NoV * static_cast<float>(t.width()) - 0.5f, 0.0f, static_cast<float>(t.width() - 1));
    const float fy = std::clamp(roughness * static_cast<float>(t.height()) - 0.5f, 0.0f,
                                static_cast<float>(t.height() - 1));
    const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
    const int x1 = std::min(x0 + 1, t.width() - 1), y1 = std::min(y0 + 1, t.height() - 1);
    const float ax = fx - static_cast<float>(x0), ay = fy - static_cast<float>(y0);
    return (1 - ay) * ((1 - ax) * t.at(x0, y0) + ax * t.at(x1, y0)) +
           ay * ((1 - ax) * t.at(x0, y1) + ax * t.at(x1, y1));
}
}  // namespace

glm::vec3 perturbNormal(const glm::vec3& n, const glm::vec4& tangent, const glm::vec3& texel, float scale) {
    glm::vec3 t = glm::vec3(tangent) - glm::dot(n, glm::vec3(tangent)) * n;
    const float len = glm::length(t);
    if (!(len > 1e-6f)) return n;
    t /= len;
    const glm::vec3 b = (tangent.w < 0.0f ? -1.0f : 1.0f) * glm::cross(n, t);
    const glm::vec3 m = (2.0f * texel - 1.0f) * glm::vec3(scale, scale, 1.0f);
    const glm::vec3 r = t * m.x + b * m.y + n * m.z;
    const float lr = glm::length(r);
    return lr > 1e-6f ? r / lr : n;
}

float specularOcclusion(float NoV, float ao, float roughness) {
    const float alpha = roughness * roughness;
    return std::clamp(std::pow(NoV + ao, std::exp2(-16.0f * alpha - 1.0f)) - 1.0f + ao, 0.0f, 1.0f);
}

glm::vec3 lightSpecular(const sh::Light& light, const glm::vec3& n, const glm::vec3& v, const glm::vec3& f0,
                        float f90, float roughness) {
    const float NoV = std::clamp(glm::dot(n, v), 1e-4f, 1.0f);
    const glm::vec3 r = glm::reflect(-v, n);
    // The representative direction: the point of the cap nearest the mirror direction.
    const float cosS = std::clamp(1.0f - static_cast<float>(light.solidAngle / TWO_PI), -1.0f, 1.0f);
    const float sinS = std::sqrt(std::max(0.0f, 1.0f - cosS * cosS));
    const float cosDR = glm::dot(light.direction, r);
    glm::vec3 l = r;
    if (cosDR < cosS) {
        const glm::vec3 t = r - cosDR * light.direction;
        const float tl = glm::length(t);
        l = tl > 1e-6f ? glm::normalize(cosS * light.direction + sinS * t / tl) : light.direction;
    }
    const float NoL = glm::dot(n, l);
    if (!(NoL > 0.0f)) return glm::vec3(0.0f);
    const glm::vec3 h = glm::normalize(v + l);
    const float NoH = std::clamp(glm::dot(n, h), 0.0f, 1.0f), VoH = std::clamp(glm::dot(v, h), 0.0f, 1.0f);
    const float a = std::max(roughness * roughness, 1e-3f), a2 = a * a;
    const float dd = NoH * NoH * (a2 - 1.0f) + 1.0f;
    const float D = a2 / (PI_F * dd * dd);
    const float Vis = 0.5f / (NoL * std::sqrt(NoV * NoV * (1.0f - a2) + a2) +
                              NoV * std::sqrt(NoL * NoL * (1.0f - a2) + a2));
    const glm::vec3 F = f0 + (f90 - f0) * std::pow(1.0f - VoH, 5.0f);
    // Karis' normalisation: the lobe widened by the source, alpha' = alpha + sin(half-angle) / 2.
    const float ap = std::min(1.0f, a + 0.5f * sinS);
    const float energy = (a / ap) * (a / ap);
    return D * Vis * F * NoL * energy * glm::vec3(light.power);
}

glm::vec3 shadeCpu(const SurfacePoint& s, const glm::vec3& n, const glm::vec3& v, const sh::Irradiance& E,
                   const envmap::PrefilteredCube* prefiltered, const Image<glm::vec2>* dfg,
                   const std::vector<sh::Light>& lights, std::span<const float> visibility) {
    const float NoV = std::clamp(glm::dot(n, v), 1e-4f, 1.0f);
    const glm::vec3 f0 = glm::mix(
        glm::min(glm::vec3(0.16f * s.reflectance * s.reflectance) * s.specularColor, glm::vec3(1.0f)),
        s.baseColor, s.metallic);
    const float f90 = std::clamp((f0.r + f0.g + f0.b) * 50.0f * 0.33f, 0.0f, 1.0f);
    glm::vec3 specAlbedo(0.0f), spec(0.0f);
    if (prefiltered && dfg && (f90 > 0.0f)) {
        const glm::vec2 ab = sampleDfg(*dfg, NoV, s.roughness);
        specAlbedo = f0 * ab.x + f90 * ab.y;
        // Trilinear between the two levels around roughness * (levels - 1), as textureLod does.
        const glm::vec3 r = glm::reflect(-v, n);
        const float lod = s.roughness * static_cast<float>(prefiltered->levels.size() - 1);
        const int l0 = static_cast<int>(lod),
                  l1 = std::min(l0 + 1, static_cast<int>(prefiltered->levels.size()) - 1);
        const float t = lod - static_cast<float>(l0);
        spec = (1 - t) * envmap::sampleCube(prefiltered->levels[static_cast<std::size_t>(l0)], r) +
               t * envmap::sampleCube(prefiltered->levels[static_cast<std::size_t>(l1)], r);
    }
    const glm::vec3 irradiance = E.at(n);
    const glm::vec3 diffuseColor = s.baseColor * (1.0f - s.metallic);
    // The lights: cap irradiance (direct light: not ambient-occluded) and their GGX highlights.
    glm::vec3 direct(0.0f), directSpec(0.0f);
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const float vis = i < visibility.size() ? visibility[i] : 1.0f;
        if (!(vis > 0.0f)) continue;
        direct += vis * sh::capIrradiance(lights[i], n);
        if (f90 > 0.0f) directSpec += vis * lightSpecular(lights[i], n, v, f0, f90, s.roughness);
    }
    return diffuseColor / PI_F * (irradiance * s.occlusion + s.bounce + direct) * (1.0f - specAlbedo) +
           spec * specAlbedo * specularOcclusion(NoV, s.occlusion, s.roughness) + directSpec + s.emission;
}

namespace {

// display.frag's tap: the frame at pixel position p (y up from the bottom row, pixel centres at + 0.5),
// bilinear between texel centres, clamped at the edges (the sampler's linear filter), then exposed and
// clamped to [0, 1].
glm::vec3 fxaaTap(const ImageRGBA& up, float scale, glm::vec2 p) {
    const glm::vec2 q = p - 0.5f;
    const glm::ivec2 i(static_cast<int>(std::floor(q.x)), static_cast<int>(std::floor(q.y)));
    const glm::vec2 f = q - glm::vec2(i);
    glm::vec3 c[4];
    for (int k = 0; k < 4; ++k) {
        const int x = std::clamp(i.x + (k & 1), 0, up.width() - 1),
                  y = std::clamp(i.y + (k >> 1), 0, up.height() - 1);
        c[k] = glm::vec3(up.at(x, y));
    }
    return glm::clamp(glm::mix(glm::mix(c[0], c[1], f.x), glm::mix(c[2], c[3], f.x), f.y) * scale,
                      glm::vec3(0.0f), glm::vec3(1.0f));
}

float fxaaLuma(const glm::vec3& c) {
    return std::sqrt(glm::dot(c, glm::vec3(0.299f, 0.587f, 0.114f)));
}

}  // namespace

ImageRGBA fxaaCpu(const ImageRGBA& frame, float exposureScale, bool masked) {
    const int w = frame.width(), h = frame.height();
    // As the GPU sees it: row 0 at the bottom.
    ImageRGBA up(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) up.at(x, y) = frame.at(x, h - 1 - y);
    ImageRGBA out(w, h);
    constexpr float kReduceMin = 1.0f / 128.0f, kReduceMul = 1.0f / 8.0f, kSpanMax = 8.0f;
    const auto tap = [&](glm::vec2 p) { return fxaaTap(up, exposureScale, p); };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const glm::vec2 p(x + 0.5f, y + 0.5f);
            // (n: -y, s: +y, as display.frag)
            const float nw = fxaaLuma(tap(p + glm::vec2(-1.0f, -1.0f))),
                        ne = fxaaLuma(tap(p + glm::vec2(1.0f, -1.0f)));
            const float sw = fxaaLuma(tap(p + glm::vec2(-1.0f, 1.0f))),
                        se = fxaaLuma(tap(p + glm::vec2(1.0f, 1.0f)));
            const float m = fxaaLuma(tap(p));
            const float lo = std::min({m, nw, ne, sw, se}), hi = std::max({m, nw, ne, sw, se});
            glm::vec2 dir(-((nw + ne) - (sw + se)), (nw + sw) - (ne + se));
            const float reduce = std::max((nw + ne + sw + se) * 0.25f * kReduceMul, kReduceMin);
            dir = glm::clamp(dir / (std::min(std::abs(dir.x), std::abs(dir.y)) + reduce),
                             glm::vec2(-kSpanMax), glm::vec2(kSpanMax));
            const glm::vec3 a =
                0.5f * (tap(p + dir * (1.0f / 3.0f - 0.5f)) + tap(p + dir * (2.0f / 3.0f - 0.5f)));
            const glm::vec3 b = 0.5f * a + 0.25f * (tap(p - 0.5f * dir) + tap(p + 0.5f * dir));
            const float lb = fxaaLuma(b);
            glm::vec3 c = lb < lo || lb > hi ? a : b;
            const float alpha = std::clamp(up.at(x, y).a, 0.0f, 1.0f);
            if (masked) {
                float cover = up.at(x, y).a;
                for (int k = 0; k < 4; ++k)
                    cover = std::max(cover, up.at(std::clamp(x + (k & 1 ? 1 : -1), 0, w - 1),
                                                  std::clamp(y + (k & 2 ? 1 : -1), 0, h - 1))
                                                .a);
                if (!(cover > 0.0f)) c = tap(p);
            }
            out.at(x, h - 1 - y) = glm::vec4(c, masked ? 1.0f : alpha);
        }
    return out;
}

}  // namespace arlight::render
