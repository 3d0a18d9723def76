#pragma once
// Video files through OpenCV's FFmpeg backend: frames read one at a time and decoded to linear RGBA,
// and frames written from 8-bit sRGB RGBA. A written video appears complete or not at all: it is
// encoded under a temporary name beside the target and renamed when closed.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "arlight/core/Image.h"

namespace arlight::capture {

/// True when the path names a video container arlight reads and writes (.mp4, .m4v, .mov, .avi, .mkv),
/// by extension, case-insensitively.
bool isVideoFile(const std::filesystem::path& path);

/// Reads a video's frames in order.
class VideoReader {
  public:
    /// Opens the file; throws Error naming it when it does not exist or cannot be opened as a video.
    explicit VideoReader(const std::filesystem::path& path);
    ~VideoReader();
    VideoReader(VideoReader&&) noexcept;
    VideoReader& operator=(VideoReader&&) noexcept;

    /// The next frame, 8-bit sRGB decoded to linear (alpha 1); false after the last. Throws Error naming
    /// the file when not even the first frame decodes, or when a frame the container counts does not
    /// (a corrupt packet or a truncated file: FFmpeg stops there).
    bool next(ImageRGBA& frame);
    /// Frames in the container as it reports them (may be 0 when unknown), minus those read.
    int framesLeft() const;
    /// Frames per second as the container reports them (0 when unknown).
    double fps() const;
    int width() const;
    int height() const;
    const std::filesystem::path& path() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

/// A video's codec: by the extension (Auto: H.264 in .mp4, .m4v, .mov and .mkv, Motion JPEG in .avi), or
/// asked for. MPEG-4 part 2 (OpenCV's writer) decodes with errors where a file is damaged, where H.264's
/// decoder conceals the damage (docs/limits.md).
enum class VideoCodec { Auto, H264, Mpeg4, Mjpeg };

/// Parses "auto", "h264", "mpeg4" or "mjpeg"; throws Error otherwise.
VideoCodec parseVideoCodec(const std::string& name);

struct VideoOptions {
    VideoCodec codec = VideoCodec::Auto;
    int quality = 18;  ///< H.264's constant rate factor: 0 lossless .. 51 (18: visually lossless)
};

/// Writes a video (VideoOptions: the codec, H.264 through libavcodec and libx264 with a quality; MPEG-4
/// part 2 and Motion JPEG through OpenCV's FFmpeg writer, which has no quality setting).
class VideoWriter {
  public:
    /// Starts a video of width x height frames at `fps`; throws Error naming the path when the folder
    /// does not exist, the extension is not a video's, the codec does not go in that container, or the
    /// encoder cannot start.
    VideoWriter(const std::filesystem::path& path, int width, int height, double fps,
                const VideoOptions& options = {});
    /// Without close(): the temporary file is removed and `path` is left as it was.
    ~VideoWriter();
    VideoWriter(const VideoWriter&) = delete;
    VideoWriter& operator=(const VideoWriter&) = delete;

    /// Appends a frame: width x height 8-bit sRGB RGBA, row 0 at the top (Renderer::readDisplay).
    void write(const std::vector<unsigned char>& rgba);
    /// Finishes the file and renames it into place.
    void close();
    int framesWritten() const { return mFrames; }

  private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
    int mFrames = 0;
};

}  // namespace arlight::capture
