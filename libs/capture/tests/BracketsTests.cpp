// Brackets: LDR exposures synthesised from a shipped HDRI through a known camera curve, merged back.
#include <gtest/gtest.h>
#include <libexif/exif-data.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "arlight/capture/Brackets.h"
#include "arlight/core/Error.h"
#include "arlight/envmap/EnvMap.h"

namespace fs = std::filesystem;
using namespace arlight;

namespace {

// A camera: code = round(255 f(exposure)), f(x) = x^(1 / 2.2) with a soft shoulder, clipped.
float cameraCurve(float x) {
    return std::pow(std::clamp(x / (1.0f + 0.1f * x), 0.0f, 1.0f), 1.0f / 2.2f);
}
// Its inverse (exposure of a code), for the curve comparison.
double inverseCurve(double v) {
    const double y = std::pow(v, 2.2);  // y = x / (1 + 0.1 x)
    return y / (1.0 - 0.1 * y);
}

capture::LdrImage expose(const ImageRGB& radiance, double time) {
    capture::LdrImage img;
    img.width = radiance.width();
    img.height = radiance.height();
    img.rgb.resize(static_cast<std::size_t>(img.width) * img.height * 3);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            for (int c = 0; c < 3; ++c)
                img.rgb[(static_cast<std::size_t>(y) * img.width + x) * 3 + c] = static_cast<unsigned char>(
                    std::lround(255.0f * cameraCurve(radiance.at(x, y)[c] * static_cast<float>(time))));
    return img;
}

fs::path outDir() {
    const fs::path d = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "capture";
    fs::create_directories(d);
    return d;
}

}  // namespace

TEST(Brackets, MergedProbeMatchesTheOriginalAndTheCurveIsRecovered) {
    const envmap::EnvMap env = envmap::loadEnvMap(fs::path(ARLIGHT_ASSET_DIR) / "hdri" / "apartment.exr");
    const ImageRGB& radiance = env.image();
    // Five exposures two stops apart around one that puts the mean near the middle of the range.
    double mean = 0.0;
    for (const glm::vec3& p : radiance.pixels()) mean += (p.r + p.g + p.b) / 3.0;
    mean /= static_cast<double>(radiance.size());
    std::vector<capture::LdrImage> brackets;
    std::vector<double> times;
    for (int k = -2; k <= 2; ++k) {
        times.push_back(0.2 / mean * std::pow(4.0, k));
        brackets.push_back(expose(radiance, times.back()));
    }
    const capture::ResponseCurve response = capture::calibrateResponse(brackets, times);
    const ImageRGB merged = capture::mergeBrackets(brackets, times, response);
    ASSERT_EQ(merged.width(), radiance.width());

    // The curve, up to OpenCV's normalisation (exposure 1 at code 128), where 8 bits resolve it: below code
    // 32 one code step is more than 7% of the exposure.
    double worstCurve = 0.0;
    for (int code = 32; code <= 240; ++code) {
        const double want = inverseCurve(code / 255.0) / inverseCurve(128 / 255.0);
        for (int c = 0; c < 3; ++c)
            worstCurve = std::max(
                worstCurve, std::abs(response.exposure[static_cast<std::size_t>(code)][c] / want - 1.0));
    }
    std::printf("recovered response: worst relative error %.2f%% over codes 32..240\n", 100.0 * worstCurve);
    EXPECT_LT(worstCurve, 0.05);

    // The radiance, up to the same constant (the median ratio), where some exposure saw it well.
    std::vector<double> ratios;
    std::vector<std::pair<std::size_t, int>> seen;
    for (std::size_t i = 0; i < radiance.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            bool well = false;
            for (const capture::LdrImage& b : brackets) {
                const int code = b.rgb[i * 3 + c];
                well |= code >= 16 && code <= 240;
            }
            if (!well || !(radiance.data()[i][c] > 0.0f)) continue;
            seen.emplace_back(i, c);
            ratios.push_back(merged.data()[i][c] / radiance.data()[i][c]);
        }
    ASSERT_GT(seen.size(), radiance.size() * 2);
    std::vector<double> sorted = ratios;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                     sorted.end());
    const double scale = sorted[sorted.size() / 2];
    double sum = 0.0, worst = 0.0;
    std::vector<double> errors;
    for (double r : ratios) {
        const double e = std::abs(r / scale - 1.0);
        errors.push_back(e);
        sum += e;
        worst = std::max(worst, e);
    }
    std::sort(errors.begin(), errors.end());
    const double p95 = errors[errors.size() * 95 / 100], p99 = errors[errors.size() * 99 / 100];
    std::printf(
        "merged radiance: %zu channel texels well exposed, mean relative error %.2f%%, 95th percentile "
        "%.2f%%, 99th %.2f%%, max %.2f%%\n",
        seen.size(), 100.0 * sum / static_cast<double>(ratios.size()), 100.0 * p95, 100.0 * p99,
        100.0 * worst);
    EXPECT_LT(sum / static_cast<double>(ratios.size()), 0.05);
    EXPECT_LT(p95, 0.05);

    // The curve saved and read back merges the same.
    const fs::path file = outDir() / "response.json";
    capture::saveResponse(file, response);
    const capture::ResponseCurve again = capture::loadResponse(file);
    for (int code = 0; code < 256; ++code)
        for (int c = 0; c < 3; ++c)
            EXPECT_FLOAT_EQ(again.exposure[static_cast<std::size_t>(code)][c],
                            response.exposure[static_cast<std::size_t>(code)][c]);
}

