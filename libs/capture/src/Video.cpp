#include "arlight/capture/Video.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <opencv2/videoio.hpp>
#include <string>
#include <system_error>

#include "H264Writer.h"
#include "arlight/core/AtomicFile.h"
#include "arlight/core/Color.h"
#include "arlight/core/Error.h"

namespace arlight::capture {
namespace fs = std::filesystem;

namespace {
std::string lowerExtension(const fs::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}
}  // namespace

bool isVideoFile(const fs::path& path) {
    const std::string ext = lowerExtension(path);
    return ext == ".mp4" || ext == ".m4v" || ext == ".mov" || ext == ".avi" || ext == ".mkv";
}

struct VideoReader::Impl {
    fs::path path;
    cv::VideoCapture capture;
    int count = 0, decoded = 0, width = 0, height = 0;
    double fps = 0.0;
};

VideoReader::VideoReader(const fs::path& path) : mImpl(std::make_unique<Impl>()) {
    Impl& m = *mImpl;
    m.path = path;
    if (!fs::exists(path)) fail(path.string(), "cannot open: no such file");
    // FFmpeg reads video files; naming it skips probing the camera backends (libdc1394 and others).
    if (!m.capture.open(path.string(), cv::CAP_FFMPEG) || !m.capture.isOpened())
        fail(path.string(), "cannot be opened as a video");
    m.count = std::max(0, static_cast<int>(m.capture.get(cv::CAP_PROP_FRAME_COUNT)));
    m.fps = std::max(0.0, m.capture.get(cv::CAP_PROP_FPS));
    m.width = static_cast<int>(m.capture.get(cv::CAP_PROP_FRAME_WIDTH));
    m.height = static_cast<int>(m.capture.get(cv::CAP_PROP_FRAME_HEIGHT));
}

VideoReader::~VideoReader() = default;
VideoReader::VideoReader(VideoReader&&) noexcept = default;
VideoReader& VideoReader::operator=(VideoReader&&) noexcept = default;

bool VideoReader::next(ImageRGBA& out) {
    Impl& m = *mImpl;
    cv::Mat frame;
    if (!m.capture.read(frame) || frame.empty()) {
        if (m.decoded == 0) fail(m.path.string(), "has no frame that can be decoded");
        // FFmpeg stops at a corrupt packet; ending there would drop the rest of the video without a word.
        if (m.decoded < m.count)
            fail(m.path.string(), "frame " + std::to_string(m.decoded + 1) + " of " +
                                      std::to_string(m.count) +
                                      " cannot be decoded (corrupt or truncated video)");
        return false;
    }
    if (frame.type() != CV_8UC3)
        fail(m.path.string(), "frame " + std::to_string(m.decoded) + " is not 8-bit colour");
    ++m.decoded;
    m.width = frame.cols, m.height = frame.rows;
    if (out.width() != frame.cols || out.height() != frame.rows) out = ImageRGBA(frame.cols, frame.rows);
    for (int y = 0; y < frame.rows; ++y) {
        const unsigned char* p = frame.ptr<unsigned char>(y);
        glm::vec4* row = &out.at(0, y);
        for (int x = 0; x < frame.cols; ++x, p += 3)
            row[x] = glm::vec4(srgb8ToLinear(p[2]), srgb8ToLinear(p[1]), srgb8ToLinear(p[0]), 1.0f);
    }
    return true;
}

int VideoReader::framesLeft() const {
    return std::max(0, mImpl->count - mImpl->decoded);
}
double VideoReader::fps() const {
    return mImpl->fps;
}
int VideoReader::width() const {
    return mImpl->width;
}
int VideoReader::height() const {
    return mImpl->height;
}
const fs::path& VideoReader::path() const {
    return mImpl->path;
}

VideoCodec parseVideoCodec(const std::string& name) {
    if (name == "auto") return VideoCodec::Auto;
    if (name == "h264") return VideoCodec::H264;
    if (name == "mpeg4") return VideoCodec::Mpeg4;
    if (name == "mjpeg") return VideoCodec::Mjpeg;
    throw Error("video codec '" + name + "': expected auto, h264, mpeg4 or mjpeg");
}

struct VideoWriter::Impl {
    fs::path path, temp;
    std::unique_ptr<PartialFile> partial;  // removed by Ctrl-C or TERM while it is written
    int width = 0, height = 0;
    std::unique_ptr<H264Writer> h264;  // H.264; else OpenCV's writer
    cv::VideoWriter writer;
    cv::Mat bgr;
};

namespace {

// The codec for a file: Auto by the extension; checked against the container.
VideoCodec codecFor(const fs::path& path, VideoCodec asked) {
    const bool avi = lowerExtension(path) == ".avi";
    if (asked == VideoCodec::Auto) return avi ? VideoCodec::Mjpeg : VideoCodec::H264;
    if (asked == VideoCodec::H264 && avi)
        fail(path.string(), "H.264 is written in .mp4, .m4v, .mov or .mkv, not .avi");
    if (asked == VideoCodec::Mjpeg && !avi) fail(path.string(), "Motion JPEG is written in .avi");
    return asked;
}

}  // namespace

VideoWriter::VideoWriter(const fs::path& path, int width, int height, double fps, const VideoOptions& options)
    : mImpl(std::make_unique<Impl>()) {
    Impl& m = *mImpl;
    m.path = path, m.width = width, m.height = height;
    if (!isVideoFile(path)) fail(path.string(), "not a video file name (.mp4, .m4v, .mov, .avi, .mkv)");
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    if (!fs::is_directory(dir))
        fail(path.string(), "cannot write: folder '" + dir.string() + "' does not exist");
    if (width < 1 || height < 1 || !(fps > 0.0))
        fail(path.string(), "a video needs a size and a frame rate > 0");
    // The container follows the extension, so the temporary name keeps it.
    std::string name = path.stem().string();
    name.insert(name.begin(), '.');  // (not "." + name: GCC 12 warns falsely about that concatenation)
    name += ".partial-" + std::to_string(::getpid()) + path.extension().string();
    m.temp = dir / name;
    m.partial = std::make_unique<PartialFile>(m.temp);
    if (!(options.quality >= 0 && options.quality <= 51))
        fail(path.string(), "the video quality must be 0 .. 51");
    const VideoCodec codec = codecFor(path, options.codec);
    if (codec == VideoCodec::H264) {
        const std::string ext = lowerExtension(path);
        const std::string container = ext == ".mkv" ? "matroska" : ext == ".mov" ? "mov" : "mp4";
        try {
            m.h264 = std::make_unique<H264Writer>(m.temp, container, width, height, fps, options.quality,
                                                  path.string());
        } catch (...) {
            std::error_code ec;
            fs::remove(m.temp, ec);
            throw;
        }
        return;
    }
    const int fourcc = codec == VideoCodec::Mjpeg ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G')
                                                  : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
    if (!m.writer.open(m.temp.string(), cv::CAP_FFMPEG, fourcc, fps, cv::Size(width, height)) ||
        !m.writer.isOpened()) {
        std::error_code ec;
        fs::remove(m.temp, ec);
        fail(path.string(), "the video encoder (FFmpeg) cannot start");
    }
    m.bgr.create(height, width, CV_8UC3);
}

VideoWriter::~VideoWriter() {
    if (!mImpl->temp.empty()) {
        mImpl->h264.reset();
        mImpl->writer.release();
        std::error_code ec;
        fs::remove(mImpl->temp, ec);
    }
}

void VideoWriter::write(const std::vector<unsigned char>& rgba) {
    Impl& m = *mImpl;
    if (m.temp.empty()) throw Error(m.path.string() + ": write after close");
    if (rgba.size() != static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height) * 4u)
        fail(m.path.string(), "frame " + std::to_string(mFrames) + " is not " + std::to_string(m.width) +
                                  "x" + std::to_string(m.height));
    if (m.h264) {
        m.h264->write(rgba.data());
        ++mFrames;
        return;
    }
    for (int y = 0; y < m.height; ++y) {
        const unsigned char* s =
            rgba.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(m.width) * 4u;
        unsigned char* d = m.bgr.ptr<unsigned char>(y);
        for (int x = 0; x < m.width; ++x, s += 4, d += 3) d[0] = s[2], d[1] = s[1], d[2] = s[0];
    }
    m.writer.write(m.bgr);
    ++mFrames;
}

void VideoWriter::close() {
    Impl& m = *mImpl;
    if (m.temp.empty()) return;
    if (m.h264) {
        m.h264->finish();
        m.h264.reset();
    }
    m.writer.release();
    std::error_code ec;
    if (mFrames == 0) {
        fs::remove(m.temp, ec);
        m.temp.clear();
        fail(m.path.string(), "no frame was written");
    }
    fs::rename(m.temp, m.path, ec);
    if (ec) {
        fs::remove(m.temp, ec);
        m.temp.clear();
        fail(m.path.string(), "cannot write: " + ec.message());
    }
    m.temp.clear();
    m.partial.reset();
}

}  // namespace arlight::capture
