#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfTiledOutputFile.h>
#include <gtest/gtest.h>
#include <stb_image_write.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "arlight/core/Error.h"
#include "arlight/core/Log.h"
#include "arlight/io/ImageIO.h"

namespace fs = std::filesystem;
using namespace arlight;

namespace {
fs::path outDir() {
    fs::path d = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "io";
    fs::create_directories(d);
    return d;
}

ImageRGBA ramp(int w, int h) {
    ImageRGBA img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            img.at(x, y) = {0.01f + x * 0.37f, 0.5f + y * 0.11f, 3.0f * (x + y), 1.0f};
    return img;
}

void expectThrowsMentioning(const fs::path& file, const std::string& fragment) {
    try {
        io::readImage(file);
        ADD_FAILURE() << "no error for " << file;
    } catch (const Error& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
        EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
    }
}
}  // namespace

TEST(ImageIO, ReadsShippedDwaHdris) {
    for (const char* name : {"studio", "sunset", "apartment", "park"}) {
        io::ImageInfo info;
        const ImageRGBA img =
            io::readImage(fs::path(ARLIGHT_ASSET_DIR) / "hdri" / (std::string(name) + ".exr"), &info);
        EXPECT_EQ(img.width(), 512);
        EXPECT_EQ(img.height(), 256);
        float peak = 0;
        for (const auto& p : img.pixels()) {
            ASSERT_TRUE(p.r >= 0 && p.g >= 0 && p.b >= 0);
            peak = std::max(peak, p.r);
        }
        EXPECT_GT(peak, 5.0f) << name << " should be HDR";
    }
}

TEST(ImageIO, ExrHalfAndFloatRoundTrip) {
    const ImageRGBA img = ramp(7, 5);
    for (auto type : {io::ExrPixelType::Half, io::ExrPixelType::Float}) {
        const fs::path p = outDir() / (type == io::ExrPixelType::Half ? "half.exr" : "float.exr");
        io::writeImage(p, img, type);
        const ImageRGBA back = io::readImage(p);
        ASSERT_EQ(back.width(), 7);
        const float tol = type == io::ExrPixelType::Half ? 1e-3f : 0.0f;
        for (std::size_t i = 0; i < img.size(); ++i)
            for (int c = 0; c < 4; ++c)
                EXPECT_NEAR(back.data()[i][c], img.data()[i][c], tol * std::max(1.0f, img.data()[i][c]));
    }
}

// A multi-layer EXR: named channels ("object.R", "depth.Z"), each layer's values back through OpenEXR
// itself, and readImage reads the default layer.
TEST(ImageIO, MultiLayerExrHasNamedChannels) {
    const ImageRGBA beauty = ramp(6, 4);
    ImageRGBA depth(6, 4);
    for (std::size_t i = 0; i < depth.size(); ++i)
        depth.data()[i] = glm::vec4(1.0f + 0.25f * static_cast<float>(i), 0.0f, 0.0f, 1.0f);
    const io::ExrLayer layers[] = {{"", &beauty, {"R", "G", "B", "A"}, io::ExrPixelType::Half},
                                   {"shadow", &beauty, {"R", "G", "B"}, io::ExrPixelType::Half},
                                   {"depth", &depth, {"Z"}, io::ExrPixelType::Float}};
    const fs::path p = outDir() / "layers.exr";
    io::writeExrLayers(p, layers);
    Imf::InputFile file(p.c_str());
    std::vector<std::string> names;
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it)
        names.push_back(it.name());
    EXPECT_EQ(names,
              (std::vector<std::string>{"A", "B", "G", "R", "depth.Z", "shadow.B", "shadow.G", "shadow.R"}));
    EXPECT_EQ(file.header().channels().findChannel("depth.Z")->type, Imf::FLOAT);
    std::vector<float> z(depth.size()), g(depth.size());
    Imf::FrameBuffer fb;
    fb.insert("depth.Z",
              Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(z.data()), sizeof(float), 6 * sizeof(float)));
    fb.insert("shadow.G",
              Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(g.data()), sizeof(float), 6 * sizeof(float)));
    file.setFrameBuffer(fb);
    file.readPixels(0, 3);
    for (std::size_t i = 0; i < depth.size(); ++i) {
        EXPECT_EQ(z[i], depth.data()[i].r);
        EXPECT_NEAR(g[i], beauty.data()[i].g, 1e-3f * std::max(1.0f, beauty.data()[i].g));
    }
    const ImageRGBA back = io::readImage(p);
    for (std::size_t i = 0; i < beauty.size(); ++i)
        EXPECT_NEAR(back.data()[i].b, beauty.data()[i].b, 1e-3f * std::max(1.0f, beauty.data()[i].b));
    // Layers of different sizes are an error, and nothing is written.
    const ImageRGBA small(3, 3);
    const io::ExrLayer bad[] = {{"", &beauty, {"R", "G", "B", "A"}, io::ExrPixelType::Half},
                                {"x", &small, {"R"}, io::ExrPixelType::Half}};
    EXPECT_THROW(io::writeExrLayers(outDir() / "bad-layers.exr", bad), Error);
    EXPECT_FALSE(fs::exists(outDir() / "bad-layers.exr"));
}

