// Video files in and out (OpenCV's FFmpeg backend), and the plate source that reads pictures or videos.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "arlight/capture/Calibration.h"
#include "arlight/capture/Plate.h"
#include "arlight/capture/Video.h"
#include "arlight/core/Color.h"
#include "arlight/core/Error.h"
#include "arlight/io/ImageIO.h"
#include "arlight/testing/ErrorOf.h"

namespace fs = std::filesystem;
using namespace arlight;
using arlight::test::errorOf;

namespace {
fs::path outDir() {
    const fs::path d = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "capture" / "video";
    fs::create_directories(d);
    return d;
}

constexpr int kWidth = 160, kHeight = 96, kFrames = 30;

// Frame k: the left half grey 8k, the right half 240 - 8k (sRGB codes), so order and identity show.
std::vector<unsigned char> numberedFrame(int k) {
    std::vector<unsigned char> rgba(static_cast<std::size_t>(kWidth) * kHeight * 4);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const auto v = static_cast<unsigned char>(x < kWidth / 2 ? 8 * k : 240 - 8 * k);
            unsigned char* p = &rgba[(static_cast<std::size_t>(y) * kWidth + x) * 4];
            p[0] = p[1] = p[2] = v, p[3] = 255;
        }
    return rgba;
}

// The sRGB code of a decoded frame's pixel (green channel).
int codeAt(const ImageRGBA& frame, int x, int y) {
    return static_cast<int>(linearToSrgb8(frame.at(x, y).g));
}

bool leftovers(const fs::path& dir, const std::string& stem) {
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().find(stem) != std::string::npos) return true;
    return false;
}
}  // namespace

TEST(Video, RecognisesVideoFileNames) {
    EXPECT_TRUE(capture::isVideoFile("a/b.mp4"));
    EXPECT_TRUE(capture::isVideoFile("clip.MOV"));
    EXPECT_TRUE(capture::isVideoFile("x.avi"));
    EXPECT_TRUE(capture::isVideoFile("x.mkv"));
    EXPECT_FALSE(capture::isVideoFile("plate.png"));
    EXPECT_FALSE(capture::isVideoFile("mp4"));
}

// 30 frames out, 30 frames in: same size, same order, in every container (H.264 in .mp4, .mov and .mkv).
TEST(Video, RoundTripKeepsCountSizeAndOrder) {
    for (const char* name : {"roundtrip.avi", "roundtrip.mp4", "roundtrip.mov", "roundtrip.mkv"}) {
        SCOPED_TRACE(name);
        const fs::path path = outDir() / name;
        fs::remove(path);
        {
            capture::VideoWriter writer(path, kWidth, kHeight, 25.0);
            for (int k = 0; k < kFrames; ++k) writer.write(numberedFrame(k));
            EXPECT_FALSE(fs::exists(path)) << "the video appears only when closed";
            writer.close();
            EXPECT_EQ(writer.framesWritten(), kFrames);
        }
        ASSERT_TRUE(fs::exists(path));
        capture::VideoReader reader(path);
        EXPECT_EQ(reader.width(), kWidth);
        EXPECT_EQ(reader.height(), kHeight);
        EXPECT_NEAR(reader.fps(), 25.0, 1e-6);
        EXPECT_EQ(reader.framesLeft(), kFrames);
        ImageRGBA frame;
        int k = 0;
        while (reader.next(frame)) {
            ASSERT_EQ(frame.width(), kWidth);
            ASSERT_EQ(frame.height(), kHeight);
            ASSERT_LT(k, kFrames);
            EXPECT_NEAR(codeAt(frame, kWidth / 4, kHeight / 2), 8 * k, 4) << "frame " << k;
            EXPECT_NEAR(codeAt(frame, 3 * kWidth / 4, kHeight / 2), 240 - 8 * k, 4) << "frame " << k;
            ++k;
        }
        EXPECT_EQ(k, kFrames);
        EXPECT_FALSE(leftovers(outDir(), std::string(".roundtrip.partial")));
    }
}

