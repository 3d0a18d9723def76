#pragma once
// HDR light probes from bracketed LDR photographs (Debevec & Malik 1997, through OpenCV's photo module):
// the camera's response curve recovered from the brackets (or given), the exposures merged into linear
// radiance, optionally aligned first (Ward's median threshold bitmaps).
//
// Conventions: brackets are 8-bit RGB, row 0 at the top, the same size; exposure times in seconds. The
// response maps an 8-bit code to relative exposure (radiance x time), one curve per channel, normalised as
// OpenCV does (exposure 1 at code 128). Merged radiance is therefore relative: a camera constant away from
// absolute units.

#include <array>
#include <filesystem>
#include <glm/vec3.hpp>
#include <optional>
#include <vector>

#include "arlight/core/Image.h"

namespace arlight::capture {

/// One 8-bit RGB photograph.
struct LdrImage {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;  ///< width * height * 3, row 0 at the top
    std::filesystem::path source;    ///< file it came from (for messages), may be empty
};

/// The camera response: relative exposure per 8-bit code and channel.
struct ResponseCurve {
    std::array<glm::vec3, 256> exposure{};
};

/// Reads a JPEG/PNG/TIFF photograph as 8-bit RGB (no colour decoding: the codes are what the camera
/// wrote); throws Error naming the file.
LdrImage readLdr(const std::filesystem::path& path);

/// Exposure time (seconds) from the file's EXIF ExposureTime tag, or nothing when there is none.
std::optional<double> exifExposureTime(const std::filesystem::path& path);

/// Recovers the response from brackets of one static scene (Debevec & Malik, `samples` pixel locations,
/// smoothness `lambda`); throws Error on fewer than two images, sizes that differ or bad times.
ResponseCurve calibrateResponse(const std::vector<LdrImage>& brackets, const std::vector<double>& times,
                                int samples = 70, float lambda = 10.0f);

/// Merges brackets into relative linear radiance with a response (hat-weighted average of
/// response(code) / time); throws Error like calibrateResponse.
ImageRGB mergeBrackets(const std::vector<LdrImage>& brackets, const std::vector<double>& times,
                       const ResponseCurve& response);

/// Aligns the brackets to the first by integer translations (median threshold bitmaps), in place.
void alignBrackets(std::vector<LdrImage>& brackets);

/// Writes a response as JSON ({"format": "arlight-response", "exposure": [[r, g, b] x 256]}), atomically.
void saveResponse(const std::filesystem::path& path, const ResponseCurve& response);
/// Reads a response written by saveResponse; throws Error naming the file and the problem.
ResponseCurve loadResponse(const std::filesystem::path& path);

}  // namespace arlight::capture
