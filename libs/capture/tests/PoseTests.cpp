// Poses recovered from synthesised pictures of a chessboard and an ArUco marker at known poses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <opencv2/aruco.hpp>
#include <opencv2/aruco/charuco.hpp>

#include "arlight/capture/Plate.h"
#include "arlight/capture/Pose.h"
#include "arlight/capture/Video.h"
#include "arlight/core/Color.h"
#include "arlight/core/Error.h"
#include "arlight/core/Math.h"
#include "arlight/testing/ErrorOf.h"

namespace fs = std::filesystem;
using namespace arlight;
using arlight::test::errorOf;

namespace {

const capture::Calibration kCamera{900.0, 900.0, 639.5, 359.5, 1280, 720, {}};

// Board -> camera rotation of a camera at c (board frame) looking at `target` with `up` (board frame)
// pointing up in the picture (OpenCV camera: x right, y down, z forward).
glm::dmat3 lookRotation(const glm::dvec3& c, const glm::dvec3& target, const glm::dvec3& up) {
    const glm::dvec3 z = glm::normalize(target - c);
    const glm::dvec3 y = glm::normalize(-(up - glm::dot(up, z) * z));
    const glm::dvec3 x = glm::cross(y, z);
    return glm::transpose(glm::dmat3(x, y, z));  // rows x, y, z
}

// A picture of the plane z = 0 of the board frame, colour(x, y) on it, grey elsewhere; 4 x 4 samples a pixel.
template <class F>
ImageRGB photograph(const glm::dmat3& R, const glm::dvec3& t, F&& colour) {
    ImageRGB img(kCamera.width, kCamera.height);
    const glm::dmat3 Rt = glm::transpose(R);
    const glm::dvec3 rt = Rt * t;
    for (int v = 0; v < kCamera.height; ++v)
        for (int u = 0; u < kCamera.width; ++u) {
            glm::vec3 sum(0.0f);
            for (int j = 0; j < 4; ++j)
                for (int i = 0; i < 4; ++i) {
                    // OpenCV pixel coordinates: the pixel's centre at (u, v).
                    const glm::dvec3 d((u - 0.5 + (i + 0.5) / 4.0 - kCamera.cx) / kCamera.fx,
                                       (v - 0.5 + (j + 0.5) / 4.0 - kCamera.cy) / kCamera.fy, 1.0);
                    const glm::dvec3 rd = Rt * d;
                    const double s = rt.z / rd.z;
                    const glm::dvec3 p = s * rd - rt;
                    sum += s > 0.0 ? colour(p.x, p.y) : glm::vec3(0.5f);
                }
            img.at(u, v) = sum / 16.0f;
        }
    return img;
}

double angleBetween(const glm::dmat3& a, const glm::dmat3& b) {
    const glm::dmat3 r = a * glm::transpose(b);
    return std::acos(std::clamp((r[0][0] + r[1][1] + r[2][2] - 1.0) / 2.0, -1.0, 1.0));
}

}  // namespace

TEST(Pose, ChessboardAtAKnownPose) {
    const int cols = 9, rows = 6;
    const double square = 0.04;
    // Camera 60 cm from the board's middle, 50 degrees above it, turned; board z points into the table.
    const glm::dvec3 centre(4 * square, 2.5 * square, 0.0);
    const glm::dvec3 c = centre + 0.6 * glm::dvec3(std::cos(0.4) * std::cos(0.87),
                                                   std::sin(0.4) * std::cos(0.87), -std::sin(0.87));
    const glm::dmat3 R = lookRotation(c, centre, glm::dvec3(0, 0, -1));
    const glm::dvec3 t = -(R * c);
    const ImageRGB photo = photograph(R, t, [&](double x, double y) {
        if (x < -square || y < -square || x > cols * square || y > rows * square) return glm::vec3(0.9f);
        const int k = static_cast<int>(std::floor(x / square)) + static_cast<int>(std::floor(y / square));
        return (k & 1) ? glm::vec3(0.9f) : glm::vec3(0.02f);
    });
    const capture::Pose p = capture::chessboardPose(photo, kCamera, cols, rows, square);
    const double angle = angleBetween(p.rotation, R) * 180.0 / PI,
                 dt = glm::length(p.translation - t) / glm::length(t);
    std::printf(
        "chessboard: rotation off by %.4f deg, translation by %.3f%%, reprojection %.3f px over %d corners\n",
        angle, 100.0 * dt, p.reprojectionError, p.points);
    EXPECT_LT(angle, 0.5);
    EXPECT_LT(dt, 0.01);
    EXPECT_EQ(p.points, cols * rows);
    // In arlight's world the camera is above the ground (+Y).
    const glm::vec3 world = p.cameraPosition();
    EXPECT_GT(world.y, 0.3f);
    EXPECT_NEAR(world.y, static_cast<float>(-c.z), 0.01f);
    EXPECT_THROW(capture::chessboardPose(photo, kCamera, 7, 7, square), Error);
}

