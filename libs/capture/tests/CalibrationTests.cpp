// OpenCV calibration files and plate undistortion.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "arlight/capture/Calibration.h"
#include "arlight/core/Error.h"

namespace fs = std::filesystem;
using namespace arlight;

TEST(Calibration, RoundTripAndErrors) {
    const fs::path dir = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "capture";
    fs::create_directories(dir);
    const capture::Calibration c{812.5, 790.25, 640.5, 359.75, 1280, 720, {-0.12, 0.05, 0.001, -0.002, 0.0}};
    for (const char* name : {"camera.yml", "camera.xml"}) {
        capture::writeCalibration(dir / name, c);
        const capture::Calibration r = capture::readCalibration(dir / name);
        EXPECT_DOUBLE_EQ(r.fx, c.fx);
        EXPECT_DOUBLE_EQ(r.cy, c.cy);
        EXPECT_EQ(r.width, 1280);
        EXPECT_EQ(r.distortion, c.distortion);
        EXPECT_TRUE(r.distorted());
    }
    auto message = [](const fs::path& p) {
        try {
            capture::readCalibration(p);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    std::ofstream(dir / "nomatrix.yml") << "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n";
    EXPECT_EQ(message(dir / "nomatrix.yml"), (dir / "nomatrix.yml").string() + ": has no camera_matrix");
    std::ofstream(dir / "garbage.yml") << "this: [is: not yaml\n";
    EXPECT_NE(message(dir / "garbage.yml").find("garbage.yml: "), std::string::npos);
    EXPECT_EQ(message(dir / "absent.yml"), (dir / "absent.yml").string() + ": cannot open: no such file");
    // Real files: an infinite focal length made the object vanish, a NaN coefficient blacked out the plate.
    const fs::path data = ARLIGHT_CAPTURE_TEST_DATA;
    EXPECT_EQ(message(data / "infinite-focal.yml"),
              (data / "infinite-focal.yml").string() +
                  ": camera_matrix needs positive, finite focal lengths and a finite principal point");
    EXPECT_EQ(message(data / "nan-distortion.yml"),
              (data / "nan-distortion.yml").string() + ": distortion coefficient 1 is not a finite number");
    // OpenCV's reader allocated the claimed 10^9 x 16 doubles (128 GB) before looking at the data (fuzz).
    EXPECT_EQ(message(data / "huge-matrix.yml"), (data / "huge-matrix.yml").string() +
                                                     ": distortion_coefficients must be an opencv-matrix of "
                                                     "at most 14 numbers (rows x cols of them in data)");
    // Binary bytes in a key threw std::length_error out of OpenCV's parser, and a second %YAML line hung it
    // (fuzz; these files are now read by yaml-cpp and tinyxml2).
    EXPECT_EQ(message(data / "binary-key.yml"),
              (data / "binary-key.yml").string() + ": is not a text file (byte 15): not YAML or XML");
    EXPECT_NE(
        message(data / "second-directive.yml").find("second-directive.yml: is not a valid calibration (YAML"),
        std::string::npos);
    EXPECT_EQ(message(data / "deep.yml"),
              (data / "deep.yml").string() + ": nests more than 32 brackets deep");
}

TEST(Calibration, UndistortionKeepsTheCentreAndChecksTheSize) {
    capture::Calibration c{200.0, 200.0, 99.5, 74.5, 200, 150, {}};
    ImageRGBA plate(200, 150, glm::vec4(0.2f));
    plate.at(100, 75) = glm::vec4(1.0f);
    EXPECT_EQ(capture::undistortPlate(plate, c).at(100, 75), glm::vec4(1.0f))
        << "no distortion: the plate as it is";
    c.distortion = {-0.3, 0.1, 0.0, 0.0, 0.0};
    const ImageRGBA u = capture::undistortPlate(plate, c);
    EXPECT_GT(u.at(100, 75).r, 0.9f) << "the principal point does not move";
    EXPECT_THROW(capture::undistortPlate(ImageRGBA(100, 100), c), Error);
}
