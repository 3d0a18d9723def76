#pragma once
// The post chain on the linear HDR frame, CPU reference (GpuPost.h runs the same passes on the GPU):
//   1. Exposure: the frame's log-average luminance (Reinhard 2002: Lavg = exp(mean(log(delta + Lw))),
//      over every pixel or the paper's 64 x 64 samples), the key a (fixed, or estimated from the 1st and
//      99th percentile luminances, Reinhard 2002 JGT eq. 4), giving the exposure scale s = a / Lavg; or a
//      manual exposure, s = 2^EV; with eye adaptation over time in EV (Adaptation.h).
//   2. Bloom on the exposed frame s * L: the paper's (bright pass with a soft knee, separable Gaussian
//      blurs of two reduced images, 1/4 and 1/8 of the frame by default, repeated, the second added to the
//      first at its size, added with a strength;
//      the paper used 512 and 256 textures), or the energy-conserving
//      chain of Jimenez 2014 (13-tap downsamples with Karis' firefly average on the first level, 3x3 tent
//      upsamples, mixed with a small weight, no threshold).
//   3. Glare: Kawase's streaks from the bright pass at 1/4 resolution, added.
//   4. Tone curve: Reinhard (Ld = L (1 + L / Lwhite^2) / (1 + L) on luminance, colour scaled by Ld / L),
//      ACES (Hill's fit of the RRT + ODT), Khronos PBR Neutral, or linear (clamped).
// Thresholds and the white point are in exposed units (1 = the display's white before the curve), so
// they do not depend on the probe's radiance scale. Dazzling reflection is not a separate pass: the
// bright pass sees the object's own specular reflections in the HDR frame, so a sun mirrored in a glossy
// object blooms and streaks like the sun itself (docs/post.md).
// Sizes: the half- and quarter-resolution images are ceil(w / 2^k) x ceil(h / 2^k); every filter clamps
// at the image edges, except glare sampling, which reads zero outside.

#include <array>
#include <glm/vec3.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "arlight/core/Image.h"
#include "arlight/core/Settings.h"

