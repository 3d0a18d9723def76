#include "arlight/capture/Calibration.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/persistence.hpp>
#include <string>

#include "arlight/core/AtomicFile.h"
#include "arlight/core/Error.h"

namespace arlight::capture {
namespace fs = std::filesystem;

bool Calibration::distorted() const {
    return std::any_of(distortion.begin(), distortion.end(), [](double d) { return d != 0.0; });
}

Calibration readCalibration(const fs::path& path) {
    if (!fs::exists(path)) fail(path.string(), "cannot open: no such file");
    cv::FileStorage fsIn;
    try {
        if (!fsIn.open(path.string(), cv::FileStorage::READ))
            fail(path.string(), "cannot be read as an OpenCV calibration (YAML or XML)");
    } catch (const cv::Exception&) {
        fail(path.string(), "is not valid OpenCV YAML or XML");
    }
    Calibration c;
    cv::Mat k, d;
    try {
        fsIn["camera_matrix"] >> k;
        fsIn["distortion_coefficients"] >> d;
        fsIn["image_width"] >> c.width;
        fsIn["image_height"] >> c.height;
    } catch (const cv::Exception&) {
        fail(path.string(), "has a camera_matrix, distortion_coefficients or image size of the wrong type");
    }
    if (k.empty()) fail(path.string(), "has no camera_matrix");
    if (k.rows != 3 || k.cols != 3) fail(path.string(), "camera_matrix must be 3 x 3");
    k.convertTo(k, CV_64F);
    c.fx = k.at<double>(0, 0), c.fy = k.at<double>(1, 1), c.cx = k.at<double>(0, 2),
    c.cy = k.at<double>(1, 2);
    if (!(c.fx > 0.0) || !(c.fy > 0.0) || !std::isfinite(c.cx) || !std::isfinite(c.cy))
        fail(path.string(),
             "camera_matrix needs positive, finite focal lengths and a finite principal point");
    if (c.width < 1 || c.height < 1) fail(path.string(), "needs image_width and image_height");
    if (!d.empty()) {
        d.convertTo(d, CV_64F);
        const std::size_t n = d.total();
        if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
            fail(path.string(), "distortion_coefficients must hold 4, 5, 8, 12 or 14 numbers");
        c.distortion.assign(d.ptr<double>(), d.ptr<double>() + n);
    }
    return c;
}

void writeCalibration(const fs::path& path, const Calibration& c) {
    writeFileAtomically(path, [&](const fs::path& tmp) {
        // OpenCV picks the format from the name: keep the target's extension on the temporary file.
        const fs::path named = tmp.string() + path.extension().string();
        {
            cv::FileStorage out(named.string(), cv::FileStorage::WRITE);
            const cv::Mat k = (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
            out << "image_width" << c.width << "image_height" << c.height << "camera_matrix" << k;
            out << "distortion_coefficients"
                << cv::Mat(c.distortion.empty() ? std::vector<double>(5, 0.0) : c.distortion).reshape(1, 1);
        }
        fs::rename(named, tmp);
    });
}

ImageRGBA undistortPlate(const ImageRGBA& plate, const Calibration& c) {
    if (plate.width() != c.width || plate.height() != c.height)
        throw Error("the plate is " + std::to_string(plate.width()) + "x" + std::to_string(plate.height()) +
                    " but the calibration is for " + std::to_string(c.width) + "x" +
                    std::to_string(c.height));
    if (!c.distorted()) return plate;
    const cv::Mat k = (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
    cv::Mat in(plate.height(), plate.width(), CV_32FC4, const_cast<glm::vec4*>(plate.data())), out;
    cv::undistort(in, out, k, cv::Mat(c.distortion));
    ImageRGBA result(plate.width(), plate.height());
    std::copy(out.ptr<glm::vec4>(), out.ptr<glm::vec4>() + result.size(), result.data());
    return result;
}

}  // namespace arlight::capture
