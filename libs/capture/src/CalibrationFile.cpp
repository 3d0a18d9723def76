// Reading OpenCV calibration files without OpenCV's parser: cv::FileStorage is not hardened (fuzzing found a
// 30-byte YAML file that hangs it, binary keys that throw std::length_error out of it, and matrix headers it
// allocates before reading). YAML goes to yaml-cpp and XML to tinyxml2, both fuzzed upstream (OSS-Fuzz);
// what they see is bounded first (checkText). Writing stays with OpenCV (writeCalibration).
#include <tinyxml2.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "arlight/capture/Calibration.h"
#include "arlight/core/Error.h"

namespace arlight::capture {
namespace fs = std::filesystem;

namespace {

// What a calibration file can be: at most 1 MiB of UTF-8 text with no control characters but tabs and line
// ends, lines of at most 4096 bytes, and at most 32 open brackets ([ and {) at once. The last two bound
// how deep a parser can recurse (yaml-cpp 0.7 has no depth limit of its own; tinyxml2 has one).
std::string checkedText(const fs::path& path) {
    constexpr std::uintmax_t MAX_BYTES = 1 << 20;
    constexpr std::size_t MAX_LINE = 4096;
    constexpr int MAX_DEPTH = 32;
    std::error_code ec;
    if (fs::is_directory(path, ec)) fail(path.string(), "is a folder, not a calibration file");
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) fail(path.string(), "cannot open: no such file");
    if (size > MAX_BYTES) fail(path.string(), "is larger than a calibration can be (1 MiB)");
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path.string(), "cannot open for reading");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::size_t lineStart = 0;
    int depth = 0;
    for (std::size_t i = 0; i < text.size();) {
        const auto c = static_cast<unsigned char>(text[i]);
        // The UTF-8 sequence's length from its first byte (0: not a first byte), then its continuation bytes.
        const std::size_t n = c < 0x80             ? 1
                              : (c & 0xe0) == 0xc0 ? 2
                              : (c & 0xf0) == 0xe0 ? 3
                              : (c & 0xf8) == 0xf0 ? 4
                                                   : 0;
        bool ok =
            n > 0 && i + n <= text.size() && (c >= 0x20 || c == '\t' || c == '\n' || c == '\r') && c != 0x7f;
        for (std::size_t k = 1; ok && k < n; ++k)
            ok = (static_cast<unsigned char>(text[i + k]) & 0xc0) == 0x80;
        if (!ok) fail(path.string(), "is not a text file (byte " + std::to_string(i) + "): not YAML or XML");
        if (i - lineStart >= MAX_LINE)
            fail(path.string(), "has a line longer than " + std::to_string(MAX_LINE) + " bytes");
        if (c == '\n') lineStart = i + 1;
        depth += c == '[' || c == '{' ? 1 : c == ']' || c == '}' ? -1 : 0;
        if (depth > MAX_DEPTH)
            fail(path.string(), "nests more than " + std::to_string(MAX_DEPTH) + " brackets deep");
        i += n;
    }
    return text;
}

// The fields of a calibration as a file gives them, before their values are checked.
struct Fields {
    std::vector<double> cameraMatrix, distortion;
    int cameraRows = 0;
    std::optional<int> width, height;
};

// An opencv-matrix's claimed size must be at most `maxElements` and match its data.
void checkMatrixSize(const fs::path& path, const std::string& key, long long rows, long long cols,
                     std::size_t data, std::size_t maxElements) {
    if (rows < 1 || cols < 1 || rows * cols > static_cast<long long>(maxElements) ||
        static_cast<std::size_t>(rows * cols) != data)
        fail(path.string(), key + " must be an opencv-matrix of at most " + std::to_string(maxElements) +
                                " numbers (rows x cols of them in data)");
}

// A number of an opencv-matrix; OpenCV writes the non-finite ones as .Nan, .Inf and -.Inf (YAML says .nan).
double yamlNumber(const YAML::Node& v, const fs::path& path, const std::string& what) {
    if (!v.IsScalar()) fail(path.string(), what + " is not a number");
    std::string s = v.Scalar();
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    if (s == ".nan") return std::nan("");
    if (s == ".inf" || s == "+.inf" || s == "-.inf") return s[0] == '-' ? -HUGE_VAL : HUGE_VAL;
    try {
        return v.as<double>();
    } catch (const YAML::Exception&) {
        fail(path.string(), what + " is not a number");
    }
}

std::vector<double> yamlMatrix(const YAML::Node& root, const fs::path& path, const std::string& key,
                               std::size_t maxElements, int* rows = nullptr) {
    const YAML::Node m = root[key];
    if (!m) return {};
    if (!m.IsMap() || !m["rows"] || !m["cols"] || !m["data"] || !m["data"].IsSequence())
        fail(path.string(), key + " must be an opencv-matrix (rows, cols, dt, data)");
    const long long r = m["rows"].as<int>(), c = m["cols"].as<int>();
    checkMatrixSize(path, key, r, c, m["data"].size(), maxElements);
    std::vector<double> values;
    for (const YAML::Node& v : m["data"])
        values.push_back(yamlNumber(v, path, key + " entry " + std::to_string(values.size())));
    if (rows) *rows = static_cast<int>(r);
    return values;
}

