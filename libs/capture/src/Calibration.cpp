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
