#pragma once
// What the renderer's GPU tests share: the fixture, a probe, a camera, a sphere's normals, diff images.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <optional>

#include "arlight/ao/Occlusion.h"
#include "arlight/core/Color.h"
#include "arlight/core/Error.h"
#include "arlight/core/Math.h"
#include "arlight/envmap/Synthetic.h"
#include "arlight/gpu/GlTest.h"
#include "arlight/io/ImageIO.h"
#include "arlight/io/MeshIO.h"
#include "arlight/io/Shapes.h"
#include "arlight/post/Post.h"
#include "arlight/render/Inspection.h"
#include "arlight/render/PlateMatch.h"
#include "arlight/render/Renderer.h"
#include "arlight/render/Scene.h"
#include "arlight/render/Shading.h"
#include "arlight/sh/Irradiance.h"
#include "arlight/sh/Lights.h"
#include "arlight/sh/Projection.h"

namespace arlight::render::testing {

namespace fs = std::filesystem;

using RenderTest = gpu::testing::GlTest;

// Two pictures side by side (left, right; RGB, opaque) into the test output's render/NAME, for a look.
inline void writeSideBySide(const std::string& name, const ImageRGBA& left, const ImageRGBA& right) {
    const fs::path path = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "render" / name;
    fs::create_directories(path.parent_path());
    ImageRGBA both(left.width() + right.width(), std::max(left.height(), right.height()));
    for (int y = 0; y < left.height(); ++y)
        for (int x = 0; x < left.width(); ++x) both.at(x, y) = glm::vec4(glm::vec3(left.at(x, y)), 1.0f);
    for (int y = 0; y < right.height(); ++y)
        for (int x = 0; x < right.width(); ++x)
            both.at(left.width() + x, y) = glm::vec4(glm::vec3(right.at(x, y)), 1.0f);
    io::writeImage(path, both);
}

inline envmap::EnvMap park() {
    return envmap::loadEnvMap(fs::path(ARLIGHT_ASSET_DIR) / "hdri" / "park.exr");
}

// Camera on +Z looking at the origin; the unit sphere fills the middle of the frame.
inline Camera frontCamera() {
    Camera c;
    c.position = {0.0f, 0.0f, 3.0f};
    c.fovY = 0.8f;
    return c;
}

// The radiance coefficients the renderer's GPU projection computes, on the CPU: the residual's exact
// projection plus its offset (the lights' cap mismatch; under a ground, the ground below the horizon).
inline sh::ShCoeffs residualCoefficients(const Renderer& r) {
    return sh::withCapMismatch(sh::projectExact(RendererInspection(r).residual()),
                               RendererInspection(r).shOffset());
}

// A w x h renderer (one sample) lit by park.exr with its lights and the exact SH projection, and the
// irradiance coefficients of its residual probe, as the CPU reference (shadeCpu) takes them.

struct ParkRenderer {
    Renderer r;
    sh::Irradiance irradiance{sh::ShCoeffs{}};  // the residual's, as the shading takes it (and band 4)
    ParkRenderer(int w, int h) {
        r.resize(w, h, 1);
        r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 64, 6, 64, {}});
        r.setShProjection(ShMethod::Exact, 1);
        irradiance = {sh::convolveCosine(residualCoefficients(r)), RendererInspection(r).band4()};
    }
};

// The pixel (row 0 at the top) of a square w x w frame that shows world point p.
inline glm::ivec2 pixelOfPoint(const Camera& cam, int w, const glm::vec3& p) {
    const glm::vec4 c = cam.projection(1.0f) * cam.view() * glm::vec4(p, 1.0f);
    const glm::vec2 ndc = glm::vec2(c) / c.w;
    return {static_cast<int>(std::floor((ndc.x * 0.5f + 0.5f) * static_cast<float>(w))),
            static_cast<int>(std::floor((0.5f - ndc.y * 0.5f) * static_cast<float>(w)))};
}