TEST(Pose, ArucoMarkerAtAKnownPose) {
    const double side = 0.1;
    cv::Mat marker;
    cv::aruco::drawMarker(cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), 7, 120, marker, 1);
    // Camera 50 cm from the marker, 55 degrees above it; the marker's z is up from the table.
    const glm::dvec3 c =
        0.5 * glm::dvec3(std::cos(0.96) * std::sin(0.5), -std::cos(0.96) * std::cos(0.5), std::sin(0.96));
    const glm::dmat3 R = lookRotation(c, glm::dvec3(0.0), glm::dvec3(0, 0, 1));
    const glm::dvec3 t = -(R * c);
    const ImageRGB photo = photograph(R, t, [&](double x, double y) {
        const double h = side / 2.0;
        if (std::abs(x) > 1.5 * h || std::abs(y) > 1.5 * h) return glm::vec3(0.5f);
        if (std::abs(x) > h || std::abs(y) > h) return glm::vec3(0.95f);  // the white margin
        const int px = std::clamp(static_cast<int>((x + h) / side * 120.0), 0, 119),
                  py = std::clamp(static_cast<int>((h - y) / side * 120.0), 0, 119);
        return marker.at<unsigned char>(py, px) > 127 ? glm::vec3(0.95f) : glm::vec3(0.02f);
    });
    const capture::Pose p = capture::arucoPose(photo, kCamera, "DICT_4X4_50", side);
    const double angle = angleBetween(p.rotation, R) * 180.0 / PI,
                 dt = glm::length(p.translation - t) / glm::length(t);
    std::printf("aruco: %s, rotation off by %.4f deg, translation by %.3f%%, reprojection %.3f px\n",
                p.target.c_str(), angle, 100.0 * dt, p.reprojectionError);
    EXPECT_EQ(p.target, "aruco id 7");
    EXPECT_LT(angle, 0.5);
    EXPECT_LT(dt, 0.01);
    EXPECT_NEAR(p.cameraPosition().y, static_cast<float>(c.z), 0.01f);
    EXPECT_THROW(capture::arucoPose(photo, kCamera, "DICT_9X9", side), Error);
    EXPECT_THROW(capture::arucoPose(ImageRGB(1280, 720, glm::vec3(0.5f)), kCamera, "DICT_4X4_50", side),
                 Error);
    EXPECT_THROW(capture::arucoPose(ImageRGB(640, 480), kCamera, "DICT_4X4_50", side), Error);
}

// A video plate with a board target: the pose is found in every frame as the camera moves, and a frame
// without the board has none (the renderer keeps the last one).
TEST(Pose, AVideoPlateTracksTheBoardFrameByFrame) {
    const int cols = 9, rows = 6;
    const double square = 0.04;
    const glm::dvec3 centre(4 * square, 2.5 * square, 0.0);
    const auto chessboard = [&](double x, double y) {
        if (x < -square || y < -square || x > cols * square || y > rows * square) return glm::vec3(0.9f);
        const int k = static_cast<int>(std::floor(x / square)) + static_cast<int>(std::floor(y / square));
        return (k & 1) ? glm::vec3(0.9f) : glm::vec3(0.02f);
    };
    const fs::path dir = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "capture" / "pose";
    fs::create_directories(dir);
    const fs::path video = dir / "tracking.avi";
    std::vector<glm::dmat3> rotations;
    std::vector<glm::dvec3> translations;
    {
        capture::VideoWriter writer(video, kCamera.width, kCamera.height, 30.0);
        for (int k = 0; k < 4; ++k) {
            const double yaw = 0.3 + 0.15 * k;
            const glm::dvec3 c = centre + 0.6 * glm::dvec3(std::cos(yaw) * std::cos(0.9),
                                                           std::sin(yaw) * std::cos(0.9), -std::sin(0.9));
            const glm::dmat3 R = lookRotation(c, centre, glm::dvec3(0, 0, -1));
            rotations.push_back(R);
            translations.push_back(-(R * c));
            // Frame 2: the board is covered.
            const ImageRGB photo = k == 2 ? ImageRGB(kCamera.width, kCamera.height, glm::vec3(0.5f))
                                          : photograph(R, translations.back(), chessboard);
            std::vector<unsigned char> rgba;
            for (const glm::vec3& p : photo.pixels())
                rgba.insert(rgba.end(), {linearToSrgb8(p.r), linearToSrgb8(p.g), linearToSrgb8(p.b), 255});
            writer.write(rgba);
        }
        writer.close();
    }
    const fs::path cal = dir / "camera.yml";
    capture::writeCalibration(cal, kCamera);
    capture::PlateSource plates(video, cal, capture::parseBoardTarget("9x6", square, "", 0.0));
    capture::PlateFrame frame;
    for (int k = 0; k < 4; ++k) {
        SCOPED_TRACE(k);
        ASSERT_TRUE(plates.next(frame));
        if (k == 2) {
            EXPECT_FALSE(frame.pose.has_value());
            continue;
        }
        ASSERT_TRUE(frame.pose.has_value());
        EXPECT_LT(angleBetween(frame.pose->rotation, rotations[k]) * 180.0 / PI, 0.5);
        EXPECT_LT(glm::length(frame.pose->translation - translations[k]) / glm::length(translations[k]),
                  0.01);
    }
    EXPECT_FALSE(plates.next(frame));
}

