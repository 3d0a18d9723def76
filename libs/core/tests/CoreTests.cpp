#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <vector>

#include "arlight/core/AtomicFile.h"
#include "arlight/core/Color.h"
#include "arlight/core/Error.h"
#include "arlight/core/Image.h"
#include "arlight/core/ImageCompare.h"
#include "arlight/core/Math.h"
#include "arlight/core/Parallel.h"
#include "arlight/core/Settings.h"

namespace fs = std::filesystem;
using namespace arlight;

TEST(Parallel, VisitsEveryIndexOnce) {
    std::vector<std::atomic<int>> hits(10007);
    parallelFor(static_cast<std::int64_t>(hits.size()),
                [&](std::int64_t i) { hits[static_cast<std::size_t>(i)]++; });
    for (auto& h : hits) EXPECT_EQ(h.load(), 1);
}

TEST(Parallel, RethrowsWorkerExceptions) {
    EXPECT_THROW(parallelFor(100,
                             [](std::int64_t i) {
                                 if (i == 77) throw Error("boom");
                             }),
                 Error);
}

TEST(Color, SrgbRoundTripsEvery8BitCode) {
    for (int c = 0; c < 256; ++c) EXPECT_EQ(linearToSrgb8(srgb8ToLinear(static_cast<std::uint8_t>(c))), c);
    EXPECT_NEAR(srgbToLinear(0.5f), 0.214041f, 1e-5f);  // the standard's value at mid-grey code
    EXPECT_EQ(linearToSrgb(std::nanf("")), 0.0f);
    EXPECT_EQ(linearToSrgb(7.0f), 1.0f);
}

TEST(Color, LuminanceOfWhiteIsOne) {
    EXPECT_NEAR(luminance(glm::vec3(1.0f)), 1.0f, 1e-6f);
}

TEST(Math, RotateYQuarterTurn) {
    const glm::vec3 r = rotateY({1, 0, 0}, static_cast<float>(PI / 2));
    EXPECT_NEAR(r.x, 0.0f, 1e-6f);
    EXPECT_NEAR(r.z, -1.0f, 1e-6f);  // right-handed about +Y: +X turns to -Z
}

TEST(Image, StoresRowMajor) {
    ImageRGB img(3, 2, glm::vec3(0));
    img.at(2, 1) = glm::vec3(5);
    EXPECT_EQ(img.data()[5].x, 5.0f);
    EXPECT_THROW(ImageRGB(-1, 2), std::invalid_argument);
}

TEST(AtomicFile, FailedWriterLeavesNothing) {
    const fs::path dir = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "atomic";
    fs::create_directories(dir);
    const fs::path target = dir / "out.bin";
    fs::remove(target);
    EXPECT_THROW(writeFileAtomically(target,
                                     [](const fs::path& tmp) {
                                         std::ofstream(tmp) << "partial";
                                         throw Error("writer failed");
                                     }),
                 Error);
    EXPECT_FALSE(fs::exists(target));
    for (auto& e : fs::directory_iterator(dir)) ADD_FAILURE() << "left behind: " << e.path();
    const unsigned char bytes[] = {1, 2, 3};
    writeFileAtomically(target, bytes);
    EXPECT_EQ(fs::file_size(target), 3u);
    EXPECT_THROW(writeFileAtomically(dir / "no-such-dir" / "x.bin", bytes), Error);
}

TEST(ImageCompare, EqualImagesHaveInfinitePsnr) {
    const ImageRGBA a(8, 4, glm::vec4(0.3f, 0.5f, 0.7f, 1.0f));
    const ImageDifference d = compareImages(a, a);
    EXPECT_TRUE(std::isinf(d.psnr));
    EXPECT_EQ(d.maxAbs, 0.0);
    EXPECT_EQ(d.differingPixels, 0);
}

TEST(ImageCompare, PsnrOfOneChannelOffsetMatchesTheFormula) {
    // Alpha is compared as stored: offsetting it by e in every pixel gives MSE = e^2 / 4 over RGBA.
    ImageRGBA a(16, 16, glm::vec4(0.2f, 0.2f, 0.2f, 0.5f)), b = a;
    for (glm::vec4& p : b.pixels()) p.a = 0.6f;
    const ImageDifference d = compareImages(a, b);
    EXPECT_NEAR(d.psnr, 10.0 * std::log10(4.0 / (0.1 * 0.1)), 1e-4);
    EXPECT_NEAR(d.maxAbs, 0.1, 1e-6);
    EXPECT_EQ(d.differingPixels, 256);
    EXPECT_NEAR(d.meanAbs, 0.025, 1e-6);
}

