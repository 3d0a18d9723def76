#include "arlight/render/PlateMatch.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "arlight/core/Color.h"
#include "arlight/core/Math.h"

namespace arlight::render {

namespace {

// The normal equations of the colour fit plate ~ M probe.
struct ColorFit {
    glm::dmat3 plateProbe{0.0}, probeProbe{0.0};  // sums of w p q^T and w q q^T (glm: [column][row])
    double plateChroma = 0.0, probeChroma = 0.0;  // sums of |x / lum(x) - 1|^2
    void add(const glm::vec3& p, const glm::vec3& q) {
        const double l = luminance(p);
        const double w = 1.0 / (l * l);
        const auto chroma = [](const glm::vec3& x) {
            const glm::dvec3 c = glm::dvec3(x) / static_cast<double>(luminance(x)) - glm::dvec3(1.0);
            return glm::dot(c, c);
        };
        plateChroma += chroma(p), probeChroma += chroma(q);
        for (int c = 0; c < 3; ++c)
            for (int r = 0; r < 3; ++r) {
                plateProbe[c][r] += w * p[r] * q[c];
                probeProbe[c][r] += w * q[r] * q[c];
            }
    }
    // Gains and saturation from M's columns (PlateMatch.h); none when the probe's colours do not span the
    // three channels (a grey probe says nothing of the camera's colour). Where the fit means nothing (a probe
    // of another place: no positive grey part), the saturation is the ratio of the plate's and the probe's
    // RMS chroma instead, and the gains stay 1.
    void solve(PlateMatch& out) const {
        if (probeChroma > 0.0)
            out.saturation = static_cast<float>(std::min(2.0, std::sqrt(plateChroma / probeChroma)));
        const double tr = probeProbe[0][0] + probeProbe[1][1] + probeProbe[2][2];
        if (!(std::abs(glm::determinant(probeProbe)) > 1e-12 * tr * tr * tr)) return;
        const glm::dmat3 m = plateProbe * glm::inverse(probeProbe);
        const glm::dvec3 l(0.2126, 0.7152, 0.0722);
        glm::dvec3 g(0.0);
        double chroma = 0.0, grey = 0.0;  // sum l_j g_j s and sum l_j g_j (1 - s)
        for (int j = 0; j < 3; ++j) {
            const double off = 0.5 * (m[j][(j + 1) % 3] + m[j][(j + 2) % 3]), diag = m[j][j];
            g[j] = off / l[j] + diag - off;
            chroma += l[j] * (diag - off), grey += off;
        }
        if (!(chroma + grey > 0.0)) return;
        out.saturation = static_cast<float>(std::clamp(chroma / (chroma + grey), 0.0, 2.0));
        // The gains, when the fit gives a meaningful (positive) one to every channel.
        const double lum = glm::dot(l, g);
        if (lum > 0.0 && g.x > 0.0 && g.y > 0.0 && g.z > 0.0) out.gains = glm::vec3(g / lum);
    }
};

}  // namespace

PlateMatch matchPlate(const ImageRGBA& plate, const Camera& camera, const envmap::EnvMap& env, float rotation,
                      int maxSamples) {
    PlateMatch result;
    const int w = plate.width(), h = plate.height();
    if (w < 1 || h < 1) return result;
    const glm::mat4 inv =
        glm::inverse(camera.projection(static_cast<float>(w) / static_cast<float>(h)) * camera.view());
    const int step = std::max(
        1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(w) * h / std::max(1, maxSamples)))));
    const float clipped = srgb8ToLinear(250), black = srgb8ToLinear(2);
    double sum = 0.0, sumSq = 0.0;
    ColorFit color;
    for (int y = step / 2; y < h; y += step)
        for (int x = step / 2; x < w; x += step) {
            const glm::vec4 p = plate.at(x, y);
            if (std::max({p.r, p.g, p.b}) >= clipped) continue;
            const float plateY = luminance(glm::vec3(p));
            if (plateY < black) continue;
            // The pixel centre's ray, row 0 at the top of the picture.
            const glm::vec2 ndc(2.0f * (static_cast<float>(x) + 0.5f) / static_cast<float>(w) - 1.0f,
                                1.0f - 2.0f * (static_cast<float>(y) + 0.5f) / static_cast<float>(h));
            const glm::vec4 a = inv * glm::vec4(ndc, -1.0f, 1.0f), b = inv * glm::vec4(ndc, 1.0f, 1.0f);
            const glm::vec3 d = glm::vec3(b) / b.w - glm::vec3(a) / a.w;
            const glm::vec3 probe = env.sample(rotateY(d, -rotation));
            const float probeY = luminance(probe);
            if (!(probeY > 0.0f)) continue;
            color.add(glm::vec3(p), probe);
            const double r = std::log2(static_cast<double>(plateY) / static_cast<double>(probeY));
            sum += r;
            sumSq += r * r;
            ++result.samples;
        }
    if (result.samples == 0) return result;
    const double mean = sum / result.samples;
    result.factor = static_cast<float>(std::exp2(mean));
    result.spread = static_cast<float>(std::sqrt(std::max(0.0, sumSq / result.samples - mean * mean)));
    color.solve(result);
    return result;
}

}  // namespace arlight::render