Fields readYaml(std::string text, const fs::path& path) {
    // OpenCV writes "%YAML:1.0", which is not YAML's "%YAML 1.0" directive: it is dropped.
    if (text.rfind("%YAML:", 0) == 0) text.erase(0, text.find('\n'));
    Fields f;
    try {
        const YAML::Node root = YAML::Load(text);
        if (!root.IsMap()) fail(path.string(), "is not a YAML map of calibration values");
        f.cameraMatrix = yamlMatrix(root, path, "camera_matrix", 9, &f.cameraRows);
        f.distortion = yamlMatrix(root, path, "distortion_coefficients", 14);
        if (root["image_width"]) f.width = root["image_width"].as<int>();
        if (root["image_height"]) f.height = root["image_height"].as<int>();
    } catch (const YAML::Exception& e) {
        fail(path.string(),
             "is not a valid calibration (YAML line " + std::to_string(e.mark.line + 1) + ": " + e.msg + ")");
    }
    return f;
}

// Whitespace-separated numbers, all of the text.
std::optional<std::vector<double>> numbers(const char* text) {
    std::vector<double> out;
    const std::string s = text ? text : "";
    for (std::size_t i = s.find_first_not_of(" \t\r\n"); i != std::string::npos;
         i = s.find_first_not_of(" \t\r\n", i)) {
        double v = 0;
        const auto [end, ec] = std::from_chars(s.data() + i, s.data() + s.size(), v);
        if (ec != std::errc() ||
            (end != s.data() + s.size() && !std::isspace(static_cast<unsigned char>(*end))))
            return std::nullopt;
        out.push_back(v);
        i = static_cast<std::size_t>(end - s.data());
    }
    return out;
}

std::optional<int> xmlInt(const tinyxml2::XMLElement* parent, const char* name, const fs::path& path) {
    const tinyxml2::XMLElement* e = parent->FirstChildElement(name);
    if (!e) return std::nullopt;
    int v = 0;
    if (e->QueryIntText(&v) != tinyxml2::XML_SUCCESS)
        fail(path.string(), std::string(name) + " is not an integer");
    return v;
}

std::vector<double> xmlMatrix(const tinyxml2::XMLElement* root, const fs::path& path, const std::string& key,
                              std::size_t maxElements, int* rows = nullptr) {
    const tinyxml2::XMLElement* m = root->FirstChildElement(key.c_str());
    if (!m) return {};
    const std::optional<int> r = xmlInt(m, "rows", path), c = xmlInt(m, "cols", path);
    const tinyxml2::XMLElement* data = m->FirstChildElement("data");
    const std::optional<std::vector<double>> values = data ? numbers(data->GetText()) : std::nullopt;
    if (!r || !c || !values) fail(path.string(), key + " must be an opencv-matrix (rows, cols, dt, data)");
    checkMatrixSize(path, key, *r, *c, values->size(), maxElements);
    if (rows) *rows = *r;
    return *values;
}

Fields readXml(const std::string& text, const fs::path& path) {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
        fail(path.string(), std::string("is not valid XML (") + doc.ErrorStr() + ")");
    const tinyxml2::XMLElement* root = doc.FirstChildElement("opencv_storage");
    if (!root) fail(path.string(), "has no <opencv_storage> element (not an OpenCV calibration)");
    Fields f;
    f.cameraMatrix = xmlMatrix(root, path, "camera_matrix", 9, &f.cameraRows);
    f.distortion = xmlMatrix(root, path, "distortion_coefficients", 14);
    f.width = xmlInt(root, "image_width", path);
    f.height = xmlInt(root, "image_height", path);
    return f;
}

}  // namespace

Calibration readCalibration(const fs::path& path) {
    const std::string text = checkedText(path);
    const std::size_t first = text.find_first_not_of(" \t\r\n");
    const Fields f =
        first != std::string::npos && text[first] == '<' ? readXml(text, path) : readYaml(text, path);
    if (f.cameraMatrix.empty()) fail(path.string(), "has no camera_matrix");
    if (f.cameraRows != 3 || f.cameraMatrix.size() != 9) fail(path.string(), "camera_matrix must be 3 x 3");
    Calibration c;
    const std::vector<double>& k = f.cameraMatrix;
    c.fx = k[0], c.fy = k[4], c.cx = k[2], c.cy = k[5];
    if (!(c.fx > 0.0) || !(c.fy > 0.0) || !std::isfinite(c.fx) || !std::isfinite(c.fy) ||
        !std::isfinite(c.cx) || !std::isfinite(c.cy))
        fail(path.string(),
             "camera_matrix needs positive, finite focal lengths and a finite principal point");
    if (!f.width || !f.height || *f.width < 1 || *f.height < 1)
        fail(path.string(), "needs image_width and image_height");
    c.width = *f.width, c.height = *f.height;
    if (!f.distortion.empty()) {
        const std::size_t n = f.distortion.size();
        if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
            fail(path.string(), "distortion_coefficients must hold 4, 5, 8, 12 or 14 numbers");
        for (std::size_t i = 0; i < n; ++i)
            if (!std::isfinite(f.distortion[i]))
                fail(path.string(),
                     "distortion coefficient " + std::to_string(i) + " is not a finite number");
        c.distortion = f.distortion;
    }
    return c;
}

}  // namespace arlight::capture