TEST(ImageIO, TiledExrWithOffsetDataWindowAndDwa) {
    // A tiled, DWAB-compressed file whose data window is a sub-rectangle of the display window.
    const fs::path p = outDir() / "tiled.exr";
    const Imath::Box2i display({0, 0}, {15, 11});
    const Imath::Box2i data({3, 2}, {12, 9});
    Imf::Header header(display, data);
    header.compression() = Imf::DWAB_COMPRESSION;
    header.setTileDescription(Imf::TileDescription(4, 4, Imf::ONE_LEVEL));
    for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    const int w = 10, h = 8;
    std::vector<float> rgb(static_cast<std::size_t>(w * h * 3));
    for (int i = 0; i < w * h; ++i) {
        rgb[3 * i] = 2.0f;
        rgb[3 * i + 1] = 0.25f;
        rgb[3 * i + 2] = 100.0f;
    }
    {
        Imf::TiledOutputFile file(p.c_str(), header);
        Imf::FrameBuffer fb;
        const char* names[] = {"R", "G", "B"};
        for (int c = 0; c < 3; ++c)
            fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, rgb.data() + c, data, 12, 12 * w));
        file.setFrameBuffer(fb);
        file.writeTiles(0, file.numXTiles() - 1, 0, file.numYTiles() - 1);
    }
    const ImageRGBA img = io::readImage(p);
    ASSERT_EQ(img.width(), 16);
    ASSERT_EQ(img.height(), 12);
    EXPECT_EQ(img.at(0, 0), glm::vec4(0.0f));    // outside the data window
    EXPECT_NEAR(img.at(3, 2).r, 2.0f, 0.02f);    // first data texel
    EXPECT_NEAR(img.at(12, 9).b, 100.0f, 1.0f);  // last data texel
    EXPECT_EQ(img.at(13, 9), glm::vec4(0.0f));
    EXPECT_NEAR(img.at(5, 5).a, 1.0f, 0.0f);  // no alpha channel reads as opaque
}

TEST(ImageIO, NonFiniteAndNegativeTexelsAreClampedAndCounted) {
    ImageRGBA img = ramp(4, 4);
    img.at(0, 0).r = std::nanf("");
    img.at(1, 0).g = INFINITY;
    img.at(2, 0).b = -3.0f;
    img.at(3, 0).r = 3e38f;  // finite, but an SH projection of it gave infinities (null in the JSON)
    const fs::path p = outDir() / "bad-texels.exr";
    io::writeImage(p, img, io::ExrPixelType::Float);
    std::string warning;
    auto previous = log::setSink([&](log::Level, std::string_view m) { warning = std::string(m); });
    io::ImageInfo info;
    const ImageRGBA back = io::readImage(p, &info);
    log::setSink(previous);
    EXPECT_EQ(info.clampedTexels, 4u);
    EXPECT_EQ(back.at(0, 0).r, 0.0f);
    EXPECT_EQ(back.at(1, 0).g, 0.0f);
    EXPECT_EQ(back.at(2, 0).b, 0.0f);
    EXPECT_EQ(back.at(3, 0).r, 0.0f);
    EXPECT_NE(warning.find("4 texels"), std::string::npos) << warning;
    EXPECT_NE(warning.find(p.string()), std::string::npos) << warning;
}