TEST(ImageCompare, ComparesDisplayEncodedValuesAndMarksTheDifference) {
    // Linear 0.0031308 and 0 differ by 12.92 * 0.0031308 = 0.04045 once encoded; one pixel of 4 differs.
    ImageRGBA a(2, 2, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f)), b = a;
    b.at(1, 0) = glm::vec4(0.0031308f, 0.0f, 0.0f, 1.0f);
    const ImageDifference d = compareImages(a, b);
    EXPECT_NEAR(d.maxAbs, 0.04045, 1e-4);
    EXPECT_EQ(d.differingPixels, 1);
    EXPECT_NEAR(d.picture.at(1, 0).r, 0.4045f, 1e-3f);
    EXPECT_EQ(d.picture.at(0, 0).r, 0.0f);
    // Values above 1 clamp, as a display would.
    ImageRGBA c(1, 1, glm::vec4(1.0f)), e(1, 1, glm::vec4(5.0f, 5.0f, 5.0f, 1.0f));
    EXPECT_TRUE(std::isinf(compareImages(c, e).psnr));
}

TEST(ImageCompare, DifferentSizesAreAnError) {
    EXPECT_THROW(compareImages(ImageRGBA(2, 2), ImageRGBA(2, 3)), Error);
    EXPECT_THROW(compareImages(ImageRGBA(), ImageRGBA()), Error);
}