TEST(Brackets, AlignmentUndoesAShift) {
    const envmap::EnvMap env = envmap::loadEnvMap(fs::path(ARLIGHT_ASSET_DIR) / "hdri" / "studio.exr");
    const capture::LdrImage a = expose(env.image(), 2.0);
    capture::LdrImage b = expose(env.image(), 8.0);
    // Shift the second by (5, -3) pixels (edge texels repeated).
    capture::LdrImage shifted = b;
    for (int y = 0; y < b.height; ++y)
        for (int x = 0; x < b.width; ++x) {
            const int sx = std::clamp(x - 5, 0, b.width - 1), sy = std::clamp(y + 3, 0, b.height - 1);
            for (int c = 0; c < 3; ++c)
                shifted.rgb[(static_cast<std::size_t>(y) * b.width + x) * 3 + c] =
                    b.rgb[(static_cast<std::size_t>(sy) * b.width + sx) * 3 + c];
        }
    std::vector<capture::LdrImage> brackets{a, shifted};
    capture::alignBrackets(brackets);
    // Away from the borders, the aligned second image equals the unshifted one.
    int differ = 0, n = 0;
    for (int y = 10; y < b.height - 10; ++y)
        for (int x = 10; x < b.width - 10; ++x, ++n)
            differ += brackets[1].rgb[(static_cast<std::size_t>(y) * b.width + x) * 3 + 1] !=
                      b.rgb[(static_cast<std::size_t>(y) * b.width + x) * 3 + 1];
    EXPECT_LT(differ, n / 100) << "aligned image differs at " << differ << " of " << n << " texels";
}