TEST(ImageIO, PngIsSrgbEncodedAndDecoded) {
    ImageRGBA img(2, 1);
    img.at(0, 0) = {0.214041f, 0.0f, 1.0f, 1.0f};  // sRGB code 128 for the first channel
    img.at(1, 0) = {4.0f, 0.5f, 0.0f, 0.5f};
    const fs::path p = outDir() / "srgb.png";
    io::writeImage(p, img);
    const ImageRGBA back = io::readImage(p);
    EXPECT_NEAR(back.at(0, 0).r, 0.214041f, 2e-3f);
    EXPECT_EQ(back.at(1, 0).r, 1.0f);  // clamped
    EXPECT_NEAR(back.at(1, 0).g, 0.5f, 4e-3f);
    EXPECT_NEAR(back.at(1, 0).a, 0.5f, 3e-3f);
}

TEST(ImageIO, JpegIsSrgbDecoded) {
    // A flat grey JPEG of code 128 decodes to linear 0.2158 (JPEG keeps flat areas exact up to +-1 code).
    std::vector<unsigned char> grey(16 * 16 * 3, 128);
    const fs::path p = outDir() / "grey.jpg";
    ASSERT_TRUE(stbi_write_jpg(p.c_str(), 16, 16, 3, grey.data(), 95));
    const ImageRGBA img = io::readImage(p);
    ASSERT_EQ(img.width(), 16);
    EXPECT_NEAR(img.at(8, 8).g, 0.2158f, 0.004f);
    EXPECT_EQ(img.at(8, 8).a, 1.0f);
}

TEST(ImageIO, RadianceHdrRoundTrip) {
    const ImageRGBA img = ramp(9, 3);
    const fs::path p = outDir() / "ramp.hdr";
    io::writeImage(p, img);
    const ImageRGBA back = io::readImage(p);
    // RGBE shares one exponent: the error is relative to the pixel's largest channel (8-bit mantissa).
    for (std::size_t i = 0; i < img.size(); ++i) {
        const glm::vec4 px = img.data()[i];
        const float maxc = std::max({px.r, px.g, px.b});
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(back.data()[i][c], px[c], maxc / 128.0f);
    }
}