namespace {

std::string fileText(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

// .mp4 is H.264 (the "avc1" sample entry browsers and QuickTime play), its quality set by the constant rate
// factor: a higher one gives a smaller file; MPEG-4 part 2 ("mp4v") when asked for.
TEST(Video, Mp4IsH264WithAQualitySetting) {
    std::uintmax_t sizes[2] = {};
    for (int q = 0; q < 2; ++q) {
        const fs::path path = outDir() / ("quality" + std::to_string(q) + ".mp4");
        capture::VideoWriter writer(path, kWidth, kHeight, 25.0,
                                    capture::VideoOptions{capture::VideoCodec::Auto, q == 0 ? 8 : 40});
        for (int k = 0; k < kFrames; ++k) {
            std::vector<unsigned char> f = numberedFrame(k);
            for (std::size_t i = 0; i < f.size(); ++i)
                f[i] = static_cast<unsigned char>(f[i] ^ ((i * 2654435761u) >> 29));
            writer.write(f);
        }
        writer.close();
        const std::string bytes = fileText(path);
        EXPECT_NE(bytes.find("avc1"), std::string::npos);
        EXPECT_EQ(bytes.find("mp4v"), std::string::npos);
        sizes[q] = fs::file_size(path);
    }
    EXPECT_LT(2 * sizes[1], sizes[0]) << "CRF 40 against CRF 8";
    const fs::path part2 = outDir() / "part2.mp4";
    capture::VideoWriter writer(part2, kWidth, kHeight, 25.0,
                                capture::VideoOptions{capture::VideoCodec::Mpeg4});
    writer.write(numberedFrame(0));
    writer.close();
    EXPECT_NE(fileText(part2).find("mp4v"), std::string::npos);
    EXPECT_NE(errorOf([] {
                  capture::VideoWriter w(outDir() / "x.avi", kWidth, kHeight, 25.0,
                                         {capture::VideoCodec::H264});
              }).find("x.avi: H.264 is written in .mp4, .m4v, .mov or .mkv"),
              std::string::npos);
}

TEST(Video, AnUnclosedVideoLeavesNothing) {
    const fs::path path = outDir() / "unclosed.mp4";
    fs::remove(path);
    {
        capture::VideoWriter writer(path, kWidth, kHeight, 30.0);
        writer.write(numberedFrame(1));
    }
    EXPECT_FALSE(fs::exists(path));
    EXPECT_FALSE(leftovers(outDir(), ".unclosed"));
    // A frame of the wrong size is an error naming the file.
    capture::VideoWriter writer(path, kWidth, kHeight, 30.0);
    EXPECT_NE(errorOf([&] {
                  writer.write(std::vector<unsigned char>(16));
              }).find("unclosed.mp4: frame 0 is not 160x96"),
              std::string::npos);
}

TEST(Video, BadFilesGiveErrorsNamingThem) {
    EXPECT_NE(errorOf([] {
                  capture::VideoReader r(outDir() / "missing.mp4");
              }).find("missing.mp4: cannot open: no such file"),
              std::string::npos);
    const fs::path junk = outDir() / "junk.mp4";
    std::ofstream(junk) << "this is not a video\n";
    const std::string e = errorOf([&] {
        capture::VideoReader r(junk);
        ImageRGBA f;
        r.next(f);
    });
    EXPECT_NE(e.find("junk.mp4: "), std::string::npos) << e;
    EXPECT_NE(errorOf([] {
                  capture::VideoWriter w(outDir() / "nofolder" / "x.mp4", 16, 16, 30.0);
              }).find("does not exist"),
              std::string::npos);
    EXPECT_NE(errorOf([] {
                  capture::VideoWriter w(outDir() / "x.png", 16, 16, 30.0);
              }).find("not a video file name"),
              std::string::npos);
}

TEST(Video, ACorruptPacketIsAnErrorNotTheEnd) {
    // FFmpeg stops at a damaged packet; the reader used to end the video there, so a render of 10 frames
    // made 7 and exited 0. (MPEG-4 part 2: H.264's decoder conceals damage instead, docs/limits.md.)
    for (const char* name : {"corrupt.mp4", "corrupt.mkv"}) {
        SCOPED_TRACE(name);
        const fs::path path = outDir() / name;
        {
            capture::VideoWriter writer(path, kWidth, kHeight, 25.0,
                                        capture::VideoOptions{capture::VideoCodec::Mpeg4});
            for (int k = 0; k < kFrames; ++k) writer.write(numberedFrame(k));
            writer.close();
        }
        std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
        file.seekg(0, std::ios::end);
        const std::streamoff size = file.tellg();
        file.seekp(size * 45 / 100);
        const std::string damage(200, '\xab');
        file.write(damage.data(), static_cast<std::streamsize>(damage.size()));
        file.close();
        capture::VideoReader reader(path);
        const std::string e = errorOf([&] {
            ImageRGBA f;
            while (reader.next(f)) {
            }
        });
        EXPECT_NE(e.find(std::string(name) + ": frame "), std::string::npos) << e;
        EXPECT_NE(
            e.find(" of " + std::to_string(kFrames) + " cannot be decoded (corrupt or truncated video)"),
            std::string::npos)
            << e;
    }
}

TEST(Plate, AVideoPlateGivesItsFramesAndChecksTheCalibration) {
    const fs::path path = outDir() / "plate.avi";
    {
        capture::VideoWriter writer(path, kWidth, kHeight, 10.0);
        for (int k = 0; k < 3; ++k) writer.write(numberedFrame(k));
        writer.close();
    }
    capture::PlateSource plates(path);
    EXPECT_TRUE(plates.isVideo());
    EXPECT_EQ(plates.framesLeft(), 3);
    capture::PlateFrame f;
    int n = 0;
    while (plates.next(f)) {
        EXPECT_EQ(f.index, n);
        EXPECT_NEAR(codeAt(f.image, 10, 10), 8 * n, 4);
        ++n;
    }
    EXPECT_EQ(n, 3);
    // A calibration for another size is an error naming the plate and the calibration.
    capture::Calibration cal;
    cal.fx = cal.fy = 100, cal.cx = 79.5, cal.cy = 47.5, cal.width = 320, cal.height = 240;
    capture::writeCalibration(outDir() / "cam320.yml", cal);
    capture::PlateSource wrong(path, outDir() / "cam320.yml");
    const std::string e = errorOf([&] { wrong.next(f); });
    EXPECT_NE(e.find("plate.avi: is 160x96 (frame 0) but the intrinsics"), std::string::npos) << e;
    EXPECT_NE(e.find("cam320.yml are for 320x240"), std::string::npos) << e;
    // A pose needs intrinsics.
    capture::BoardTarget t = capture::parseBoardTarget("9x6", 0.04, "", 0.0);
    EXPECT_NE(errorOf([&] { capture::PlateSource p(path, {}, t); }).find("needs its intrinsics"),
              std::string::npos);
}

TEST(Plate, BoardTargetsAreParsedWithClearErrors) {
    const capture::BoardTarget c = capture::parseBoardTarget("9x6", 0.025, "", 0.0);
    EXPECT_EQ(c.kind, capture::BoardTarget::Kind::Chessboard);
    EXPECT_EQ(c.cols, 9);
    EXPECT_EQ(c.rows, 6);
    const capture::BoardTarget a = capture::parseBoardTarget("", 0.0, "DICT_4X4_50", 0.1);
    EXPECT_EQ(a.kind, capture::BoardTarget::Kind::Aruco);
    EXPECT_NE(errorOf([] {
                  capture::parseBoardTarget("9by6", 0.02, "", 0);
              }).find("--chessboard: expected COLSxROWS"),
              std::string::npos);
    EXPECT_NE(errorOf([] { capture::parseBoardTarget("9x6", 0.0, "", 0); }).find("--square"),
              std::string::npos);
    EXPECT_NE(errorOf([] { capture::parseBoardTarget("", 0.0, "DICT_4X4_50", 0); }).find("--marker-length"),
              std::string::npos);
    EXPECT_NE(errorOf([] { capture::parseBoardTarget("", 0.0, "", 0); }).find("give --chessboard"),
              std::string::npos);
}
