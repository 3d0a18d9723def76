#include "arlight/capture/Brackets.h"

#include <libexif/exif-data.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>
#include <string>

#include "arlight/core/AtomicFile.h"
#include "arlight/core/Error.h"
#include "arlight/io/JsonFile.h"

namespace arlight::capture {
namespace fs = std::filesystem;

namespace {

// Our RGB bytes as an OpenCV BGR matrix (a copy).
cv::Mat toMat(const LdrImage& img) {
    cv::Mat m(img.height, img.width, CV_8UC3);
    for (int y = 0; y < img.height; ++y) {
        const unsigned char* src = img.rgb.data() + static_cast<std::size_t>(y) * img.width * 3;
        unsigned char* dst = m.ptr<unsigned char>(y);
        for (int x = 0; x < img.width; ++x) {
            dst[3 * x] = src[3 * x + 2];
            dst[3 * x + 1] = src[3 * x + 1];
            dst[3 * x + 2] = src[3 * x];
        }
    }
    return m;
}

LdrImage fromMat(const cv::Mat& m, const fs::path& source) {
    LdrImage img;
    img.width = m.cols;
    img.height = m.rows;
    img.source = source;
    img.rgb.resize(static_cast<std::size_t>(m.cols) * m.rows * 3);
    for (int y = 0; y < m.rows; ++y) {
        const unsigned char* src = m.ptr<unsigned char>(y);
        unsigned char* dst = img.rgb.data() + static_cast<std::size_t>(y) * m.cols * 3;
        for (int x = 0; x < m.cols; ++x) {
            dst[3 * x] = src[3 * x + 2];
            dst[3 * x + 1] = src[3 * x + 1];
            dst[3 * x + 2] = src[3 * x];
        }
    }
    return img;
}

std::string nameOf(const LdrImage& img, std::size_t i) {
    return img.source.empty() ? "bracket " + std::to_string(i + 1) : img.source.string();
}

// Throws unless the brackets and times can be merged; returns them as OpenCV matrices.
std::vector<cv::Mat> checked(const std::vector<LdrImage>& brackets, const std::vector<double>& times,
                             std::vector<float>& t) {
    if (brackets.size() < 2)
        throw Error("merging exposures needs at least two images (got " + std::to_string(brackets.size()) +
                    ")");
    if (times.size() != brackets.size())
        throw Error("merging exposures needs one exposure time per image (" +
                    std::to_string(brackets.size()) + " images, " + std::to_string(times.size()) + " times)");
    std::vector<cv::Mat> mats;
    t.clear();
    for (std::size_t i = 0; i < brackets.size(); ++i) {
        const LdrImage& b = brackets[i];
        if (b.width < 1 || b.height < 1 || b.rgb.size() != static_cast<std::size_t>(b.width) * b.height * 3)
            fail(nameOf(b, i), "is empty or malformed");
        if (b.width != brackets[0].width || b.height != brackets[0].height)
            fail(nameOf(b, i), "is " + std::to_string(b.width) + "x" + std::to_string(b.height) +
                                   ", the first image is " + std::to_string(brackets[0].width) + "x" +
                                   std::to_string(brackets[0].height));
        if (!(times[i] > 0.0) || !std::isfinite(times[i]))
            fail(nameOf(b, i), "needs a positive exposure time (got " + std::to_string(times[i]) + ")");
        mats.push_back(toMat(b));
        t.push_back(static_cast<float>(times[i]));
    }
    return mats;
}

// One exposure time (the same photograph taken again, or EXIF that says so) leaves the response
// unconstrained: the calibration gave radiances of 1e32. Brackets are at least a third of a stop apart.
void checkTimesDiffer(const std::vector<LdrImage>& brackets, const std::vector<double>& times) {
    const auto [shortest, longest] = std::minmax_element(times.begin(), times.end());
    if (*longest < std::cbrt(2.0) * *shortest) {
        char span[96];
        std::snprintf(span, sizeof span, "%g s to %g s", *shortest, *longest);
        fail(nameOf(brackets[0], 0) + " and the other brackets",
             std::string("have exposure times from ") + span +
                 ": a merge needs two at least a third of a stop (1.26x) apart");
    }
}

cv::Mat toCvResponse(const ResponseCurve& r) {
    cv::Mat m(256, 1, CV_32FC3);
    for (int i = 0; i < 256; ++i)
        m.at<cv::Vec3f>(i, 0) = cv::Vec3f(r.exposure[i].b, r.exposure[i].g, r.exposure[i].r);
    return m;
}

}  // namespace

LdrImage readLdr(const fs::path& path) {
    if (!fs::exists(path)) fail(path.string(), "cannot open: no such file");
    cv::Mat m;
    try {
        m = cv::imread(path.string(), cv::IMREAD_COLOR);
    } catch (const cv::Exception& e) {
        fail(path.string(), std::string("cannot be read as an image: ") + e.what());
    }
    if (m.empty()) fail(path.string(), "cannot be read as an image (unknown format, truncated or empty)");
    if (m.depth() != CV_8U) fail(path.string(), "is not an 8-bit image");
    return fromMat(m, path);
}

std::optional<double> exifExposureTime(const fs::path& path) {
    ExifData* data = exif_data_new_from_file(path.string().c_str());
    if (!data) return std::nullopt;
    std::optional<double> out;
    if (ExifEntry* e = exif_data_get_entry(data, EXIF_TAG_EXPOSURE_TIME);
        e && e->format == EXIF_FORMAT_RATIONAL && e->components >= 1) {
        const ExifRational r = exif_get_rational(e->data, exif_data_get_byte_order(data));
        if (r.denominator != 0 && r.numerator != 0) out = static_cast<double>(r.numerator) / r.denominator;
    }
    exif_data_unref(data);
    return out;
}

ResponseCurve calibrateResponse(const std::vector<LdrImage>& brackets, const std::vector<double>& times,
                                int samples, float lambda) {
    std::vector<float> t;
    const std::vector<cv::Mat> mats = checked(brackets, times, t);
    checkTimesDiffer(brackets, times);
    if (samples < 2 || !(lambda > 0.0f))
        throw Error("response calibration needs at least 2 samples and a positive smoothness");
    cv::Mat response;
    cv::createCalibrateDebevec(samples, lambda, false)->process(mats, response, t);
    ResponseCurve r;
    for (int i = 0; i < 256; ++i) {
        const cv::Vec3f v = response.at<cv::Vec3f>(i, 0);
        r.exposure[static_cast<std::size_t>(i)] = glm::vec3(v[2], v[1], v[0]);
    }
    return r;
}

ImageRGB mergeBrackets(const std::vector<LdrImage>& brackets, const std::vector<double>& times,
                       const ResponseCurve& response) {
    std::vector<float> t;
    const std::vector<cv::Mat> mats = checked(brackets, times, t);
    cv::Mat hdr;
    cv::createMergeDebevec()->process(mats, hdr, t, toCvResponse(response));
    ImageRGB out(hdr.cols, hdr.rows);
    for (int y = 0; y < hdr.rows; ++y)
        for (int x = 0; x < hdr.cols; ++x) {
            const cv::Vec3f v = hdr.at<cv::Vec3f>(y, x);
            glm::vec3 c(v[2], v[1], v[0]);
            for (int k = 0; k < 3; ++k)
                if (!std::isfinite(c[k]) || c[k] < 0.0f) c[k] = 0.0f;
            out.at(x, y) = c;
        }
    return out;
}

void alignBrackets(std::vector<LdrImage>& brackets) {
    if (brackets.size() < 2) return;
    std::vector<float> t(brackets.size(), 1.0f);
    std::vector<double> times(brackets.size(), 1.0);
    const std::vector<cv::Mat> mats = checked(brackets, times, t);
    // OpenCV's process() aligns to the middle image; each image is shifted onto the first here.
    const cv::Ptr<cv::AlignMTB> mtb = cv::createAlignMTB();
    cv::Mat first;
    cv::cvtColor(mats[0], first, cv::COLOR_BGR2GRAY);
    for (std::size_t i = 1; i < brackets.size(); ++i) {
        cv::Mat grey, shifted;
        cv::cvtColor(mats[i], grey, cv::COLOR_BGR2GRAY);
        const cv::Point shift = mtb->calculateShift(first, grey);
        mtb->shiftMat(mats[i], shifted, shift);
        brackets[i] = fromMat(shifted, brackets[i].source);
    }
}

void saveResponse(const fs::path& path, const ResponseCurve& r) {
    nlohmann::json j;
    j["format"] = "arlight-response";
    j["codes"] = 256;
    nlohmann::json e = nlohmann::json::array();
    for (const glm::vec3& v : r.exposure) e.push_back({v.r, v.g, v.b});
    j["exposure"] = e;
    const std::string text = j.dump(1) + "\n";
    writeFileAtomically(path, std::span<const unsigned char>(
                                  reinterpret_cast<const unsigned char*>(text.data()), text.size()));
}

ResponseCurve loadResponse(const fs::path& path) {
    const nlohmann::json j = io::readJsonFile(path);
    if (!j.is_object() || j.value("format", "") != "arlight-response")
        fail(path.string(), "is not an arlight response curve (no \"format\": \"arlight-response\")");
    const auto it = j.find("exposure");
    if (it == j.end() || !it->is_array() || it->size() != 256)
        fail(path.string(), "needs 'exposure': 256 entries of [r, g, b]");
    ResponseCurve r;
    for (std::size_t i = 0; i < 256; ++i) {
        const nlohmann::json& v = (*it)[i];
        if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
            fail(path.string(), "exposure entry " + std::to_string(i) + " is not [r, g, b]");
        r.exposure[i] = glm::vec3(v[0].get<float>(), v[1].get<float>(), v[2].get<float>());
        for (int k = 0; k < 3; ++k)
            if (!(r.exposure[i][k] > 0.0f) || !std::isfinite(r.exposure[i][k]))
                fail(path.string(), "exposure entry " + std::to_string(i) + " is not positive and finite");
    }
    return r;
}

}  // namespace arlight::capture
