#include "arlight/render/PlateMatch.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "arlight/core/Color.h"
#include "arlight/core/Math.h"

namespace arlight::render {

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
            const float probeY = luminance(env.sample(rotateY(d, -rotation)));
            if (!(probeY > 0.0f)) continue;
            const double r = std::log2(static_cast<double>(plateY) / static_cast<double>(probeY));
            sum += r;
            sumSq += r * r;
            ++result.samples;
        }
    if (result.samples == 0) return result;
    const double mean = sum / result.samples;
    result.factor = static_cast<float>(std::exp2(mean));
    result.spread = static_cast<float>(std::sqrt(std::max(0.0, sumSq / result.samples - mean * mean)));
    return result;
}

}  // namespace arlight::render