// The point of the plane y = height that pixel (x, y) (row 0 at the top) of a w x h frame shows, if any.
inline bool groundPointAt(const Camera& cam, int w, int h, int x, int y, float height, glm::vec3& p) {
    const glm::mat4 inv =
        glm::inverse(cam.projection(static_cast<float>(w) / static_cast<float>(h)) * cam.view());
    const glm::vec2 ndc(2.0f * (static_cast<float>(x) + 0.5f) / static_cast<float>(w) - 1.0f,
                        1.0f - 2.0f * (static_cast<float>(y) + 0.5f) / static_cast<float>(h));
    const glm::vec4 a = inv * glm::vec4(ndc, -1.0f, 1.0f), b = inv * glm::vec4(ndc, 1.0f, 1.0f);
    const glm::vec3 o = glm::vec3(a) / a.w, d = glm::vec3(b) / b.w - o;
    if (!(std::abs(d.y) > 1e-12f)) return false;
    const float t = (height - o.y) / d.y;
    if (!(t > 0.0f)) return false;
    p = o + t * d;
    return true;
}

// Ray through pixel (x, y) (row 0 at the top) hits the unit sphere? Gives the normal there.
inline bool sphereNormalAt(const Camera& cam, int w, int h, int x, int y, glm::vec3& n) {
    const glm::mat4 inv =
        glm::inverse(cam.projection(static_cast<float>(w) / static_cast<float>(h)) * cam.view());
    const glm::vec2 ndc(2.0f * (static_cast<float>(x) + 0.5f) / static_cast<float>(w) - 1.0f,
                        1.0f - 2.0f * (static_cast<float>(y) + 0.5f) / static_cast<float>(h));
    const glm::vec4 a = inv * glm::vec4(ndc, -1, 1), b = inv * glm::vec4(ndc, 1, 1);
    const glm::vec3 o = glm::vec3(a) / a.w, d = glm::normalize(glm::vec3(b) / b.w - o);
    const float bq = glm::dot(o, d), c = glm::dot(o, o) - 1.0f, disc = bq * bq - c;
    if (disc < 0.0f) return false;
    n = glm::normalize(o + (-bq - std::sqrt(disc)) * d);
    return true;
}

/// The frame against a reference shading of the unit sphere, every third pixel away from the silhouette:
/// `reference(normal, v)` is the radiance expected there. The relative errors are against at least 0.05;
/// `want` holds the reference where it was compared (for writeDiff).
struct SphereComparison {
    double mean = 0, max = 0;
    int pixels = 0;
    ImageRGBA want;
};
template <class Reference>
SphereComparison compareOnSphere(const ImageRGBA& hdr, const Camera& cam, Reference reference) {
    SphereComparison c;
    c.want = hdr;
    double sum = 0;
    for (int y = 0; y < hdr.height(); y += 3)
        for (int x = 0; x < hdr.width(); x += 3) {
            glm::vec3 normal;
            if (!sphereNormalAt(cam, hdr.width(), hdr.height(), x, y, normal) || normal.z < 0.3f) continue;
            const glm::vec3 ref = reference(normal, glm::normalize(cam.position - normal));
            c.want.at(x, y) = glm::vec4(ref, 1.0f);
            const double e = glm::length(glm::vec3(hdr.at(x, y)) - ref) / std::max(0.05f, glm::length(ref));
            sum += e;
            c.max = std::max(c.max, e);
            ++c.pixels;
        }
    c.mean = c.pixels > 0 ? sum / c.pixels : 0.0;
    return c;
}

inline void writeDiff(const std::string& name, const ImageRGBA& got, const ImageRGBA& want) {
    const fs::path dir = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "render";
    fs::create_directories(dir);
    ImageRGBA diff(got.width(), got.height());
    for (std::size_t i = 0; i < got.size(); ++i)
        diff.data()[i] = glm::vec4(glm::abs(glm::vec3(got.data()[i] - want.data()[i])) * 10.0f, 1.0f);
    io::writeImage(dir / (name + "-got.exr"), got);
    io::writeImage(dir / (name + "-diff.png"), diff);
}

struct ShadingFigures {
    double brightness = 0.0, error = 0.0;
    int pixels = 0;
};