// A ChArUco board (OpenCV's own drawing of it, photographed at a known pose): recovered within the same
// bounds, and still found with a third of the board hidden.
TEST(Pose, CharucoBoardAtAKnownPose) {
    const int squaresX = 7, squaresY = 5;
    const double square = 0.04, marker = 0.03;
    const cv::Ptr<cv::aruco::CharucoBoard> board = cv::aruco::CharucoBoard::create(
        squaresX, squaresY, static_cast<float>(square), static_cast<float>(marker),
        cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50));
    const int texel = 120;  // pixels of the drawing per square
    cv::Mat drawing;
    board->draw(cv::Size(squaresX * texel, squaresY * texel), drawing, 0, 1);
    const auto texture = [&](double x, double y, bool hideLeft) {
        // The board's frame: origin at the drawing's top-left, x right, y down, in metres.
        const double u = x / square * texel, v = y / square * texel;
        if (u < 0 || v < 0 || u >= drawing.cols || v >= drawing.rows) return glm::vec3(0.9f);
        if (hideLeft && x < 0.35 * squaresX * square) return glm::vec3(0.4f);
        return glm::vec3(drawing.at<unsigned char>(static_cast<int>(v), static_cast<int>(u)) > 127 ? 0.9f
                                                                                                   : 0.02f);
    };
    const glm::dvec3 centre(0.5 * squaresX * square, 0.5 * squaresY * square, 0.0);
    const glm::dvec3 c = centre + 0.55 * glm::dvec3(std::cos(0.5) * std::cos(0.95),
                                                    std::sin(0.5) * std::cos(0.95), -std::sin(0.95));
    const glm::dmat3 R = lookRotation(c, centre, glm::dvec3(0, 0, -1));
    const glm::dvec3 t = -(R * c);
    for (const bool hide : {false, true}) {
        SCOPED_TRACE(hide ? "a third hidden" : "whole");
        const ImageRGB photo = photograph(R, t, [&](double x, double y) { return texture(x, y, hide); });
        const capture::Pose p =
            capture::charucoPose(photo, kCamera, squaresX, squaresY, square, marker, "DICT_4X4_50");
        const double angle = angleBetween(p.rotation, R) * 180.0 / PI,
                     dt = glm::length(p.translation - t) / glm::length(t);
        std::printf(
            "charuco%s: rotation off by %.4f deg, translation by %.3f%%, reprojection %.3f px over %d "
            "corners\n",
            hide ? " (a third hidden)" : "", angle, 100.0 * dt, p.reprojectionError, p.points);
        EXPECT_LT(angle, 0.5);
        EXPECT_LT(dt, 0.01);
        EXPECT_GE(p.points, hide ? 8 : (squaresX - 1) * (squaresY - 1));
        EXPECT_NEAR(p.cameraPosition().y, static_cast<float>(-c.z), 0.01f) << "the camera above the board";
    }
    const ImageRGB blank(kCamera.width, kCamera.height, glm::vec3(0.5f));
    EXPECT_THROW(capture::charucoPose(blank, kCamera, squaresX, squaresY, square, marker, "DICT_4X4_50"),
                 Error);
    EXPECT_EQ(capture::parseBoardTarget("", 0.04, "", 0.03, "7x5").kind, capture::BoardTarget::Kind::Charuco);
    EXPECT_THROW(capture::parseBoardTarget("", 0.04, "", 0.05, "7x5"), Error)
        << "markers larger than the squares";
    // Boards beyond what a dictionary or a photo can hold (100000 x 100000 took 15.6 GB).
    EXPECT_EQ(
        errorOf([] { capture::parseBoardTarget("", 0.04, "", 0.03, "100000x100000"); }),
        "--charuco 100000x100000: a board of 100000x100000 squares needs more markers than DICT_4X4_50 has "
        "(50)");
    EXPECT_EQ(errorOf([] { capture::parseBoardTarget("", 0.04, "", 0.03, "11x10"); }),
              "--charuco 11x10: a board of 11x10 squares needs more markers than DICT_4X4_50 has (50)");
    EXPECT_NO_THROW(capture::parseBoardTarget("", 0.04, "DICT_4X4_250", 0.03, "11x10"));
    EXPECT_THROW(capture::charucoPose(blank, kCamera, 100000, 100000, square, marker, "DICT_4X4_50"), Error);
    EXPECT_EQ(errorOf([] { capture::parseBoardTarget("100000x100000", 0.02, "", 0.0); }),
              "--chessboard 100000x100000: at most 256 inner corners a side (docs/limits.md)");
}
