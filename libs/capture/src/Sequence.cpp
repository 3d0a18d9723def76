#include "arlight/capture/Sequence.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "arlight/capture/Video.h"
#include "arlight/core/Error.h"

namespace arlight::capture {
namespace fs = std::filesystem;

namespace {

class ProbeSequence : public EnvironmentSource {
  public:
    ProbeSequence(std::string pattern, int first, int count)
        : mPattern(std::move(pattern)), mNext(first), mEnd(first + count) {}
    bool next(envmap::EnvMap& out) override {
        if (mNext >= mEnd) return false;
        out = envmap::loadEnvMap(sequenceFileName(mPattern, mNext++));
        return true;
    }
    int frameCount() const override { return mEnd - mNext; }

  private:
    std::string mPattern;
    int mNext, mEnd;
};

class BallVideo : public EnvironmentSource {
  public:
    BallVideo(const fs::path& path, std::optional<Circle> circle, int width)
        : mVideo(path), mCircle(circle), mWidth(width) {}
    bool next(envmap::EnvMap& out) override {
        if (!mVideo.next(mFrame)) return false;
        const ImageRGB photo = toRgb(mFrame);
        const std::string name = mVideo.path().string();
        if (!mCircle) {
            try {
                mCircle =
                    detectBall(photo, "give it with environment.ball [cx, cy, r] (flag --ball CX,CY,R)");
            } catch (const Error& e) {
                fail(name, e.what());
            }
        }
        const int width =
            mWidth > 0 ? mWidth : std::max(64, 2 * static_cast<int>(std::ceil(mCircle->radius)));
        try {
            out = unwrapBalls({{cropBall(photo, *mCircle), 0.0f}}, width + width % 2).env;
        } catch (const Error& e) {
            fail(name, e.what());
        }
        return true;
    }
    int frameCount() const override { return mVideo.framesLeft(); }

  private:
    VideoReader mVideo;
    std::optional<Circle> mCircle;
    int mWidth;
    ImageRGBA mFrame;
};

}  // namespace

std::string sequenceFileName(const std::string& pattern, int index) {
    // A path no longer than a file system takes, and a field no wider than a frame number needs: a
    // pattern cannot make a name (or a message) of gigabytes, and its width cannot overflow.
    constexpr std::size_t MAX_PATTERN = 4096;
    constexpr int MAX_WIDTH = 12;
    if (pattern.size() > MAX_PATTERN)
        throw Error("probe sequence pattern of " + std::to_string(pattern.size()) + " characters: at most " +
                    std::to_string(MAX_PATTERN));
    // One field: '%', an optional '0' (pad with zeros, else spaces), an optional width, 'd'.
    std::size_t fieldStart = std::string::npos, fieldEnd = 0;
    bool zeros = false;
    int digits = 0, fields = 0;
    for (std::size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] != '%') continue;
        std::size_t j = i + 1;
        const bool z = j < pattern.size() && pattern[j] == '0';
        if (z) ++j;
        int w = 0;
        while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j]))) {
            w = 10 * w + (pattern[j++] - '0');
            if (w > MAX_WIDTH)
                throw Error("probe sequence '" + pattern + "': the frame-number field is wider than " +
                            std::to_string(MAX_WIDTH) + " digits");
        }
        if (j < pattern.size() && pattern[j] == 'd') {
            ++fields;
            fieldStart = i, fieldEnd = j + 1, zeros = z, digits = w;
        }
    }
    if (fields != 1)
        throw Error("probe sequence '" + pattern +
                    "': the name needs exactly one frame-number field such as %04d");
    std::string number = std::to_string(index);
    if (static_cast<int>(number.size()) < digits)
        number.insert(0, static_cast<std::size_t>(digits - static_cast<int>(number.size())),
                      zeros ? '0' : ' ');
    return pattern.substr(0, fieldStart) + number + pattern.substr(fieldEnd);
}

std::unique_ptr<EnvironmentSource> openProbeSequence(const std::string& pattern) {
    int first = 0;
    if (!fs::exists(sequenceFileName(pattern, 0))) first = 1;
    if (!fs::exists(sequenceFileName(pattern, first)))
        throw Error("probe sequence '" + pattern + "': no first frame (" + sequenceFileName(pattern, 0) +
                    " or " + sequenceFileName(pattern, 1) + ")");
    int count = 0;
    while (fs::exists(sequenceFileName(pattern, first + count))) ++count;
    return std::make_unique<ProbeSequence>(pattern, first, count);
}

std::unique_ptr<EnvironmentSource> openBallVideo(const fs::path& video, std::optional<Circle> circle,
                                                 int width) {
    return std::make_unique<BallVideo>(video, circle, width);
}

}  // namespace arlight::capture
