#pragma once
// H.264 in MP4, MOV or Matroska through libavcodec (libx264) directly: OpenCV's writer has no quality
// setting and writes MPEG-4 part 2, which browsers and QuickTime do not play (capture/Video.h).

#include <cstdint>
#include <filesystem>
#include <memory>

namespace arlight::capture {

class H264Writer {
  public:
    /// Opens `file` (written in `container`: "mp4", "mov" or "matroska") for width x height frames at
    /// `fps`, x264's constant rate factor `crf` (0 lossless .. 51; 18 looks lossless). Throws Error naming
    /// `name` (the user's path) when the encoder or the file cannot start.
    H264Writer(const std::filesystem::path& file, const std::string& container, int width, int height,
               double fps, int crf, const std::string& name);
    ~H264Writer();
    H264Writer(const H264Writer&) = delete;
    H264Writer& operator=(const H264Writer&) = delete;

    /// Encodes a frame of 8-bit sRGB RGBA, row 0 at the top.
    void write(const unsigned char* rgba);
    /// Flushes the encoder and finishes the file.
    void finish();

  private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

}  // namespace arlight::capture