namespace arlight::post {

enum class ToneOperator { Reinhard, Aces, Neutral, Linear };
enum class BloomMode { Off, Paper, Modern };
enum class GlarePreset { Off, Cross, Snow, Sunny };

struct ExposureSettings {
    bool manual = false;               ///< manual: scale 2^ev; else a / Lavg (+ ev as a compensation)
    float ev = 0.0f;                   ///< EV100-style exposure compensation (stops)
    std::optional<float> key = 0.18f;  ///< Reinhard's key a; nullopt = automatic (JGT eq. 4)
    std::optional<float> white = {};  ///< Reinhard's Lwhite in exposed units; nullopt = automatic (JGT eq. 5)
    /// Metering samples: the pixels under the cell centres of an N x N grid, at most one per pixel along
    /// each axis (a frame narrower than N is read at every column); 0: every pixel. The paper's is 64. 256
    /// reads 1/14 of a 1280x720 frame, and its pictures are within 1 code of every pixel's metering
    /// (67 dB and above on the shipped demos; docs/post.md).
    int sampleGrid = 256;
    ToneOperator op = ToneOperator::Reinhard;
};

struct BloomSettings {
    BloomMode mode = BloomMode::Off;
    float threshold = 1.0f;  ///< paper: exposed luminance where the bright pass starts
    float knee = 0.5f;       ///< paper: soft-knee width around the threshold
    float strength = 0.3f;   ///< paper: added blur times this
    float sigma = 2.0f;      ///< paper: Gaussian sigma in pixels of each reduced image
    int iterations = 2;      ///< paper: blur repetitions ("repeated to spread")
    int firstLevel =
        2;           ///< paper: blurred images at 1/2^firstLevel and 1/2^(firstLevel+1) of the frame (>= 1)
    int levels = 6;  ///< modern: mip levels below the frame
    float weight = 0.04f;  ///< modern: mix weight of the bloom
};

struct GlareSettings {
    GlarePreset preset = GlarePreset::Off;
    int streaks = 4;              ///< directions: 4, 6 or 8 (from the preset unless set)
    float rotation = 0.7853982f;  ///< radians of the first streak from +x
    int passes = 3;               ///< per direction; sample step 4^pass
    float attenuation = 0.92f;    ///< per-sample falloff, weight = attenuation^(step * sample)
    float strength = 0.1f;        ///< added streaks times this (each streak carries its source's energy)
    float threshold = 6.0f;       ///< exposed luminance where the streak source starts (soft knee 0.5)
    bool chromatic = false;  ///< tint the last pass's samples (blue, green, red outward) like diffraction
};

struct PostSettings {
    ExposureSettings exposure;
    BloomSettings bloom;
    GlareSettings glare;
};

/// A preset's streak count, rotation and chromatic tint (cross: 4 at 45 degrees; snow cross: 6 at 0 and
/// chromatic; sunny cross: 8 at 22.5 degrees and chromatic).
GlareSettings glarePreset(GlarePreset preset);

/// The last glare pass's per-sample tints (all white unless chromatic), each of luminance 1.
std::array<glm::vec3, 4> glareTints(bool chromatic);

/// The names of the tone curves, bloom modes and glare presets, in the order docs and panels list them.
const std::vector<std::pair<std::string, ToneOperator>>& toneOperatorNames();
const std::vector<std::pair<std::string, BloomMode>>& bloomModeNames();
const std::vector<std::pair<std::string, GlarePreset>>& glarePresetNames();

/// The post chain as a scene sets it up: on or off, its settings, and the eye adaptation's half-lives.
struct PostOptions {
    bool enabled = true;
    PostSettings settings;
    float brighten = 0.6f, darken = 0.25f;  ///< seconds: adaptation half-lives toward brighter / darker
};

/// The post chain's settings, declared once: the scene file's "post" section, the `render` and `tonemap`
/// flags, the viewer's lens controls and panel (core/Settings.h).
const settings::Schema<PostOptions>& postSchema();

/// Parses the names above; throws Error listing the accepted ones.
ToneOperator parseToneOperator(const std::string& text);
BloomMode parseBloomMode(const std::string& text);
GlarePreset parseGlarePreset(const std::string& text);

/// Rec. 709 luminance of linear RGB.
float luminance(glm::vec3 c);

/// Luminance statistics of a frame: log-average (luminance floored at 1e-6), and the 1st and 99th percentiles
/// from a histogram of log2 luminance (HISTOGRAM_BINS bins over [LOG2_MIN, LOG2_MAX]; zero pixels excluded).
struct LuminanceStats {
    double logAverage = 0.0;        ///< exp(mean(log(max(L, 1e-6))))
    float low = 0.0f, high = 0.0f;  ///< 1st and 99th percentile luminance (bin centres)
    std::size_t count = 0;
};
inline constexpr int HISTOGRAM_BINS = 256;
inline constexpr float LOG2_MIN = -20.0f, LOG2_MAX = 20.0f;

/// Statistics over every pixel (sampleGrid 0) or the pixels under the cell centres of an
/// min(N, width) x min(N, height) grid (ExposureSettings::sampleGrid).
LuminanceStats measureLuminance(const ImageRGBA& hdr, int sampleGrid);

/// Reinhard's automatic key (JGT 2002 eq. 4): 0.18 * 4^((2 log2 Lavg - log2 L1 - log2 L99) / (log2 L99 - log2
/// L1)).
float autoKey(const LuminanceStats& s);
/// Reinhard's automatic white (JGT eq. 5): 1.5 * 2^(log2 L99 - log2 L1 - 5), in exposed units.
float autoWhite(const LuminanceStats& s, float scale);

/// The exposure scale of a frame (before adaptation) and the white point, in exposed units.
struct Exposure {
    float scale = 1.0f, white = 1e30f;
};
Exposure computeExposure(const LuminanceStats& s, const ExposureSettings& e);

/// Reinhard's global curve on an exposed luminance: L (1 + L / white^2) / (1 + L).
float reinhardCurve(float exposedLuminance, float white);

/// The tone curve on an exposed colour (already multiplied by the scale); display-linear, in [0, 1].
glm::vec3 toneMap(glm::vec3 exposed, ToneOperator op, float white);

/// Bright pass with a soft knee on an exposed colour (Karis): the part above threshold, blended over
/// [threshold - knee, threshold + knee].
glm::vec3 brightPass(glm::vec3 exposed, float threshold, float knee);

// The filters, on images (CPU reference of each GPU pass).
/// 2 x 2 box downsample to ceil(w/2) x ceil(h/2), edge-clamped.
ImageRGBA downsample2(const ImageRGBA& in);
/// Separable Gaussian, horizontal then vertical, radius ceil(3 sigma), edge-clamped, normalised weights.
ImageRGBA gaussianBlur(const ImageRGBA& in, float sigma);
/// A separable blur by a symmetric kernel, horizontal then vertical, edge-clamped: weights[k] is that of
/// offsets +k and -k.
ImageRGBA separableBlur(const ImageRGBA& in, std::span<const float> weights);

/// The widest blur pass's radius (the GPU's kernels are constants of their programs).
inline constexpr int MAX_BLUR_RADIUS = 32;
/// The kernels of `iterations` Gaussian blurs of `sigma` (each of radius ceil(3 sigma)) in as few passes as
/// MAX_BLUR_RADIUS allows: a pass that stands for m of them applies the kernel convolved with itself m
/// times, which has the same interior result, cut at ceil(3 sigma sqrt(m)) (the 3 sigma of the repeated
/// kernel, whose sigma is sqrt(m) times the kernel's) and normalised. Paper bloom's 2 blurs of sigma 2 are
/// one pass of radius 9, against two of radius 6: 19 taps a pixel and direction instead of 26. What
/// differs from repeating the blur: the tails beyond the cut (1e-3 of the weight) and the edges, clamped
/// once instead of once a blur. Throws when one blur alone is wider than MAX_BLUR_RADIUS.
std::vector<std::vector<float>> repeatedGaussian(float sigma, int iterations);
/// Bilinear upsample to w x h (pixel centres aligned), edge-clamped.
ImageRGBA upsample(const ImageRGBA& in, int w, int h);
/// Jimenez's 13-tap downsample (optionally with Karis' per-box weights 1 / (1 + luma)).
ImageRGBA downsample13(const ImageRGBA& in, bool karis);
/// 3 x 3 tent upsample of `low` to w x h, added to `base` (same size as the result).
ImageRGBA tentUpsampleAdd(const ImageRGBA& low, const ImageRGBA& base);
/// Kawase streaks of a bright image: `directions` streaks, `passes` passes each (GlareSettings).
ImageRGBA glareStreaks(const ImageRGBA& bright, const GlareSettings& g);

/// The bloom image to add to (paper) or mix with (modern) the exposed frame, at full size.
ImageRGBA bloom(const ImageRGBA& exposedFrame, const BloomSettings& b);

/// The whole chain on a linear HDR frame with a given exposure: display-linear RGBA in [0, 1].
ImageRGBA applyPost(const ImageRGBA& hdr, const PostSettings& s, const Exposure& exposure);
/// The whole chain measuring the frame's own exposure (no adaptation).
ImageRGBA applyPost(const ImageRGBA& hdr, const PostSettings& s);

}  // namespace arlight::post