// The object's luminance, 3 x 3 box means over pixels whose whole box is covered (alpha above 0.999 in
// both renders); -1 elsewhere.
inline Image<float> boxLuminance(const ImageRGBA& img, const Image<unsigned char>& inside) {
    Image<float> out(img.width(), img.height(), -1.0f);
    for (int y = 1; y < img.height() - 1; ++y)
        for (int x = 1; x < img.width() - 1; ++x) {
            float s = 0.0f;
            bool whole = true;
            for (int j = -1; j <= 1; ++j)
                for (int i = -1; i <= 1; ++i) {
                    whole = whole && inside.at(x + i, y + j);
                    s += luminance(glm::vec3(img.at(x + i, y + j)));
                }
            if (whole) out.at(x, y) = s / 9.0f;
        }
    return out;
}

// A scene file's scene rendered as its layers (the object and the shadow catcher's ratio) by `r`, the SH
// projected and the AO computed first.
inline ArPasses renderSceneLayers(Renderer& r, const Scene& scene) {
    applyScene(r, scene);
    r.projectSh();
    r.computeAo();
    return r.renderLayers(scene.camera, false);
}

// The object's shading against a path tracer's (Cycles: the object's radiance over nothing, its coverage as
// alpha), on the luminance of the object's pixels that both renders cover whole, each a 3 x 3 box mean so
// that the path tracer's noise does not count:
//   brightness  the sum of arlight's over the sum of the truth's
//   error       the mean of |arlight - truth| / truth
inline ShadingFigures compareShading(const ImageRGBA& truth, const ImageRGBA& object) {
    Image<unsigned char> inside(truth.width(), truth.height(), 0);
    for (int y = 0; y < truth.height(); ++y)
        for (int x = 0; x < truth.width(); ++x)
            inside.at(x, y) = truth.at(x, y).a > 0.999f && object.at(x, y).a > 0.999f;
    const Image<float> c = boxLuminance(truth, inside), a = boxLuminance(object, inside);
    ShadingFigures f;
    double sumA = 0.0, sumC = 0.0, err = 0.0;
    for (std::size_t i = 0; i < c.size(); ++i) {
        const float tc = c.data()[i], ta = a.data()[i];
        if (!(tc > 1e-4f)) continue;
        sumA += ta, sumC += tc, err += std::abs(ta - tc) / tc, ++f.pixels;
    }
    f.brightness = sumC > 0.0 ? sumA / sumC : 0.0;
    f.error = f.pixels ? err / f.pixels : 0.0;
    return f;
}

// The test fails when a change takes a scene's shading further from the truth than `recorded` by more than
// a margin (0.005 of brightness, 0.3% of mean error).
inline void expectShadingNoWorse(const std::string& what, const ShadingFigures& f,
                                 const ShadingFigures& recorded) {
    EXPECT_LE(std::abs(f.brightness - 1.0), std::abs(recorded.brightness - 1.0) + 0.005)
        << what << ": the brightness";
    EXPECT_LE(f.error, recorded.error + 0.003) << what << ": the mean error";
}

// A difference between two noisy frames (soft shadows whose taps turn per pixel in one and per texel of a
// baked texture in the other): its mean over the pixels where `error(x, y)` gives one, and the largest
// mean over the 4 x 4 pixel blocks where it gives all 16.
struct BlockedError {
    double mean = 0.0, worstBlock = 0.0;
    int count = 0;
};
template <class Error>
BlockedError blockedError(int width, int height, Error&& error) {
    BlockedError out;
    for (int by = 0; by + 4 <= height; by += 4)
        for (int bx = 0; bx + 4 <= width; bx += 4) {
            double block = 0.0;
            int n = 0;
            for (int y = by; y < by + 4; ++y)
                for (int x = bx; x < bx + 4; ++x)
                    if (const std::optional<double> e = error(x, y)) block += *e, ++n;
            out.mean += block, out.count += n;
            if (n == 16) out.worstBlock = std::max(out.worstBlock, block / n);
        }
    out.mean /= std::max(out.count, 1);
    return out;
}

}  // namespace arlight::render::testing
