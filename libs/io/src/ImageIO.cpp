#include "arlight/io/ImageIO.h"

#include <Imath/half.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "arlight/core/AtomicFile.h"
#include "arlight/core/Color.h"
#include "arlight/core/Error.h"
#include "arlight/core/Log.h"
#include "arlight/core/Parallel.h"

namespace arlight::io {
namespace fs = std::filesystem;

namespace {

enum class Format { Unknown, Exr, Png, Jpeg, Hdr };

const char* formatName(Format f) {
    switch (f) {
        case Format::Exr:
            return "OpenEXR";
        case Format::Png:
            return "PNG";
        case Format::Jpeg:
            return "JPEG";
        case Format::Hdr:
            return "Radiance HDR";
        default:
            return "unknown";
    }
}

Format formatFromContent(const std::vector<unsigned char>& head) {
    auto starts = [&](std::initializer_list<unsigned char> magic) {
        return head.size() >= magic.size() && std::equal(magic.begin(), magic.end(), head.begin());
    };
    if (starts({0x76, 0x2f, 0x31, 0x01})) return Format::Exr;
    if (starts({0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'})) return Format::Png;
    if (starts({0xff, 0xd8, 0xff})) return Format::Jpeg;
    if (starts({'#', '?'})) return Format::Hdr;
    return Format::Unknown;
}

Format formatFromExtension(const fs::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".exr") return Format::Exr;
    if (ext == ".png") return Format::Png;
    if (ext == ".jpg" || ext == ".jpeg") return Format::Jpeg;
    if (ext == ".hdr" || ext == ".rgbe" || ext == ".pic") return Format::Hdr;
    return Format::Unknown;
}

std::vector<unsigned char> readAll(const fs::path& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) fail(path.string(), "no such file");
    if (fs::is_directory(path, ec)) fail(path.string(), "is a folder, not an image file");
    return readFileBytes(path);
}

std::string exrMessage(const std::exception& e) {
    std::string m = e.what();
    std::replace(m.begin(), m.end(), '\n', ' ');
    return m;
}

// OpenEXR through the general InputFile, which also reads tiled files scanline by scanline.
// The resource policy for images (docs/limits.md): at most pixelBudget() pixels, and no more than the
// file's size can hold at the densest its format allows, so a header that claims a huge image from a few
// bytes is refused before anything is allocated.
void checkPixels(const fs::path& path, std::int64_t w, std::int64_t h, std::size_t fileBytes,
                 std::int64_t pixelsPerByte, const char* what) {
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    if (w <= 0 || h <= 0) fail(path.string(), std::string(what) + " has no pixels (" + size + ")");
    const std::int64_t budget = pixelBudget();
    if (w > budget || h > budget || w * h > budget)
        fail(path.string(), std::string(what) + " of " + size + " is beyond the pixel budget of " +
                                std::to_string(budget) + " (ARLIGHT_MAX_PIXELS)");
    if (w * h > pixelsPerByte * (static_cast<std::int64_t>(fileBytes) + 1024))
        fail(path.string(), std::string(what) + " claims " + size + " pixels but the file holds only " +
                                std::to_string(fileBytes) + " bytes (corrupt or truncated)");
}

// The densest each format can be: deflate expands at most 1032:1 and a PNG pixel can be 1 bit; a Radiance
// run of 127 takes 2 bytes per channel; JPEG's end-of-band runs and OpenEXR's compressors are bounded
// generously.
constexpr std::int64_t PNG_PIXELS_PER_BYTE = 8300, JPEG_PIXELS_PER_BYTE = 16384, HDR_PIXELS_PER_BYTE = 32,
                       EXR_PIXELS_PER_BYTE = 4096;

ImageRGBA readExr(const fs::path& path, ImageInfo& info) {
    std::error_code ec;
    const std::size_t fileBytes = static_cast<std::size_t>(fs::file_size(path, ec));
    try {
        Imf::InputFile file(path.c_str());
        const Imath::Box2i dw = file.header().dataWindow();
        const Imath::Box2i disp = file.header().displayWindow();
        const Imf::ChannelList& channels = file.header().channels();
        const bool hasRgb =
            channels.findChannel("R") && channels.findChannel("G") && channels.findChannel("B");
        const bool hasY = channels.findChannel("Y") != nullptr;
        if (!hasRgb && !hasY) fail(path.string(), "OpenEXR file has neither R,G,B nor Y channels");
        info.hadAlpha = channels.findChannel("A") != nullptr;

        const std::int64_t w = std::int64_t(dw.max.x) - dw.min.x + 1,
                           h = std::int64_t(dw.max.y) - dw.min.y + 1;
        checkPixels(path, w, h, fileBytes, EXR_PIXELS_PER_BYTE, "OpenEXR data window");
        checkPixels(path, std::int64_t(disp.max.x) - disp.min.x + 1,
                    std::int64_t(disp.max.y) - disp.min.y + 1, fileBytes, EXR_PIXELS_PER_BYTE,
                    "OpenEXR display window");
        std::vector<float> rgba(static_cast<std::size_t>(w * h * 4), 0.0f);
        Imf::FrameBuffer fb;
        const std::size_t xs = 4 * sizeof(float), ys = xs * static_cast<std::size_t>(w);
        auto slice = [&](int c, double fill) {
            return Imf::Slice::Make(Imf::FLOAT, rgba.data() + c, dw, xs, ys, 1, 1, fill);
        };
        if (hasRgb) {
            fb.insert("R", slice(0, 0.0));
            fb.insert("G", slice(1, 0.0));
            fb.insert("B", slice(2, 0.0));
        } else {
            fb.insert("Y", slice(0, 0.0));
        }
        fb.insert("A", slice(3, 1.0));
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        if (!hasRgb)
            for (std::size_t i = 0; i < rgba.size(); i += 4) rgba[i + 1] = rgba[i + 2] = rgba[i];

        // Place the data window inside the display window.
        const int W = disp.max.x - disp.min.x + 1, H = disp.max.y - disp.min.y + 1;
        ImageRGBA img(W, H, glm::vec4(0.0f));
        for (int y = 0; y < H; ++y) {
            const std::int64_t sy = std::int64_t(y) + disp.min.y - dw.min.y;
            if (sy < 0 || sy >= h) continue;
            for (int x = 0; x < W; ++x) {
                const std::int64_t sx = std::int64_t(x) + disp.min.x - dw.min.x;
                if (sx < 0 || sx >= w) continue;
                const float* p = &rgba[static_cast<std::size_t>((sy * w + sx) * 4)];
                img.at(x, y) = {p[0], p[1], p[2], p[3]};
            }
        }
        return img;
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        fail(path.string(), "cannot read OpenEXR: " + exrMessage(e));
    }
}

// stb's Radiance decoder trusts the run-length data: a literal run of 0 never advances (it spins forever),
// and a file that ends early is filled with zeros. This pass walks the scanlines the way the decoder will
// and refuses such data first: it follows the new-style RLE scanlines (2, 2, width) and stops at the first
// flat one, whose reads are bounded.
void checkHdrData(const fs::path& path, const std::vector<unsigned char>& bytes, int width, int height) {
    // The pixel data starts after the blank line that ends the header and the resolution line.
    std::size_t pos = 0;
    const auto nextLine = [&] {
        const std::size_t start = pos;
        while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
        if (pos < bytes.size()) ++pos;
        return pos - start;
    };
    while (pos < bytes.size() && nextLine() > 1) {
    }
    nextLine();  // the resolution
    if (bytes.size() - pos < 4)
        fail(path.string(), "Radiance HDR has no pixel data (the file ends after its header)");
    if (width < 8 || width >= 32768) return;  // scanlines the decoder reads flat
    for (int y = 0; y < height; ++y) {
        if (bytes.size() - pos < 4)
            fail(path.string(), "Radiance HDR is truncated at scanline " + std::to_string(y));
        const unsigned char* h = &bytes[pos];
        if (h[0] != 2 || h[1] != 2 || (h[2] & 0x80)) return;  // flat from here on
        pos += 4;
        for (int k = 0; k < 4; ++k)
            for (int x = 0; x < width;) {
                if (pos >= bytes.size())
                    fail(path.string(), "Radiance HDR is truncated at scanline " + std::to_string(y));
                int count = bytes[pos++];
                const bool run = count > 128;
                if (run) count -= 128;
                if (count == 0 || count > width - x)
                    fail(path.string(),
                         "Radiance HDR has bad run-length data at scanline " + std::to_string(y));
                pos += run ? 1 : static_cast<std::size_t>(count);
                x += count;
            }
    }
}

// The header checks of an image stb decodes (size, budget, what the bytes can hold, HDR runs); gives its
// size and channel count.
void checkStbImage(const fs::path& path, const std::vector<unsigned char>& bytes, Format format, int& w,
                   int& h, int& comp) {
    if (!stbi_info_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &comp))
        fail(path.string(), std::string("cannot read ") + formatName(format) + ": " + stbi_failure_reason());
    checkPixels(path, w, h, bytes.size(),
                format == Format::Hdr    ? HDR_PIXELS_PER_BYTE
                : format == Format::Jpeg ? JPEG_PIXELS_PER_BYTE
                                         : PNG_PIXELS_PER_BYTE,
                formatName(format));
    if (format == Format::Hdr) checkHdrData(path, bytes, w, h);
}

ImageRGBA readStb(const fs::path& path, const std::vector<unsigned char>& bytes, Format format,
                  ImageInfo& info) {
    const int len = static_cast<int>(bytes.size());
    int w = 0, h = 0, comp = 0;
    checkStbImage(path, bytes, format, w, h, comp);
    info.hadAlpha = comp == 2 || comp == 4;
    ImageRGBA img(w, h);
    auto fill = [&](auto* data, auto decode) {
        if (!data)
            fail(path.string(),
                 std::string("cannot decode ") + formatName(format) + ": " + stbi_failure_reason());
        for (std::size_t i = 0; i < img.size(); ++i) {
            img.data()[i] = {decode(data[4 * i + 0]), decode(data[4 * i + 1]), decode(data[4 * i + 2]), 0.0f};
            img.data()[i].a = static_cast<float>(data[4 * i + 3]);
        }
        stbi_image_free(data);
    };
    if (format == Format::Hdr) {
        float* data = stbi_loadf_from_memory(bytes.data(), len, &w, &h, &comp, 4);
        fill(data, [](float v) { return v; });
    } else if (stbi_is_16_bit_from_memory(bytes.data(), len)) {
        stbi_us* data = stbi_load_16_from_memory(bytes.data(), len, &w, &h, &comp, 4);
        fill(data, [](stbi_us v) { return srgbToLinear(static_cast<float>(v) / 65535.0f); });
        for (auto& p : img.pixels()) p.a /= 65535.0f;
    } else {
        stbi_uc* data = stbi_load_from_memory(bytes.data(), len, &w, &h, &comp, 4);
        fill(data, [](stbi_uc v) { return srgb8ToLinear(v); });
        for (auto& p : img.pixels()) p.a /= 255.0f;
    }
    return img;
}

}  // namespace

void checkImageBytes(const std::string& name, const std::vector<unsigned char>& bytes) {
    const Format format = formatFromContent(bytes);
    if (format == Format::Unknown || format == Format::Exr)
        fail(name, "not an image arlight decodes in a model (PNG, JPEG or Radiance HDR)");
    int w = 0, h = 0, comp = 0;
    checkStbImage(name, bytes, format, w, h, comp);
}

std::int64_t pixelBudget() {
    if (const char* env = std::getenv("ARLIGHT_MAX_PIXELS"); env && *env) {
        char* end = nullptr;
        const long long v = std::strtoll(env, &end, 10);
        if (end != env && *end == '\0' && v > 0) return v;
        throw Error(std::string("ARLIGHT_MAX_PIXELS: expected a positive number of pixels, got '") + env +
                    "'");
    }
    return std::int64_t(16384) * 16384;
}

std::size_t sanitizeTexels(ImageRGBA& image) {
    // (Beyond MAX_TEXEL, sums over an image - SH projection, metering - overflow a float to infinity.)
    std::size_t count = 0;
    for (auto& p : image.pixels()) {
        bool bad = false;
        for (int c = 0; c < 4; ++c) {
            if (!std::isfinite(p[c]) || p[c] < 0.0f || p[c] > MAX_TEXEL) {
                p[c] = 0.0f;
                bad = true;
            }
        }
        count += bad ? 1 : 0;
    }
    return count;
}

ImageRGBA readImage(const fs::path& path, ImageInfo* infoOut) {
    ImageInfo info;
    const std::vector<unsigned char> bytes = readAll(path);
    const Format content = formatFromContent(bytes);
    const Format ext = formatFromExtension(path);
    if (content == Format::Unknown) {
        fail(path.string(), ext == Format::Unknown ? "not a recognised image file (EXR, HDR, PNG or JPEG)"
                                                   : std::string("not a valid ") + formatName(ext) + " file");
    }
    if (ext != Format::Unknown && ext != content)
        fail(path.string(), std::string("not a valid ") + formatName(ext) + " file (its content is " +
                                formatName(content) + ")");
    ImageRGBA img = content == Format::Exr ? readExr(path, info) : readStb(path, bytes, content, info);
    info.clampedTexels = sanitizeTexels(img);
    if (info.clampedTexels > 0)
        log::warn(path.string() + ": " + std::to_string(info.clampedTexels) +
                  " texels were NaN, infinite, negative or above 1e20 and were set to 0");
    if (infoOut) *infoOut = info;
    return img;
}

std::vector<unsigned char> encodeSrgb8(const ImageRGBA& image) {
    std::vector<unsigned char> out(image.size() * 4);
    const std::int64_t w = image.width();
    parallelFor(image.height(), [&](std::int64_t y) {
        for (std::size_t i = static_cast<std::size_t>(y * w); i < static_cast<std::size_t>((y + 1) * w);
             ++i) {
            const glm::vec4& p = image.data()[i];
            out[4 * i + 0] = linearToSrgb8(p.r);
            out[4 * i + 1] = linearToSrgb8(p.g);
            out[4 * i + 2] = linearToSrgb8(p.b);
            out[4 * i + 3] = static_cast<unsigned char>(std::clamp(std::lround(p.a * 255.0f), 0L, 255L));
        }
    });
    return out;
}

void writePngRgba8(const fs::path& path, int w, int h, const std::vector<unsigned char>& rgba) {
    if (w < 1 || h < 1 || rgba.size() != static_cast<std::size_t>(w) * h * 4)
        fail(path.string(), "PNG data does not match its size");
    std::vector<unsigned char> png;
    auto append = [](void* ctx, void* data, int size) {
        auto* v = static_cast<std::vector<unsigned char>*>(ctx);
        v->insert(v->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
    };
    if (!stbi_write_png_to_func(append, &png, w, h, 4, rgba.data(), w * 4))
        fail(path.string(), "PNG encoding failed");
    writeFileAtomically(path, png);
}

void writeImage(const fs::path& path, const ImageRGBA& image, ExrPixelType exrType) {
    if (image.empty()) fail(path.string(), "cannot write an empty image");
    const Format format = formatFromExtension(path);
    const int w = image.width(), h = image.height();
    auto appendBytes = [](void* ctx, void* data, int size) {
        auto* v = static_cast<std::vector<unsigned char>*>(ctx);
        v->insert(v->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
    };
    switch (format) {
        case Format::Png:
            writePngRgba8(path, w, h, encodeSrgb8(image));
            return;
        case Format::Hdr: {
            std::vector<float> rgb(image.size() * 3);
            for (std::size_t i = 0; i < image.size(); ++i)
                for (int c = 0; c < 3; ++c)
                    rgb[3 * i + static_cast<std::size_t>(c)] = std::max(0.0f, image.data()[i][c]);
            std::vector<unsigned char> hdr;
            if (!stbi_write_hdr_to_func(appendBytes, &hdr, w, h, 3, rgb.data()))
                fail(path.string(), "HDR encoding failed");
            writeFileAtomically(path, hdr);
            return;
        }
        case Format::Exr: {
            const ExrLayer layer{"", &image, {"R", "G", "B", "A"}, exrType};
            writeExrLayers(path, std::span<const ExrLayer>(&layer, 1));
            return;
        }
        default:
            fail(path.string(), "unknown output image format (use .png, .exr or .hdr)");
    }
}

void writeExrLayers(const fs::path& path, std::span<const ExrLayer> layers) {
    if (layers.empty() || !layers[0].image || layers[0].image->empty())
        fail(path.string(), "cannot write an empty image");
    const int w = layers[0].image->width(), h = layers[0].image->height();
    for (const ExrLayer& l : layers) {
        if (!l.image || l.image->width() != w || l.image->height() != h)
            fail(path.string(),
                 "layer '" + l.name + "' is not " + std::to_string(w) + "x" + std::to_string(h));
        if (l.channels.empty() || l.channels.size() > 4)
            fail(path.string(), "layer '" + l.name + "' needs 1 to 4 channels");
    }
    writeFileAtomically(path, [&](const fs::path& tmp) {
        try {
            Imf::Header header(w, h);
            header.compression() = Imf::ZIP_COMPRESSION;
            Imf::FrameBuffer fb;
            // One plane per channel, in the type the file stores (the output file takes half slices for
            // half channels).
            std::vector<std::vector<half>> halves;
            std::vector<std::vector<float>> floats;
            halves.reserve(16), floats.reserve(16);
            for (const ExrLayer& l : layers)
                for (std::size_t c = 0; c < l.channels.size(); ++c) {
                    const std::string name = l.name.empty() ? l.channels[c] : l.name + "." + l.channels[c];
                    if (header.channels().findChannel(name))
                        fail(path.string(), "channel '" + name + "' given twice");
                    const std::size_t n = l.image->size();
                    char* base = nullptr;
                    std::size_t xs = 0;
                    if (l.type == ExrPixelType::Half) {
                        std::vector<half>& plane = halves.emplace_back(n);
                        for (std::size_t i = 0; i < n; ++i)
                            plane[i] = half(l.image->data()[i][static_cast<int>(c)]);
                        base = reinterpret_cast<char*>(plane.data()), xs = sizeof(half);
                    } else {
                        std::vector<float>& plane = floats.emplace_back(n);
                        for (std::size_t i = 0; i < n; ++i)
                            plane[i] = l.image->data()[i][static_cast<int>(c)];
                        base = reinterpret_cast<char*>(plane.data()), xs = sizeof(float);
                    }
                    const Imf::PixelType type = l.type == ExrPixelType::Half ? Imf::HALF : Imf::FLOAT;
                    header.channels().insert(name, Imf::Channel(type));
                    fb.insert(name, Imf::Slice(type, base, xs, xs * static_cast<std::size_t>(w)));
                }
            Imf::OutputFile file(tmp.c_str(), header);
            file.setFrameBuffer(fb);
            file.writePixels(h);
        } catch (const Error&) {
            throw;
        } catch (const std::exception& e) {
            fail(path.string(), "cannot write OpenEXR: " + exrMessage(e));
        }
    });
}

}  // namespace arlight::io
