#include "arlight/core/ImageCompare.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "arlight/core/Color.h"
#include "arlight/core/Error.h"

namespace arlight {

ImageDifference compareImages(const ImageRGBA& a, const ImageRGBA& b) {
    if (a.empty() || b.empty()) throw Error("cannot compare an empty image");
    if (a.width() != b.width() || a.height() != b.height())
        throw Error("the images differ in size (" + std::to_string(a.width()) + "x" +
                    std::to_string(a.height()) + " and " + std::to_string(b.width()) + "x" +
                    std::to_string(b.height()) + ")");
    ImageDifference d;
    d.picture = ImageRGBA(a.width(), a.height(), glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    double squared = 0.0, absolute = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const glm::vec4 p = a.data()[i], q = b.data()[i];
        bool differs = false;
        for (int c = 0; c < 4; ++c) {
            const double x = c < 3 ? linearToSrgb(p[c]) : std::clamp(p[c], 0.0f, 1.0f);
            const double y = c < 3 ? linearToSrgb(q[c]) : std::clamp(q[c], 0.0f, 1.0f);
            const double e = std::abs(x - y);
            squared += e * e;
            absolute += e;
            d.maxAbs = std::max(d.maxAbs, e);
            differs = differs || e > 1.0 / 255.0;
            if (c < 3) d.picture.data()[i][c] = static_cast<float>(std::min(1.0, 10.0 * e));
        }
        d.differingPixels += differs ? 1 : 0;
    }
    const double n = 4.0 * static_cast<double>(a.size());
    d.meanAbs = absolute / n;
    const double mse = squared / n;
    if (mse > 0.0) d.psnr = 10.0 * std::log10(1.0 / mse);
    return d;
}

}  // namespace arlight
