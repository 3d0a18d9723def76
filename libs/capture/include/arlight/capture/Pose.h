#pragma once
// The camera's pose found in the picture: a chessboard (cv::findChessboardCorners, refined with
// cornerSubPix) or an ArUco marker (cv::aruco::detectMarkers), then cv::solvePnP with the calibration.
//
// Frames. The board's own frame is OpenCV's: a chessboard's origin at its first inner corner, x along its
// columns, y along its rows, z = x cross y (into the table for a board seen from above); a marker's origin
// at its centre, x right, y up, z out of it (the lowest id found, when there are several). arlight's world
// puts the board on the ground: world = (board x, -board z, board y) for the chessboard, and
// (marker x, marker z, -marker y) for a marker, so that in both +Y is the board's up side.

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "arlight/capture/Calibration.h"
#include "arlight/core/Image.h"

namespace arlight::capture {

/// A camera pose.
struct Pose {
    glm::dmat3 rotation{1.0};        ///< board frame -> OpenCV camera frame (x right, y down, z forward)
    glm::dvec3 translation{0.0};     ///< of the board's origin in the camera frame, board units (metres)
    double reprojectionError = 0.0;  ///< RMS, pixels
    int points = 0;                  ///< 2D-3D correspondences used
    std::string target;              ///< "chessboard 9x6" or "aruco id 7"
    glm::mat3 boardToWorld{1.0f};    ///< the board frame in arlight's world axes (header comment)
    /// The camera's position in arlight's world axes (the board's origin at the world origin).
    glm::vec3 cameraPosition() const;
    /// A point the camera looks at (one metre ahead) and its up vector, in world axes.
    glm::vec3 lookAt() const;
    glm::vec3 up() const;
};

/// Pose from a chessboard of cols x rows *inner* corners and square side `square` (metres); throws Error
/// when the board is not found ("no 9x6 chessboard found").
Pose chessboardPose(const ImageRGB& photo, const Calibration& calibration, int cols, int rows, double square);

/// Pose from the ArUco marker of the dictionary `dictionary` (OpenCV's name, e.g. "DICT_4X4_50") with the
/// lowest id in the picture, of side `markerLength` (metres); throws Error when none is found or the name
/// is unknown.
Pose arucoPose(const ImageRGB& photo, const Calibration& calibration, const std::string& dictionary,
               double markerLength);

/// Pose from a ChArUco board (cv::aruco::CharucoBoard: squaresX x squaresY squares of side `square`, markers
/// of side `markerLength` of `dictionary` in the white ones): the markers found, the chessboard corners
/// between them interpolated (cv::aruco::interpolateCornersCharuco), at least 4, then solvePnP. The
/// board's frame is OpenCV 4.6's: the origin at its top-left corner, x along the rows, y down, z into it;
/// the world takes it as a chessboard's. Throws Error when too few corners are found. A board partly
/// hidden or outside the picture still gives a pose, which is why it is the robust choice for video.
Pose charucoPose(const ImageRGB& photo, const Calibration& calibration, int squaresX, int squaresY,
                 double square, double markerLength, const std::string& dictionary);

/// The most inner corners a chessboard may have a side: beyond it no photo shows squares the detector can
/// find (a 4K frame would give them under 15 pixels), and OpenCV's search grows with the count.
constexpr int MAX_CHESSBOARD_CORNERS = 256;

/// What to look for in a picture: a chessboard, an ArUco marker or a ChArUco board, and its size.
struct BoardTarget {
    enum class Kind { Chessboard, Aruco, Charuco } kind = Kind::Chessboard;
    int cols = 0, rows = 0;     ///< chessboard inner corners; ChArUco squares
    double square = 0.0;        ///< chessboard / ChArUco square side, metres
    std::string dictionary;     ///< ArUco dictionary (DICT_4X4_50, ...)
    double markerLength = 0.0;  ///< marker side, metres
};

/// A target from its user-facing spelling: `chessboard` "COLSxROWS" with `square`; `aruco` a dictionary
/// with `markerLength`; or `charuco` "COLSxROWS" (squares) with `square`, `markerLength` and `aruco` as its
/// dictionary (default DICT_4X4_50). Throws Error naming the option (`--chessboard`, `--charuco`,
/// `--square`, `--marker-length`, or "give ..." when no target or two are given).
BoardTarget parseBoardTarget(const std::string& chessboard, double square, const std::string& aruco,
                             double markerLength, const std::string& charuco = {});

/// The target's size on the ground, metres, along its x and y: a chessboard's (cols + 1) x (rows + 1)
/// squares, a ChArUco board's cols x rows, a marker's side.
glm::dvec2 boardExtent(const BoardTarget& t);
/// The target's centre in arlight's world, where its pose puts the board's origin at the world origin (the
/// frames above): the middle of a chessboard's inner corners or of a ChArUco board's squares, a marker's
/// own centre (the origin).
glm::dvec3 boardCentre(const BoardTarget& t);

/// The pose from the target (chessboardPose or arucoPose).
Pose findPose(const ImageRGB& photo, const Calibration& calibration, const BoardTarget& target);

}  // namespace arlight::capture
