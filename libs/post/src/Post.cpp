#include "arlight/post/Post.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "arlight/core/Error.h"
#include "arlight/core/Parallel.h"

namespace arlight::post {

namespace {

constexpr float PI_F = 3.14159265358979f;

glm::vec4 clampedAt(const ImageRGBA& img, int x, int y) {
    return img.at(std::clamp(x, 0, img.width() - 1), std::clamp(y, 0, img.height() - 1));
}

glm::vec4 zeroOutsideAt(const ImageRGBA& img, int x, int y) {
    if (x < 0 || y < 0 || x >= img.width() || y >= img.height()) return glm::vec4(0.0f);
    return img.at(x, y);
}

// Bilinear at continuous pixel coordinates (pixel centres at integer + 0.5), reading texels through
// `at` (edge-clamped or zero outside).
template <glm::vec4 (*At)(const ImageRGBA&, int, int)>
glm::vec4 bilinear(const ImageRGBA& img, float fx, float fy) {
    const float x = fx - 0.5f, y = fy - 0.5f;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float ax = x - static_cast<float>(x0), ay = y - static_cast<float>(y0);
    return (1 - ay) * ((1 - ax) * At(img, x0, y0) + ax * At(img, x0 + 1, y0)) +
           ay * ((1 - ax) * At(img, x0, y0 + 1) + ax * At(img, x0 + 1, y0 + 1));
}

glm::vec4 bilinearClamped(const ImageRGBA& img, float fx, float fy) {
    return bilinear<clampedAt>(img, fx, fy);
}
glm::vec4 bilinearZero(const ImageRGBA& img, float fx, float fy) {
    return bilinear<zeroOutsideAt>(img, fx, fy);
}

// Average of the 2 x 2 texels whose shared corner is at integer coordinates (cx, cy).
glm::vec4 box4(const ImageRGBA& img, int cx, int cy) {
    return 0.25f * (clampedAt(img, cx - 1, cy - 1) + clampedAt(img, cx, cy - 1) + clampedAt(img, cx - 1, cy) +
                    clampedAt(img, cx, cy));
}

template <class F>
ImageRGBA mapPixels(int w, int h, F&& f) {
    ImageRGBA out(w, h);
    parallelFor(h, [&](std::int64_t y) {
        for (int x = 0; x < w; ++x) out.at(x, static_cast<int>(y)) = f(x, static_cast<int>(y));
    });
    return out;
}

}  // namespace

std::array<glm::vec3, 4> glareTints(bool chromatic) {
    if (!chromatic) return {glm::vec3(1.0f), glm::vec3(1.0f), glm::vec3(1.0f), glm::vec3(1.0f)};
    // White at the source, then bluish, greenish and reddish along the streak (diffraction spreads longer
    // wavelengths farther), each of luminance 1.
    std::array<glm::vec3, 4> t = {glm::vec3(1.0f), glm::vec3(0.88f, 0.94f, 1.0f),
                                  glm::vec3(0.94f, 1.0f, 0.9f), glm::vec3(1.0f, 0.9f, 0.8f)};
    for (glm::vec3& c : t) c /= luminance(c);
    return t;
}

GlareSettings glarePreset(GlarePreset preset) {
    GlareSettings g;
    g.preset = preset;
    switch (preset) {
        case GlarePreset::Cross:
            g.streaks = 4, g.rotation = PI_F / 4, g.chromatic = false;
            break;
        case GlarePreset::Snow:
            g.streaks = 6, g.rotation = 0.0f, g.chromatic = true;
            break;
        case GlarePreset::Sunny:
            g.streaks = 8, g.rotation = PI_F / 8, g.chromatic = true;
            break;
        case GlarePreset::Off:
            break;
    }
    return g;
}

const std::vector<std::pair<std::string, ToneOperator>>& toneOperatorNames() {
    static const std::vector<std::pair<std::string, ToneOperator>> names = {
        {"reinhard", ToneOperator::Reinhard},
        {"aces", ToneOperator::Aces},
        {"neutral", ToneOperator::Neutral},
        {"linear", ToneOperator::Linear}};
    return names;
}
const std::vector<std::pair<std::string, BloomMode>>& bloomModeNames() {
    static const std::vector<std::pair<std::string, BloomMode>> names = {
        {"off", BloomMode::Off}, {"paper", BloomMode::Paper}, {"modern", BloomMode::Modern}};
    return names;
}
const std::vector<std::pair<std::string, GlarePreset>>& glarePresetNames() {
    static const std::vector<std::pair<std::string, GlarePreset>> names = {{"off", GlarePreset::Off},
                                                                           {"cross", GlarePreset::Cross},
                                                                           {"snow", GlarePreset::Snow},
                                                                           {"sunny", GlarePreset::Sunny}};
    return names;
}

using settings::parseName;

ToneOperator parseToneOperator(const std::string& t) {
    return parseName(toneOperatorNames(), t, "tone operator");
}
BloomMode parseBloomMode(const std::string& t) {
    return parseName(bloomModeNames(), t, "bloom");
}
GlarePreset parseGlarePreset(const std::string& t) {
    return parseName(glarePresetNames(), t, "glare");
}

float luminance(glm::vec3 c) {
    return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

LuminanceStats measureLuminance(const ImageRGBA& hdr, int grid) {
    LuminanceStats s;
    std::vector<std::size_t> hist(HISTOGRAM_BINS, 0);
    double logSum = 0.0;
    std::size_t nonzero = 0;
    auto add = [&](glm::vec3 c) {
        const float l = luminance(c);
        // One logarithm serves the log-average and the histogram (as on the GPU).
        const float lg = std::log2(std::max(l, 1e-6f));
        logSum += lg;
        ++s.count;
        if (!(l > 0.0f)) return;
        const float t = (lg - LOG2_MIN) / (LOG2_MAX - LOG2_MIN);
        ++hist[static_cast<std::size_t>(
            std::clamp(static_cast<int>(t * HISTOGRAM_BINS), 0, HISTOGRAM_BINS - 1))];
        ++nonzero;
    };
    if (hdr.width() == 0 || hdr.height() == 0) return s;
    if (grid <= 0) {
        for (const glm::vec4& p : hdr.pixels()) add(glm::vec3(p));
    } else {
        // The pixel under the centre of each cell of an N x N grid, at most one cell a pixel on each axis.
        const int gx = std::min(grid, hdr.width()), gy = std::min(grid, hdr.height());
        for (int j = 0; j < gy; ++j)
            for (int i = 0; i < gx; ++i) {
                const int x = std::min(hdr.width() - 1, static_cast<int>((i + 0.5f) * hdr.width() / gx));
                const int y = std::min(hdr.height() - 1, static_cast<int>((j + 0.5f) * hdr.height() / gy));
                add(glm::vec3(hdr.at(x, y)));
            }
    }
    s.logAverage = std::exp2(logSum / static_cast<double>(s.count));
    // Percentiles: the centre of the bin where the cumulative count passes 1% (99%) of the non-zero pixels.
    auto percentile = [&](double q) {
        const double target = q * static_cast<double>(nonzero);
        std::size_t cum = 0;
        for (int b = 0; b < HISTOGRAM_BINS; ++b) {
            cum += hist[static_cast<std::size_t>(b)];
            if (static_cast<double>(cum) >= target && cum > 0)
                return std::exp2(LOG2_MIN + (b + 0.5f) * (LOG2_MAX - LOG2_MIN) / HISTOGRAM_BINS);
        }
        return 0.0f;
    };
    s.low = nonzero ? percentile(0.01) : 0.0f;
    s.high = nonzero ? percentile(0.99) : 0.0f;
    return s;
}

float autoKey(const LuminanceStats& s) {
    if (!(s.low > 0.0f) || !(s.high > s.low)) return 0.18f;
    const double l1 = std::log2(s.low), l99 = std::log2(s.high),
                 la = std::log2(std::max(s.logAverage, 1e-30));
    return static_cast<float>(0.18 * std::pow(4.0, (2.0 * la - l1 - l99) / (l99 - l1)));
}

float autoWhite(const LuminanceStats& s, float scale) {
    if (!(s.low > 0.0f) || !(s.high > s.low)) return 1e30f;
    const float range = std::log2(s.high) - std::log2(s.low);
    // In exposed units, and never below the exposed 99th percentile (the JGT code's guard).
    return std::max(1.5f * std::exp2(range - 5.0f), scale * s.high);
}

Exposure computeExposure(const LuminanceStats& s, const ExposureSettings& e) {
    Exposure x;
    if (e.manual) {
        x.scale = std::exp2(e.ev);
    } else {
        const float key = e.key ? *e.key : autoKey(s);
        x.scale = key / static_cast<float>(std::max(s.logAverage, 1e-20)) * std::exp2(e.ev);
    }
    x.white = e.white ? *e.white : autoWhite(s, x.scale);
    if (!std::isfinite(x.scale) || !(x.scale > 0.0f)) x.scale = 1.0f;
    return x;
}

float reinhardCurve(float l, float white) {
    return l * (1.0f + l / (white * white)) / (1.0f + l);
}

glm::vec3 toneMap(glm::vec3 c, ToneOperator op, float white) {
    c = glm::max(c, glm::vec3(0.0f));
    switch (op) {
        case ToneOperator::Reinhard: {
            const float l = luminance(c);
            if (!(l > 0.0f)) return glm::vec3(0.0f);
            return glm::clamp(c * (reinhardCurve(l, white) / l), 0.0f, 1.0f);
        }
        case ToneOperator::Aces: {
            // Stephen Hill's fit: sRGB -> ACES AP1 (with the RRT's saturation), RRT + ODT curve, back.
            const glm::mat3 in = glm::transpose(glm::mat3(0.59719f, 0.35458f, 0.04823f, 0.07600f, 0.90834f,
                                                          0.01566f, 0.02840f, 0.13383f, 0.83777f));
            const glm::mat3 out =
                glm::transpose(glm::mat3(1.60475f, -0.53108f, -0.07367f, -0.10208f, 1.10813f, -0.00605f,
                                         -0.00327f, -0.07276f, 1.07602f));
            const glm::vec3 v = in * c;
            const glm::vec3 a = v * (v + 0.0245786f) - 0.000090537f;
            const glm::vec3 b = v * (0.983729f * v + 0.4329510f) + 0.238081f;
            return glm::clamp(out * (a / b), 0.0f, 1.0f);
        }
        case ToneOperator::Neutral: {
            // Khronos PBR Neutral.
            const float startCompression = 0.8f - 0.04f, desaturation = 0.15f;
            const float x = std::min({c.r, c.g, c.b});
            const float offset = x < 0.08f ? x - 6.25f * x * x : 0.04f;
            c -= offset;
            const float peak = std::max({c.r, c.g, c.b});
            if (peak < startCompression) return glm::clamp(c, 0.0f, 1.0f);
            const float d = 1.0f - startCompression;
            const float newPeak = 1.0f - d * d / (peak + d - startCompression);
            c *= newPeak / peak;
            const float g = 1.0f - 1.0f / (desaturation * (peak - newPeak) + 1.0f);
            return glm::clamp(glm::mix(c, glm::vec3(newPeak), g), 0.0f, 1.0f);
        }
        case ToneOperator::Linear:
            return glm::clamp(c, 0.0f, 1.0f);
    }
    return c;
}

glm::vec3 brightPass(glm::vec3 c, float threshold, float knee) {
    const float br = std::max({c.r, c.g, c.b});
    float rq = std::clamp(br - threshold + knee, 0.0f, 2.0f * knee);
    rq = rq * rq / (4.0f * knee + 1e-5f);
    const float w = std::max(rq, br - threshold) / std::max(br, 1e-5f);
    return c * std::max(w, 0.0f);
}

ImageRGBA downsample2(const ImageRGBA& in) {
    const int w = (in.width() + 1) / 2, h = (in.height() + 1) / 2;
    return mapPixels(w, h, [&](int x, int y) { return box4(in, 2 * x + 1, 2 * y + 1); });
}

namespace {

// The normalised Gaussian of radius ceil(3 sigma), offsets -r..r.
std::vector<double> gaussianKernel(float sigma) {
    const int r = std::max(1, static_cast<int>(std::ceil(3.0f * sigma)));
    std::vector<double> k(static_cast<std::size_t>(2 * r + 1));
    double sum = 0.0;
    for (int i = -r; i <= r; ++i)
        sum += k[static_cast<std::size_t>(i + r)] = std::exp(-0.5 * i * i / (double(sigma) * sigma));
    for (double& v : k) v /= sum;
    return k;
}

// `kernel` (offsets -r..r) convolved with itself m times, cut at `radius` and normalised: the weights of
// offsets 0..radius.
std::vector<float> repeatedKernel(const std::vector<double>& kernel, int m, int radius) {
    std::vector<double> sum = kernel;
    for (int i = 1; i < m; ++i) {
        std::vector<double> next(sum.size() + kernel.size() - 1, 0.0);
        for (std::size_t a = 0; a < sum.size(); ++a)
            for (std::size_t b = 0; b < kernel.size(); ++b) next[a + b] += sum[a] * kernel[b];
        sum = std::move(next);
    }
    const int centre = static_cast<int>(sum.size() / 2);
    radius = std::min(radius, centre);
    double total = 0.0;
    for (int k = -radius; k <= radius; ++k) total += sum[static_cast<std::size_t>(centre + k)];
    std::vector<float> w(static_cast<std::size_t>(radius + 1));
    for (int k = 0; k <= radius; ++k)
        w[static_cast<std::size_t>(k)] =
            static_cast<float>(sum[static_cast<std::size_t>(centre + k)] / total);
    return w;
}

int cutRadius(float sigma, int m) {
    return std::max(1, static_cast<int>(std::ceil(3.0 * sigma * std::sqrt(double(m)))));
}

}  // namespace

std::vector<std::vector<float>> repeatedGaussian(float sigma, int iterations) {
    if (!(sigma > 0.0f) || cutRadius(sigma, 1) > MAX_BLUR_RADIUS)
        throw Error("post: bloom sigma must be above 0 and at most 10.6 pixels (a blur's radius is 3 sigma)");
    int m = 1;  // blurs a pass
    while (m < iterations && cutRadius(sigma, m + 1) <= MAX_BLUR_RADIUS) ++m;
    const std::vector<double> kernel = gaussianKernel(sigma);
    std::vector<std::vector<float>> passes;
    for (int left = iterations; left > 0; left -= m) {
        const int here = std::min(m, left);
        passes.push_back(repeatedKernel(kernel, here, cutRadius(sigma, here)));
    }
    return passes;
}

ImageRGBA separableBlur(const ImageRGBA& in, std::span<const float> weights) {
    const int r = static_cast<int>(weights.size()) - 1;
    const auto w = [&](int k) { return weights[static_cast<std::size_t>(std::abs(k))]; };
    const ImageRGBA h = mapPixels(in.width(), in.height(), [&](int x, int y) {
        glm::vec4 s(0.0f);
        for (int k = -r; k <= r; ++k) s += w(k) * clampedAt(in, x + k, y);
        return s;
    });
    return mapPixels(in.width(), in.height(), [&](int x, int y) {
        glm::vec4 s(0.0f);
        for (int k = -r; k <= r; ++k) s += w(k) * clampedAt(h, x, y + k);
        return s;
    });
}

ImageRGBA gaussianBlur(const ImageRGBA& in, float sigma) {
    return separableBlur(in, repeatedGaussian(sigma, 1).front());
}

ImageRGBA upsample(const ImageRGBA& in, int w, int h) {
    const float sx = static_cast<float>(in.width()) / static_cast<float>(w);
    const float sy = static_cast<float>(in.height()) / static_cast<float>(h);
    return mapPixels(w, h,
                     [&](int x, int y) { return bilinearClamped(in, (x + 0.5f) * sx, (y + 0.5f) * sy); });
}

ImageRGBA downsample13(const ImageRGBA& in, bool karis) {
    const int w = (in.width() + 1) / 2, h = (in.height() + 1) / 2;
    return mapPixels(w, h, [&](int x, int y) {
        // Source corner between the output pixel's four texels; the 13 taps are 2 x 2 box averages at
        // corners -2..2 around it, grouped into a centre box and four overlapping corner boxes.
        const int cx = 2 * x + 1, cy = 2 * y + 1;
        const glm::vec4 a = box4(in, cx - 2, cy - 2), b = box4(in, cx, cy - 2), c = box4(in, cx + 2, cy - 2);
        const glm::vec4 d = box4(in, cx - 1, cy - 1), e = box4(in, cx + 1, cy - 1);
        const glm::vec4 f = box4(in, cx - 2, cy), g = box4(in, cx, cy), hh = box4(in, cx + 2, cy);
        const glm::vec4 i = box4(in, cx - 1, cy + 1), j = box4(in, cx + 1, cy + 1);
        const glm::vec4 k = box4(in, cx - 2, cy + 2), l = box4(in, cx, cy + 2), m = box4(in, cx + 2, cy + 2);
        const glm::vec4 boxes[5] = {0.25f * (d + e + i + j), 0.25f * (a + b + f + g),
                                    0.25f * (b + c + g + hh), 0.25f * (f + g + k + l),
                                    0.25f * (g + hh + l + m)};
        const float base[5] = {0.5f, 0.125f, 0.125f, 0.125f, 0.125f};
        glm::vec4 s(0.0f);
        float wsum = 0.0f;
        for (int q = 0; q < 5; ++q) {
            const float wq = base[q] * (karis ? 1.0f / (1.0f + luminance(glm::vec3(boxes[q]))) : 1.0f);
            s += wq * boxes[q];
            wsum += wq;
        }
        return s / wsum;
    });
}

ImageRGBA tentUpsampleAdd(const ImageRGBA& low, const ImageRGBA& base) {
    const float sx = static_cast<float>(low.width()) / static_cast<float>(base.width());
    const float sy = static_cast<float>(low.height()) / static_cast<float>(base.height());
    return mapPixels(base.width(), base.height(), [&](int x, int y) {
        const float fx = (x + 0.5f) * sx, fy = (y + 0.5f) * sy;
        glm::vec4 s(0.0f);
        for (int j = -1; j <= 1; ++j)
            for (int i = -1; i <= 1; ++i) {
                const float wt = static_cast<float>((2 - std::abs(i)) * (2 - std::abs(j))) / 16.0f;
                s += wt * bilinearClamped(low, fx + static_cast<float>(i), fy + static_cast<float>(j));
            }
        return base.at(x, y) + s;
    });
}

ImageRGBA glareStreaks(const ImageRGBA& bright, const GlareSettings& g) {
    ImageRGBA total(bright.width(), bright.height(), glm::vec4(0.0f));
    const std::array<glm::vec3, 4> tints = glareTints(g.chromatic);
    for (int s = 0; s < g.streaks; ++s) {
        const float angle = g.rotation + 2.0f * PI_F * static_cast<float>(s) / static_cast<float>(g.streaks);
        const float dx = std::cos(angle), dy = -std::sin(angle);  // image y runs down
        ImageRGBA cur = bright;
        for (int p = 0; p < g.passes; ++p) {
            // Pass p: 4 samples 4^p pixels apart along the streak, weights attenuation^(step * k),
            // normalised (a streak spreads its source's energy, it does not add to it); the last pass
            // tints its samples when chromatic.
            const float step = std::pow(4.0f, static_cast<float>(p));
            const bool last = p + 1 == g.passes;
            float wsum = 0.0f;
            for (int k = 0; k < 4; ++k) wsum += std::pow(g.attenuation, step * static_cast<float>(k));
            cur = mapPixels(cur.width(), cur.height(), [&](int x, int y) {
                glm::vec3 acc(0.0f);
                for (int k = 0; k < 4; ++k) {
                    const float wk = std::pow(g.attenuation, step * static_cast<float>(k)) / wsum;
                    const glm::vec3 tint = last ? tints[static_cast<std::size_t>(k)] : glm::vec3(1.0f);
                    acc += wk * tint *
                           glm::vec3(bilinearZero(cur, x + 0.5f + dx * step * k, y + 0.5f + dy * step * k));
                }
                return glm::vec4(acc, 1.0f);
            });
        }
        for (std::size_t i = 0; i < total.size(); ++i) total.data()[i] += cur.data()[i];
    }
    const float norm = 1.0f / static_cast<float>(std::max(1, g.streaks));
    for (glm::vec4& v : total.pixels()) v = glm::vec4(glm::vec3(v) * norm, 1.0f);
    return total;
}

ImageRGBA bloom(const ImageRGBA& frame, const BloomSettings& b) {
    const int w = frame.width(), h = frame.height();
    if (b.mode == BloomMode::Paper) {
        // Bright pass, then the images at 1/2^firstLevel and 1/2^(firstLevel + 1) of the frame blurred
        // `iterations` times each (in as few passes: repeatedGaussian), summed at the first one's size (the
        // second upsampled to it), then upsampled to the frame's: the GPU's composite then reads one image,
        // not two (about 5 ms at 1280x720 on llvmpipe for each).
        ImageRGBA half = mapPixels(w, h, [&](int x, int y) {
            return glm::vec4(brightPass(glm::vec3(frame.at(x, y)), b.threshold, b.knee), 1.0f);
        });
        for (int l = 0; l < b.firstLevel; ++l) half = downsample2(half);
        ImageRGBA quarter = downsample2(half);
        for (const std::vector<float>& kernel : repeatedGaussian(b.sigma, std::max(b.iterations, 0))) {
            half = separableBlur(half, kernel);
            quarter = separableBlur(quarter, kernel);
        }
        const ImageRGBA lower = upsample(quarter, half.width(), half.height());
        for (std::size_t i = 0; i < half.size(); ++i) half.data()[i] += lower.data()[i];
        const ImageRGBA a = upsample(half, w, h);
        return mapPixels(w, h, [&](int x, int y) { return b.strength * a.at(x, y); });
    }
    if (b.mode == BloomMode::Modern) {
        // Downsample chain (Karis average on the first level), then tent upsamples accumulating every
        // level; divided by the level count, the result has the frame's total energy.
        std::vector<ImageRGBA> mips;
        mips.push_back(downsample13(frame, true));
        for (int l = 1; l < b.levels && (mips.back().width() > 1 || mips.back().height() > 1); ++l)
            mips.push_back(downsample13(mips.back(), false));
        ImageRGBA up = mips.back();
        for (int l = static_cast<int>(mips.size()) - 2; l >= 0; --l)
            up = tentUpsampleAdd(up, mips[static_cast<std::size_t>(l)]);
        const float inv = 1.0f / static_cast<float>(mips.size());
        const ImageRGBA full = upsample(up, w, h);
        return mapPixels(w, h, [&](int x, int y) { return full.at(x, y) * inv; });
    }
    return ImageRGBA(w, h, glm::vec4(0.0f));
}

ImageRGBA applyPost(const ImageRGBA& hdr, const PostSettings& s, const Exposure& e) {
    const int w = hdr.width(), h = hdr.height();
    const ImageRGBA exposed = mapPixels(w, h, [&](int x, int y) {
        const glm::vec4 p = hdr.at(x, y);
        return glm::vec4(glm::vec3(p) * e.scale, p.a);
    });
    ImageRGBA frame = exposed;
    if (s.bloom.mode == BloomMode::Paper) {
        const ImageRGBA add = bloom(exposed, s.bloom);
        for (std::size_t i = 0; i < frame.size(); ++i)
            frame.data()[i] += glm::vec4(glm::vec3(add.data()[i]), 0.0f);
    } else if (s.bloom.mode == BloomMode::Modern) {
        const ImageRGBA b = bloom(exposed, s.bloom);
        for (std::size_t i = 0; i < frame.size(); ++i) {
            glm::vec4& p = frame.data()[i];
            p = glm::vec4(glm::mix(glm::vec3(p), glm::vec3(b.data()[i]), s.bloom.weight), p.a);
        }
    }
    if (s.glare.preset != GlarePreset::Off) {
        // Streaks from the exposed frame's bright pass at a quarter of the frame (the light itself, not
        // its bloom).
        const ImageRGBA src = downsample2(downsample2(mapPixels(w, h, [&](int x, int y) {
            return glm::vec4(brightPass(glm::vec3(exposed.at(x, y)), s.glare.threshold, 0.5f), 1.0f);
        })));
        const ImageRGBA streaks = upsample(glareStreaks(src, s.glare), w, h);
        for (std::size_t i = 0; i < frame.size(); ++i)
            frame.data()[i] += glm::vec4(s.glare.strength * glm::vec3(streaks.data()[i]), 0.0f);
    }
    return mapPixels(w, h, [&](int x, int y) {
        const glm::vec4 p = frame.at(x, y);
        return glm::vec4(toneMap(glm::vec3(p), s.exposure.op, e.white), std::clamp(p.a, 0.0f, 1.0f));
    });
}

ImageRGBA applyPost(const ImageRGBA& hdr, const PostSettings& s) {
    return applyPost(hdr, s, computeExposure(measureLuminance(hdr, s.exposure.sampleGrid), s.exposure));
}

}  // namespace arlight::post
