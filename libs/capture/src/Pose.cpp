#include "arlight/capture/Pose.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <map>
#include <opencv2/aruco.hpp>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "arlight/core/Color.h"
#include "arlight/core/Error.h"

namespace arlight::capture {

namespace {

cv::Mat greyOf(const ImageRGB& photo) {
    cv::Mat grey(photo.height(), photo.width(), CV_8U);
    for (int y = 0; y < photo.height(); ++y)
        for (int x = 0; x < photo.width(); ++x)
            grey.at<unsigned char>(y, x) = static_cast<unsigned char>(
                std::lround(255.0f * linearToSrgb(std::clamp(luminance(photo.at(x, y)), 0.0f, 1.0f))));
    return grey;
}

cv::Mat cameraMatrix(const Calibration& c) {
    return (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
}

cv::Mat distortionOf(const Calibration& c) {
    return c.distortion.empty() ? cv::Mat::zeros(1, 5, CV_64F) : cv::Mat(c.distortion).reshape(1, 1).clone();
}

void checkSize(const ImageRGB& photo, const Calibration& c) {
    if (photo.width() != c.width || photo.height() != c.height)
        throw Error("the picture is " + std::to_string(photo.width()) + "x" + std::to_string(photo.height()) +
                    " but the calibration is for " + std::to_string(c.width) + "x" +
                    std::to_string(c.height));
}

// solvePnP, then the RMS reprojection error.
Pose solve(const std::vector<cv::Point3f>& object, const std::vector<cv::Point2f>& image,
           const Calibration& c, int flags) {
    const cv::Mat k = cameraMatrix(c), d = distortionOf(c);
    cv::Mat rvec, tvec;
    if (!cv::solvePnP(object, image, k, d, rvec, tvec, false, flags)) throw Error("solvePnP found no pose");
    cv::solvePnPRefineLM(object, image, k, d, rvec, tvec);
    std::vector<cv::Point2f> projected;
    cv::projectPoints(object, rvec, tvec, k, d, projected);
    double sum = 0.0;
    for (std::size_t i = 0; i < image.size(); ++i) {
        const cv::Point2f e = projected[i] - image[i];
        sum += e.x * e.x + e.y * e.y;
    }
    cv::Mat r;
    cv::Rodrigues(rvec, r);
    Pose p;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) p.rotation[j][i] = r.at<double>(i, j);  // glm is column-major
    p.translation = glm::dvec3(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
    p.reprojectionError = std::sqrt(sum / static_cast<double>(image.size()));
    p.points = static_cast<int>(image.size());
    return p;
}

}  // namespace

glm::vec3 Pose::cameraPosition() const {
    // Camera centre in the board frame: -R^T t.
    const glm::dvec3 c = -glm::transpose(rotation) * translation;
    return boardToWorld * glm::vec3(c);
}

glm::vec3 Pose::lookAt() const {
    const glm::dvec3 forward =
        glm::transpose(rotation) * glm::dvec3(0, 0, 1);  // camera +z in the board frame
    return cameraPosition() + boardToWorld * glm::vec3(forward);
}

glm::vec3 Pose::up() const {
    const glm::dvec3 up = glm::transpose(rotation) * glm::dvec3(0, -1, 0);  // OpenCV's y is down
    return glm::normalize(boardToWorld * glm::vec3(up));
}

Pose chessboardPose(const ImageRGB& photo, const Calibration& c, int cols, int rows, double square) {
    checkSize(photo, c);
    if (cols < 2 || rows < 2 || !(square > 0.0))
        throw Error("a chessboard needs at least 2 x 2 inner corners and a positive square size");
    const cv::Mat grey = greyOf(photo);
    std::vector<cv::Point2f> corners;
    const std::string name = std::to_string(cols) + "x" + std::to_string(rows);
    if (!cv::findChessboardCorners(grey, cv::Size(cols, rows), corners,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
        throw Error("no " + name + " chessboard found (inner corners, columns x rows)");
    cv::cornerSubPix(grey, corners, cv::Size(7, 7), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
    std::vector<cv::Point3f> object;
    for (int j = 0; j < rows; ++j)
        for (int i = 0; i < cols; ++i)
            object.emplace_back(static_cast<float>(i * square), static_cast<float>(j * square), 0.0f);
    Pose p = solve(object, corners, c, cv::SOLVEPNP_ITERATIVE);
    p.target = "chessboard " + name;
    p.boardToWorld = glm::mat3(glm::vec3(1, 0, 0), glm::vec3(0, 0, 1),
                               glm::vec3(0, -1, 0));  // columns: images of board x, y, z
    return p;
}

namespace {
cv::Ptr<cv::aruco::Dictionary> dictionaryNamed(const std::string& dictionary) {
    static const std::map<std::string, int> names{{"DICT_4X4_50", cv::aruco::DICT_4X4_50},
                                                  {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
                                                  {"DICT_4X4_250", cv::aruco::DICT_4X4_250},
                                                  {"DICT_5X5_50", cv::aruco::DICT_5X5_50},
                                                  {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
                                                  {"DICT_6X6_50", cv::aruco::DICT_6X6_50},
                                                  {"DICT_6X6_250", cv::aruco::DICT_6X6_250},
                                                  {"DICT_7X7_50", cv::aruco::DICT_7X7_50},
                                                  {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL}};
    const auto it = names.find(dictionary);
    if (it == names.end())
        throw Error("unknown ArUco dictionary '" + dictionary +
                    "' (for example DICT_4X4_50, DICT_5X5_100, DICT_6X6_250)");
    return cv::aruco::getPredefinedDictionary(it->second);
}

// The markers of `dict` in the picture, corners refined to sub-pixel.
// Half a ChArUco board's squares hold a marker, each a different one of the dictionary's: a board that needs
// more is refused before OpenCV builds it (its size is otherwise unbounded).
void checkCharucoMarkers(int cols, int rows, const cv::aruco::Dictionary& dict, const std::string& dictionary,
                         const std::string& what) {
    const int markers = dict.bytesList.rows;
    if (cols > markers || rows > markers || cols * rows / 2 > markers)
        throw Error(what + ": a board of " + std::to_string(cols) + "x" + std::to_string(rows) +
                    " squares needs more markers than " + dictionary + " has (" + std::to_string(markers) +
                    ")");
}

void detect(const cv::Mat& grey, const cv::Ptr<cv::aruco::Dictionary>& dict,
            std::vector<std::vector<cv::Point2f>>& corners, std::vector<int>& ids) {
    const cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
    params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
    cv::aruco::detectMarkers(grey, dict, corners, ids, params);
}
}  // namespace

Pose arucoPose(const ImageRGB& photo, const Calibration& c, const std::string& dictionary,
               double markerLength) {
    checkSize(photo, c);
    if (!(markerLength > 0.0)) throw Error("an ArUco marker needs a positive side length");
    const cv::Ptr<cv::aruco::Dictionary> dict = dictionaryNamed(dictionary);
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    detect(greyOf(photo), dict, corners, ids);
    if (ids.empty()) throw Error("no ArUco marker of " + dictionary + " found");
    const std::size_t k = static_cast<std::size_t>(std::min_element(ids.begin(), ids.end()) - ids.begin());
    // The marker's corners (top-left first, clockwise) around its centre, z out of the marker.
    const float h = static_cast<float>(markerLength / 2.0);
    const std::vector<cv::Point3f> object{{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
    Pose p = solve(object, corners[k], c, cv::SOLVEPNP_IPPE_SQUARE);
    p.target = "aruco id " + std::to_string(ids[k]);
    p.boardToWorld = glm::mat3(glm::vec3(1, 0, 0), glm::vec3(0, 0, -1), glm::vec3(0, 1, 0));
    return p;
}

Pose charucoPose(const ImageRGB& photo, const Calibration& c, int squaresX, int squaresY, double square,
                 double markerLength, const std::string& dictionary) {
    checkSize(photo, c);
    if (squaresX < 3 || squaresY < 3 || !(square > 0.0) || !(markerLength > 0.0) || !(markerLength < square))
        throw Error(
            "a ChArUco board needs at least 3 x 3 squares and a marker side smaller than the square's");
    const cv::Ptr<cv::aruco::Dictionary> dict = dictionaryNamed(dictionary);
    checkCharucoMarkers(squaresX, squaresY, *dict, dictionary, "ChArUco board");
    const cv::Ptr<cv::aruco::CharucoBoard> board = cv::aruco::CharucoBoard::create(
        squaresX, squaresY, static_cast<float>(square), static_cast<float>(markerLength), dict);
    const cv::Mat grey = greyOf(photo);
    std::vector<std::vector<cv::Point2f>> markers;
    std::vector<int> markerIds;
    detect(grey, dict, markers, markerIds);
    const std::string name = std::to_string(squaresX) + "x" + std::to_string(squaresY);
    if (markerIds.empty())
        throw Error("no " + name + " ChArUco board of " + dictionary + " found (no marker)");
    // The chessboard corners between the markers found, refined against the picture.
    std::vector<cv::Point2f> corners;
    std::vector<int> ids;
    cv::aruco::interpolateCornersCharuco(markers, markerIds, grey, board, corners, ids, cameraMatrix(c),
                                         distortionOf(c));
    if (ids.size() < 4)
        throw Error("no " + name + " ChArUco board of " + dictionary + " found (" +
                    std::to_string(ids.size()) + " corners, 4 needed)");
    std::vector<cv::Point3f> object;
    for (int id : ids) object.push_back(board->chessboardCorners[static_cast<std::size_t>(id)]);
    Pose p = solve(object, corners, c, cv::SOLVEPNP_ITERATIVE);
    p.target = "charuco " + name;
    // OpenCV 4.6's board frame: the origin at the board's top-left corner, x along a row, y down the
    // columns, z into the board, as a chessboard's.
    p.boardToWorld = glm::mat3(glm::vec3(1, 0, 0), glm::vec3(0, 0, 1), glm::vec3(0, -1, 0));
    return p;
}

glm::dvec2 boardExtent(const BoardTarget& t) {
    switch (t.kind) {
        case BoardTarget::Kind::Chessboard:
            return {(t.cols + 1) * t.square, (t.rows + 1) * t.square};
        case BoardTarget::Kind::Charuco:
            return {t.cols * t.square, t.rows * t.square};
        default:
            return {t.markerLength, t.markerLength};
    }
}

glm::dvec3 boardCentre(const BoardTarget& t) {
    // A board point (x, y, 0) is at world (x, 0, y) for a chessboard and a ChArUco board (boardToWorld).
    switch (t.kind) {
        case BoardTarget::Kind::Chessboard:
            return {0.5 * (t.cols - 1) * t.square, 0.0, 0.5 * (t.rows - 1) * t.square};
        case BoardTarget::Kind::Charuco:
            return {0.5 * t.cols * t.square, 0.0, 0.5 * t.rows * t.square};
        default:
            return glm::dvec3(0.0);
    }
}

BoardTarget parseBoardTarget(const std::string& chessboard, double square, const std::string& aruco,
                             double markerLength, const std::string& charuco) {
    BoardTarget t;
    if (!charuco.empty()) {
        if (!chessboard.empty()) throw Error("give --charuco or --chessboard, not both");
        char x = 0, extra = 0;
        if (std::sscanf(charuco.c_str(), "%d%c%d%c", &t.cols, &x, &t.rows, &extra) != 3 ||
            (x != 'x' && x != 'X') || t.cols < 3 || t.rows < 3)
            throw Error("--charuco: expected COLSxROWS (squares, at least 3x3), got '" + charuco + "'");
        if (!(square > 0.0) || !std::isfinite(square))
            throw Error("--square: the ChArUco board's square side (metres) is needed");
        if (!(markerLength > 0.0) || !(markerLength < square))
            throw Error(
                "--marker-length: the ChArUco markers' side (metres, smaller than the square's) is needed");
        t.kind = BoardTarget::Kind::Charuco;
        t.square = square, t.markerLength = markerLength;
        t.dictionary = aruco.empty() ? std::string("DICT_4X4_50") : aruco;
        checkCharucoMarkers(t.cols, t.rows, *dictionaryNamed(t.dictionary), t.dictionary,
                            "--charuco " + charuco);
        return t;
    }
    if (chessboard.empty() == aruco.empty())
        throw Error(
            "give --chessboard COLSxROWS --square M, --aruco DICT --marker-length M, or --charuco COLSxROWS "
            "--square M --marker-length M");
    if (!chessboard.empty()) {
        char x = 0, extra = 0;
        if (std::sscanf(chessboard.c_str(), "%d%c%d%c", &t.cols, &x, &t.rows, &extra) != 3 ||
            (x != 'x' && x != 'X') || t.cols < 2 || t.rows < 2)
            throw Error("--chessboard: expected COLSxROWS (inner corners, at least 2x2), got '" + chessboard +
                        "'");
        if (t.cols > MAX_CHESSBOARD_CORNERS || t.rows > MAX_CHESSBOARD_CORNERS)
            throw Error("--chessboard " + chessboard + ": at most " + std::to_string(MAX_CHESSBOARD_CORNERS) +
                        " inner corners a side (docs/limits.md)");
        if (!(square > 0.0) || !std::isfinite(square))
            throw Error("--square: the chessboard's square side (metres) is needed");
        t.kind = BoardTarget::Kind::Chessboard;
        t.square = square;
    } else {
        if (!(markerLength > 0.0) || !std::isfinite(markerLength))
            throw Error("--marker-length: the marker's side (metres) is needed");
        t.kind = BoardTarget::Kind::Aruco;
        t.dictionary = aruco;
        t.markerLength = markerLength;
    }
    return t;
}

Pose findPose(const ImageRGB& photo, const Calibration& calibration, const BoardTarget& t) {
    switch (t.kind) {
        case BoardTarget::Kind::Chessboard:
            return chessboardPose(photo, calibration, t.cols, t.rows, t.square);
        case BoardTarget::Kind::Aruco:
            return arucoPose(photo, calibration, t.dictionary, t.markerLength);
        case BoardTarget::Kind::Charuco:
            break;
    }
    return charucoPose(photo, calibration, t.cols, t.rows, t.square, t.markerLength, t.dictionary);
}

}  // namespace arlight::capture