TEST(ImageIO, BadFilesGiveOneLineErrorsNamingTheFile) {
    const fs::path dir = outDir();
    expectThrowsMentioning(dir / "does-not-exist.exr", "no such file");
    std::ofstream(dir / "empty.exr").close();
    expectThrowsMentioning(dir / "empty.exr", "empty file");
    // A PNG renamed .exr.
    io::writeImage(dir / "real.png", ramp(3, 3));
    fs::copy_file(dir / "real.png", dir / "renamed.exr", fs::copy_options::overwrite_existing);
    expectThrowsMentioning(dir / "renamed.exr", "its content is PNG");
    // A truncated EXR: the shipped studio probe cut to half its size.
    {
        std::ifstream in(fs::path(ARLIGHT_ASSET_DIR) / "hdri" / "studio.exr", std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        std::ofstream(dir / "truncated.exr", std::ios::binary)
            .write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
    }
    expectThrowsMentioning(dir / "truncated.exr", "cannot read OpenEXR");
    std::ofstream(dir / "garbage.png") << "this is not a picture";
    expectThrowsMentioning(dir / "garbage.png", "not a valid PNG");
}

TEST(ImageIO, WriteToUnknownExtensionFailsAndLeavesNothing) {
    const fs::path p = outDir() / "picture.bmp";
    EXPECT_THROW(io::writeImage(p, ramp(2, 2)), Error);
    EXPECT_FALSE(fs::exists(p));
}

// Radiance files whose run-length data the decoder would trust: a literal run of 0 (53 bytes; it spun
// forever), data that ends inside a scanline, and a header with no pixels (it read as black).
TEST(ImageIO, MalformedRadianceRunsAreRefused) {
    const fs::path data = fs::path(ARLIGHT_IO_TEST_DATA);
    expectThrowsMentioning(data / "rle-zero-run.hdr", "bad run-length data at scanline 0");
    expectThrowsMentioning(data / "rle-truncated.hdr", "truncated at scanline 0");
    expectThrowsMentioning(data / "header-only.hdr", "no pixel data");
    // A size of 0x0 was blamed on the output; a negative one reached Image's constructor unnamed.
    expectThrowsMentioning(data / "zero-size.hdr", "Radiance HDR has no pixels (0x0)");
    expectThrowsMentioning(data / "negative-size.hdr", "Radiance HDR has no pixels (5x-3)");
    // A run-length-encoded file as arlight writes it still reads back.
    const fs::path dir = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "io";
    fs::create_directories(dir);
    ImageRGBA img(40, 3, glm::vec4(0.25f, 0.5f, 2.0f, 1.0f));
    img.at(7, 1) = glm::vec4(8.0f, 0.0f, 0.125f, 1.0f);
    io::writeImage(dir / "rle.hdr", img);
    const ImageRGBA back = io::readImage(dir / "rle.hdr");
    ASSERT_EQ(back.width(), 40);
    EXPECT_NEAR(back.at(7, 1).r, 8.0f, 0.05f);
    EXPECT_NEAR(back.at(0, 0).b, 2.0f, 0.02f);
}

// Headers that claim far more pixels than their files hold (a 69-byte PNG and a 59-byte HDR claiming
// 16384 x 16384; an EXR with a 1 x 1 data window in an 8192 x 4096 display window) are refused before any
// allocation; a budget below an image's size refuses it too.
TEST(ImageIO, ImagesTheFileCannotHoldAreRefusedFromTheHeader) {
    const fs::path data = fs::path(ARLIGHT_IO_TEST_DATA);
    expectThrowsMentioning(data / "huge-header.png", "claims 16384x16384 pixels but the file holds only");
    expectThrowsMentioning(data / "huge-header.hdr", "claims 16384x16384 pixels but the file holds only");
    const fs::path dir = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "io";
    fs::create_directories(dir);
    {
        Imf::Header header(Imath::Box2i({0, 0}, {8191, 4095}), Imath::Box2i({0, 0}, {0, 0}));
        header.channels().insert("R", Imf::Channel(Imf::FLOAT));
        header.channels().insert("G", Imf::Channel(Imf::FLOAT));
        header.channels().insert("B", Imf::Channel(Imf::FLOAT));
        Imf::OutputFile out((dir / "tiny-window.exr").c_str(), header);
        float px[3] = {1.0f, 1.0f, 1.0f};
        Imf::FrameBuffer fb;
        fb.insert("R", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(&px[0]), sizeof(float), sizeof(float)));
        fb.insert("G", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(&px[1]), sizeof(float), sizeof(float)));
        fb.insert("B", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(&px[2]), sizeof(float), sizeof(float)));
        out.setFrameBuffer(fb);
        out.writePixels(1);
    }
    expectThrowsMentioning(dir / "tiny-window.exr", "OpenEXR display window claims 8192x4096 pixels");
    // The budget: an ordinary image is refused below its size, and read at it.
    io::writeImage(dir / "budget.png", ImageRGBA(40, 30, glm::vec4(0.5f)));
    setenv("ARLIGHT_MAX_PIXELS", "1000", 1);
    expectThrowsMentioning(dir / "budget.png", "beyond the pixel budget of 1000 (ARLIGHT_MAX_PIXELS)");
    setenv("ARLIGHT_MAX_PIXELS", "1200", 1);
    EXPECT_EQ(io::readImage(dir / "budget.png").width(), 40);
    unsetenv("ARLIGHT_MAX_PIXELS");
}