namespace {
enum class Fruit { Apple, Pear };
struct Inner {
    float halfLife = 0.5f;
};
struct Options {
    bool on = true;
    int count = 2;
    float gain = 1.0f;
    Fruit fruit = Fruit::Apple;
    std::optional<float> key = 0.18f;
    glm::vec3 colour{0.5f};
    Inner inner;
};
const settings::Schema<Options>& optionsSchema() {
    static const settings::Schema<Options> schema = [] {
        settings::Schema<Options> s("Test options.");
        s.boolean("on", &Options::on, "On").control = "switch";
        s.integer("count", &Options::count, 1, 3, "Count");
        s.number("gain", &Options::gain, 0.0, 10.0, "Gain", "x");
        s.choice("fruit", &Options::fruit,
                 std::vector<std::pair<std::string, Fruit>>{{"apple", Fruit::Apple}, {"pear", Fruit::Pear}},
                 "Fruit");
        s.autoNumber("key", &Options::key, 1e-6, 1e6, "Key", "must be \"auto\" or a positive number");
        s.vec3("colour", &Options::colour, "Colour", "", true);
        static settings::Schema<Inner> inner("Inner.");
        inner.number("halfLife", &Inner::halfLife, 0.001, 100.0, "Half-life", "s");
        s.child("inner", &Options::inner, inner);
        return s;
    }();
    return schema;
}
std::string invalid(Options& o, const std::string& key, const std::string& text) {
    try {
        settings::setFromText(optionsSchema().bind(o), key, text);
    } catch (const settings::Invalid& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(Settings, TextSetsEachKindAndDefaultsComeFromTheStruct) {
    Options o;
    const settings::Bound b = optionsSchema().bind(o);
    settings::setFromText(b, "on", "off");
    settings::setFromText(b, "count", "3");
    settings::setFromText(b, "gain", "2.5");
    settings::setFromText(b, "fruit", "pear");
    settings::setFromText(b, "key", "auto");
    settings::setFromText(b, "colour", "0.1,0.2,0.3");
    settings::setFromText(b, "inner.halfLife", "4");
    EXPECT_FALSE(o.on);
    EXPECT_EQ(o.count, 3);
    EXPECT_FLOAT_EQ(o.gain, 2.5f);
    EXPECT_EQ(o.fruit, Fruit::Pear);
    EXPECT_FALSE(o.key.has_value());
    EXPECT_FLOAT_EQ(o.colour.z, 0.3f);
    EXPECT_FLOAT_EQ(o.inner.halfLife, 4.0f);
    EXPECT_EQ(optionsSchema().defaults(),
              (std::vector<std::string>{"true", "2", "1", "apple", "0.18", "[0.5, 0.5, 0.5]"}));
}

TEST(Settings, BadValuesSayWhatIsAccepted) {
    Options o;
    EXPECT_EQ(invalid(o, "on", "maybe"), "expected on or off, got 'maybe'");
    EXPECT_EQ(invalid(o, "count", "4"), "must be between 1 and 3");
    EXPECT_EQ(invalid(o, "count", "2.5"), "must be an integer");
    EXPECT_EQ(invalid(o, "gain", "loud"), "expected a number, got 'loud'");
    EXPECT_EQ(invalid(o, "fruit", "plum"), "must be one of apple, pear (got 'plum')");
    EXPECT_EQ(invalid(o, "key", "-1"), "must be \"auto\" or a positive number");
    EXPECT_EQ(invalid(o, "colour", "1,2"), "expected X,Y,Z, got '1,2'");
    EXPECT_EQ(invalid(o, "nothing", "1"), "is not a setting");
    // Typed values (a scene file's JSON) are checked by type too.
    EXPECT_THROW(optionsSchema().find("gain")->set(&o, settings::Value(std::string("2"))), settings::Invalid);
    EXPECT_THROW(optionsSchema().find("on")->set(&o, settings::Value(1.0)), settings::Invalid);
    EXPECT_EQ(o.count, 2);  // nothing changed by the failures
}

TEST(Settings, ControlsByNameOrKeyPathAndTheGeneratedReference) {
    Options o;
    const std::vector<settings::Section> sections = {{"opts", optionsSchema().bind(o)}};
    void* target = nullptr;
    EXPECT_EQ(settings::findControl(sections, "switch", &target)->name, "on");
    EXPECT_EQ(target, &o);
    EXPECT_EQ(settings::findControl(sections, "opts.inner.halfLife", &target)->name, "halfLife");
    EXPECT_EQ(target, &o.inner);
    EXPECT_EQ(settings::findControl(sections, "opts.nothing", &target), nullptr);
    const std::string md = settings::markdownReference({{"opts", &optionsSchema()}});
    EXPECT_NE(md.find("| `opts.gain` | number | 1 | Gain (x); 0 to 10 |"), std::string::npos) << md;
    EXPECT_NE(md.find("`opts.inner.halfLife`"), std::string::npos);
    EXPECT_NE(md.find("apple \\| pear"), std::string::npos);
}

TEST(AtomicFile, AFolderInTheWayIsNamedAndLeftAlone) {
    const fs::path dir = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "core" / "out.png";
    fs::create_directories(dir);
    const unsigned char bytes[] = {1, 2, 3};
    try {
        writeFileAtomically(dir, std::span<const unsigned char>(bytes));
        FAIL() << "wrote over a folder";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("out.png: cannot write: it is a folder"), std::string::npos)
            << e.what();
    }
    EXPECT_TRUE(fs::is_directory(dir));
    for (const auto& entry : fs::directory_iterator(dir.parent_path()))
        EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

// An output that names an input (the same file, by another spelling, or through a link) is refused; a
// different file, or an input not yet written, by its normalised path.
TEST(AtomicFile, AnOutputThatIsAnInputIsRefused) {
    const fs::path dir = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "core" / "inout";
    fs::create_directories(dir / "sub");
    std::ofstream(dir / "plate.png") << "x";
    std::error_code ec;
    fs::remove(dir / "link.png", ec);
    fs::create_symlink(dir / "plate.png", dir / "link.png");
    const std::vector<fs::path> inputs{dir / "plate.png", {}, dir / "later.exr"};
    auto refused = [&](const fs::path& out) {
        try {
            refuseInputAsOutput(out, inputs);
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("is also an input"), std::string::npos) << e.what();
            return true;
        }
        return false;
    };
    EXPECT_TRUE(refused(dir / "plate.png"));
    EXPECT_TRUE(refused(dir / "sub" / ".." / "." / "plate.png"));
    EXPECT_TRUE(refused(dir / "link.png")) << "a link to the input is the input";
    EXPECT_TRUE(refused(dir / "sub" / ".." / "later.exr")) << "by path when neither exists";
    EXPECT_FALSE(refused(dir / "other.png"));
    EXPECT_FALSE(refused({}));
}
