#include "arlight/capture/Pose.h"

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "../Commands.h"
#include "arlight/core/Error.h"
#include "arlight/io/ImageIO.h"

namespace arlight::tool {

namespace {
struct PoseOptions {
    std::string image, intrinsics, chessboard, aruco, charuco;
    double square = 0.0, markerLength = 0.0;
    bool json = false;
};
}  // namespace

Action addPoseCommand(CLI::App& app) {
    auto o = std::make_shared<PoseOptions>();
    CLI::App* cmd = app.add_subcommand(
        "pose",
        "Find the camera's pose in a picture from a chessboard, an ArUco marker or a ChArUco board (OpenCV\n"
        "solvePnP) and "
        "print it: rotation and translation (OpenCV's camera frame), the reprojection error, and the\n"
        "camera in arlight's world (the board on the ground, +Y up) for a scene's \"camera\" key");
    cmd->add_option("image", o->image, "The picture (PNG, JPEG, EXR, HDR)")->required();
    cmd->add_option("--intrinsics", o->intrinsics, "OpenCV calibration of the camera (YAML or XML)")
        ->required();
    auto* board = cmd->add_option("--chessboard", o->chessboard, "Inner corners COLSxROWS of a chessboard");
    cmd->add_option("--square", o->square, "Chessboard square side, metres")->check(CLI::PositiveNumber);
    cmd->add_option(
        "--aruco", o->aruco,
        "ArUco dictionary of the marker, or of the ChArUco board's markers (DICT_4X4_50, DICT_5X5_100, ...)");
    cmd->add_option("--marker-length", o->markerLength, "Marker side, metres")->check(CLI::PositiveNumber);
    cmd->add_option(
           "--charuco", o->charuco,
           "A ChArUco board of COLSxROWS squares (with --square, --marker-length; --aruco: its dictionary,\n"
           "default DICT_4X4_50)")
        ->excludes(board);
    cmd->add_flag("--json", o->json, "Print JSON (the default output is JSON too)");
    return [o]() {
        const capture::BoardTarget target =
            capture::parseBoardTarget(o->chessboard, o->square, o->aruco, o->markerLength, o->charuco);
        const capture::Calibration cal = capture::readCalibration(o->intrinsics);
        const ImageRGB photo = toRgb(io::readImage(o->image));
        capture::Pose p;
        try {
            p = capture::findPose(photo, cal, target);
        } catch (const Error& e) {
            fail(o->image, e.what());
        }
        nlohmann::ordered_json j;
        j["image"] = o->image;
        j["target"] = p.target;
        nlohmann::json rot = nlohmann::json::array();
        for (int r = 0; r < 3; ++r) rot.push_back({p.rotation[0][r], p.rotation[1][r], p.rotation[2][r]});
        j["rotation"] = rot;
        j["translation"] = {p.translation.x, p.translation.y, p.translation.z};
        j["reprojection_error_px"] = p.reprojectionError;
        j["points"] = p.points;
        const glm::vec3 pos = p.cameraPosition(), at = p.lookAt(), up = p.up();
        j["camera"] = {
            {"position", {pos.x, pos.y, pos.z}}, {"target", {at.x, at.y, at.z}}, {"up", {up.x, up.y, up.z}}};
        std::printf("%s\n", j.dump(2).c_str());
        return 0;
    };
}

}  // namespace arlight::tool
