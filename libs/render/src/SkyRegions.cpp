#include "SkyRegions.h"

#include <algorithm>
#include <cmath>

#include "arlight/core/Color.h"

namespace arlight::render {

int SkyRegions::of(const glm::vec3& d) {
    constexpr float kTwoPi = 6.28318531f;
    float phi = std::atan2(d.z, d.x);
    if (phi < 0.0f) phi += kTwoPi;
    const int column = std::min(kColumns - 1, static_cast<int>(phi / kTwoPi * kColumns));
    const int row = std::clamp(static_cast<int>((d.y + 1.0f) * 0.5f * kRows), 0, kRows - 1);
    return row * kColumns + column;
}

void SkyRegions::countIn(ao::RayTraceSettings& settings) {
    settings.bins = kCount;
    settings.binOf = of;
}

void SkyRegions::set(const envmap::EnvMap* residual, const glm::mat3& toEnv) {
    mLight.clear();
    if (!residual) return;
    constexpr int kSub = 8;
    mLight.assign(static_cast<std::size_t>(kCount), 0.0f);
    for (int row = 0; row < kRows; ++row)
        for (int column = 0; column < kColumns; ++column) {
            double sum = 0.0;
            for (int a = 0; a < kSub; ++a)
                for (int b = 0; b < kSub; ++b) {
                    const float y = -1.0f + 2.0f * (static_cast<float>(row) + (b + 0.5f) / kSub) / kRows;
                    const float phi =
                        6.28318531f * (static_cast<float>(column) + (a + 0.5f) / kSub) / kColumns;
                    const float r = std::sqrt(std::max(0.0f, 1.0f - y * y));
                    sum += luminance(
                        residual->sample(toEnv * glm::vec3(r * std::cos(phi), y, r * std::sin(phi))));
                }
            mLight[static_cast<std::size_t>(row * kColumns + column)] =
                static_cast<float>(sum / (kSub * kSub));
        }
}

float SkyRegions::accessibility(std::span<const float> seen, std::span<const float> blocked,
                                float uniform) const {
    if (mLight.empty() || uniform >= 1.0f) return uniform;
    double all = 0.0, hidden = 0.0;
    for (std::size_t b = 0; b < mLight.size(); ++b) {
        all += static_cast<double>(seen[b]) * mLight[b];
        hidden += static_cast<double>(blocked[b]) * mLight[b];
    }
    return all > 0.0 ? static_cast<float>(std::clamp(1.0 - hidden / all, 0.0, 1.0)) : uniform;
}

}  // namespace arlight::render