TEST(Brackets, BadInputGetsClearErrors) {
    const fs::path dir = outDir();
    auto message = [](auto&& f) {
        try {
            f();
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    capture::LdrImage a;
    a.width = 4, a.height = 2, a.rgb.assign(24, 100);
    a.source = "a.jpg";
    capture::LdrImage b = a;
    b.width = 2, b.height = 2, b.rgb.assign(12, 100);
    b.source = "b.jpg";
    EXPECT_EQ(message([&] { capture::mergeBrackets({a}, {1.0}, {}); }),
              "merging exposures needs at least two images (got 1)");
    EXPECT_EQ(message([&] {
                  capture::calibrateResponse({a, b}, {1.0, 2.0});
              }),
              "b.jpg: is 2x2, the first image is 4x2");
    EXPECT_EQ(message([&] {
                  capture::calibrateResponse({a, a}, {1.0});
              }),
              "merging exposures needs one exposure time per image (2 images, 1 times)");
    // One exposure time for all (merged into values of 1.7e32 with exit 0).
    EXPECT_EQ(
        message([&] {
            capture::calibrateResponse({a, a}, {0.5, 0.5});
        }),
        "a.jpg and the other brackets: have exposure times from 0.5 s to 0.5 s: a merge needs two at least a "
        "third of a stop (1.26x) apart");
    EXPECT_NE(message([&] {
                  capture::calibrateResponse({a, a}, {1.0, -2.0});
              }).find("a.jpg: needs a positive exposure time"),
              std::string::npos);
    // Files: missing, not an image, a truncated JPEG; a response file that is not one.
    EXPECT_EQ(message([&] { capture::readLdr(dir / "none.jpg"); }),
              (dir / "none.jpg").string() + ": cannot open: no such file");
    std::ofstream(dir / "text.jpg") << "not a picture";
    EXPECT_NE(
        message([&] { capture::readLdr(dir / "text.jpg"); }).find("text.jpg: cannot be read as an image"),
        std::string::npos);
    std::ofstream(dir / "curve.json") << R"({"format": "arlight-response", "exposure": [[1, 1, 1]]})";
    EXPECT_EQ(message([&] { capture::loadResponse(dir / "curve.json"); }),
              (dir / "curve.json").string() + ": needs 'exposure': 256 entries of [r, g, b]");
    std::ofstream(dir / "other.json") << R"({"a": 1})";
    EXPECT_NE(
        message([&] { capture::loadResponse(dir / "other.json"); }).find("is not an arlight response curve"),
        std::string::npos);
    EXPECT_FALSE(capture::exifExposureTime(dir / "text.jpg").has_value());
}

TEST(Brackets, ExposureTimeComesFromExif) {
    // A JPEG with an EXIF block (written with libexif) holding ExposureTime = 1/125 s.
    ExifData* ed = exif_data_new();
    exif_data_set_byte_order(ed, EXIF_BYTE_ORDER_INTEL);
    exif_data_fix(ed);
    ExifEntry* e = exif_entry_new();
    exif_content_add_entry(ed->ifd[EXIF_IFD_EXIF], e);
    exif_entry_initialize(e, EXIF_TAG_EXPOSURE_TIME);
    ASSERT_NE(e->data, nullptr);
    exif_set_rational(e->data, EXIF_BYTE_ORDER_INTEL, ExifRational{1, 125});
    exif_entry_unref(e);
    unsigned char* block = nullptr;
    unsigned int blockSize = 0;
    exif_data_save_data(ed, &block, &blockSize);
    exif_data_unref(ed);
    ASSERT_GT(blockSize, 6u);
    std::vector<unsigned char> jpeg;
    cv::imencode(".jpg", cv::Mat(16, 16, CV_8UC3, cv::Scalar(40, 80, 120)), jpeg);
    // SOI, then APP1 (length includes its own two bytes), then the rest of the JPEG.
    std::vector<unsigned char> file(jpeg.begin(), jpeg.begin() + 2);
    file.insert(file.end(), {0xFF, 0xE1, static_cast<unsigned char>((blockSize + 2) >> 8),
                             static_cast<unsigned char>((blockSize + 2) & 0xFF)});
    file.insert(file.end(), block, block + blockSize);
    file.insert(file.end(), jpeg.begin() + 2, jpeg.end());
    free(block);
    const fs::path path = outDir() / "exif.jpg";
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
    const std::optional<double> t = capture::exifExposureTime(path);
    ASSERT_TRUE(t.has_value());
    EXPECT_DOUBLE_EQ(*t, 1.0 / 125.0);
    const capture::LdrImage img = capture::readLdr(path);
    EXPECT_EQ(img.width, 16);
    EXPECT_NEAR(img.rgb[0], 120, 3);  // red first
}
