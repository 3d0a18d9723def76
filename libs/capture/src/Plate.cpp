#include "arlight/capture/Plate.h"

#include <string>

#include "arlight/capture/Video.h"
#include "arlight/core/Error.h"
#include "arlight/io/ImageIO.h"

namespace arlight::capture {
namespace fs = std::filesystem;

PlateSource::PlateSource(const fs::path& file, const fs::path& intrinsics, std::optional<BoardTarget> target,
                         bool originalCamera)
    : mFile(file), mIntrinsics(intrinsics), mTarget(std::move(target)) {
    if (!intrinsics.empty()) mCalibration = readCalibration(intrinsics);
    if (originalCamera && mCalibration && mCalibration->distorted()) mLens = lensMap(*mCalibration);
    if (mTarget && !mCalibration)
        fail(file.string(), "finding the camera's pose in the plate needs its intrinsics (--intrinsics)");
    if (isVideoFile(file)) {
        mVideo = std::make_unique<VideoReader>(file);
    } else if (!fs::exists(file)) {
        fail(file.string(), "cannot open: no such file");
    }
}

PlateSource::~PlateSource() = default;

int PlateSource::framesLeft() const {
    return mVideo ? mVideo->framesLeft() : (mIndex == 0 ? 1 : 0);
}

double PlateSource::fps() const {
    return mVideo ? mVideo->fps() : 0.0;
}

bool PlateSource::next(PlateFrame& frame) {
    if (mVideo) {
        if (!mVideo->next(frame.image)) return false;
    } else {
        if (mIndex > 0) return false;
        frame.image = io::readImage(mFile);
    }
    frame.index = mIndex++;
    frame.pose.reset();
    if (!mCalibration) return true;
    const Calibration& cal = *mCalibration;
    const std::string where = mVideo ? " (frame " + std::to_string(frame.index) + ")" : std::string();
    if (frame.image.width() != cal.width || frame.image.height() != cal.height)
        fail(mFile.string(), "is " + std::to_string(frame.image.width()) + "x" +
                                 std::to_string(frame.image.height()) + where + " but the intrinsics " +
                                 mIntrinsics.string() + " are for " + std::to_string(cal.width) + "x" +
                                 std::to_string(cal.height));
    if (mTarget) {
        try {
            frame.pose = findPose(toRgb(frame.image), cal, *mTarget);
        } catch (const Error& e) {
            if (frame.index == 0) fail(mFile.string(), std::string(e.what()) + where);
        }
    }
    frame.original = ImageRGBA();
    if (mLens) {
        frame.original = std::move(frame.image);
        frame.image = undistortPlate(frame.original, cal, *mLens);
    } else if (cal.distorted()) {
        frame.image = undistortPlate(frame.image, cal);
    }
    return true;
}

}  // namespace arlight::capture
