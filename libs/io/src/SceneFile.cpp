#include "arlight/io/SceneFile.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "arlight/core/Error.h"

namespace arlight::io {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

class Reader {
  public:
    Reader(std::string origin, fs::path base) : mOrigin(std::move(origin)), mBase(std::move(base)) {}

    [[noreturn]] void error(const std::string& key, const std::string& what) const {
        fail(mOrigin, "key '" + key + "' " + what);
    }

    // Checks that `obj` has only the listed keys.
    void allowOnly(const json& obj, const std::string& prefix,
                   std::initializer_list<const char*> keys) const {
        if (!obj.is_object()) error(prefix.empty() ? "(top level)" : prefix, "must be an object");
        std::set<std::string> allowed(keys.begin(), keys.end());
        for (auto it = obj.begin(); it != obj.end(); ++it)
            if (!allowed.count(it.key())) fail(mOrigin, "unknown key '" + join(prefix, it.key()) + "'");
    }
    static std::string join(const std::string& p, const std::string& k) {
        return p.empty() ? k : p + "." + k;
    }

    void number(const json& o, const std::string& p, const char* k, float& out, float lo, float hi) const {
        if (!o.contains(k)) return;
        const json& v = o.at(k);
        if (!v.is_number()) error(join(p, k), "must be a number");
        const double d = v.get<double>();
        if (!(d >= lo && d <= hi)) error(join(p, k), "must be between " + fmt(lo) + " and " + fmt(hi));
        out = static_cast<float>(d);
    }
    void integer(const json& o, const std::string& p, const char* k, int& out, int lo, int hi) const {
        if (!o.contains(k)) return;
        const json& v = o.at(k);
        if (!v.is_number_integer()) error(join(p, k), "must be an integer");
        const auto d = v.get<long long>();
        if (d < lo || d > hi)
            error(join(p, k), "must be between " + std::to_string(lo) + " and " + std::to_string(hi));
        out = static_cast<int>(d);
    }
    void boolean(const json& o, const std::string& p, const char* k, bool& out) const {
        if (!o.contains(k)) return;
        if (!o.at(k).is_boolean()) error(join(p, k), "must be true or false");
        out = o.at(k).get<bool>();
    }
    void text(const json& o, const std::string& p, const char* k, std::string& out,
              std::initializer_list<const char*> choices = {}) const {
        if (!o.contains(k)) return;
        if (!o.at(k).is_string()) error(join(p, k), "must be a string");
        out = o.at(k).get<std::string>();
        if (choices.size() == 0) return;
        std::string list;
        for (const char* c : choices) {
            if (out == c) return;
            list += std::string(list.empty() ? "" : ", ") + c;
        }
        error(join(p, k), "must be one of " + list + " (got '" + out + "')");
    }
    void path(const json& o, const std::string& p, const char* k, fs::path& out) const {
        std::string s;
        text(o, p, k, s);
        if (s.empty()) return;
        out = fs::path(s).is_absolute() ? fs::path(s) : mBase / s;
    }
    template <int N, class V>
    void vector(const json& o, const std::string& p, const char* k, V& out) const {
        if (!o.contains(k)) return;
        const json& v = o.at(k);
        if (!v.is_array() || v.size() != N)
            error(join(p, k), "must be an array of " + std::to_string(N) + " numbers");
        for (int i = 0; i < N; ++i) {
            if (!v[static_cast<std::size_t>(i)].is_number())
                error(join(p, k), "must be an array of " + std::to_string(N) + " numbers");
            out[i] = v[static_cast<std::size_t>(i)].get<float>();
        }
    }

  private:
    static std::string fmt(float f) {
        std::ostringstream s;
        s << f;
        return s.str();
    }
    std::string mOrigin;
    fs::path mBase;
};

}  // namespace

SceneDesc parseScene(const std::string& textIn, const std::string& origin, const fs::path& base) {
    json j;
    try {
        j = json::parse(textIn);
    } catch (const json::parse_error& e) {
        std::string m = e.what();
        fail(origin, "not valid JSON: " + m.substr(m.find(']') + 2));
    }
    const Reader r(origin, base);
    SceneDesc s;
    r.allowOnly(j, "",
                {"environment", "model", "material", "camera", "output", "sh", "specular", "ao", "animation",
                 "post", "shadows", "ground", "background"});
    if (j.contains("background")) {
        const json& b = j["background"];
        r.allowOnly(b, "background", {"file", "intrinsics", "match", "matchHalfLife", "board"});
        r.path(b, "background", "file", s.background.file);
        r.path(b, "background", "intrinsics", s.background.intrinsics);
        r.text(b, "background", "match", s.background.match, {"off", "auto"});
        r.number(b, "background", "matchHalfLife", s.background.matchHalfLife, 1e-3f, 1e4f);
        if (b.contains("board")) {
            const json& o = b["board"];
            SceneDesc::Background::Board& board = s.background.board;
            r.allowOnly(o, "background.board", {"chessboard", "square", "aruco", "markerLength", "charuco"});
            r.text(o, "background.board", "chessboard", board.chessboard);
            r.text(o, "background.board", "aruco", board.aruco);
            r.text(o, "background.board", "charuco", board.charuco);
            r.number(o, "background.board", "square", board.square, 1e-6f, 1e3f);
            r.number(o, "background.board", "markerLength", board.markerLength, 1e-6f, 1e3f);
            if (!board.charuco.empty() && !board.chessboard.empty())
                r.error("background.board", "has both 'chessboard' and 'charuco'");
            if (!board.charuco.empty() && !(board.square > 0.0f && board.markerLength > 0.0f))
                r.error("background.board", "needs 'square' and 'markerLength' with a ChArUco board");
            if (board.charuco.empty() && board.chessboard.empty() == board.aruco.empty())
                r.error("background.board",
                        "needs either 'chessboard' (with 'square'), 'aruco' (with 'markerLength') or "
                        "'charuco' (with both)");
            if (!board.chessboard.empty() && !(board.square > 0.0f))
                r.error("background.board.square", "is needed with a chessboard");
            if (board.charuco.empty() && !board.aruco.empty() && !(board.markerLength > 0.0f))
                r.error("background.board.markerLength", "is needed with an ArUco marker");
        }
    }
    if (j.contains("environment")) {
        const json& e = j["environment"];
        r.allowOnly(e, "environment",
                    {"file", "projection", "rotation", "intensity", "lights", "sequence", "video", "ball",
                     "smoothing"});
        r.text(e, "environment", "sequence", s.environment.sequence);
        if (!s.environment.sequence.empty() && !std::filesystem::path(s.environment.sequence).is_absolute())
            s.environment.sequence = (base / s.environment.sequence).string();
        r.path(e, "environment", "video", s.environment.video);
        if (e.contains("ball")) {
            const json& b = e.at("ball");
            if (b.is_array()) {
                glm::vec3 c(0.0f);
                r.vector<3>(e, "environment", "ball", c);
                s.environment.ball =
                    std::to_string(c.x) + "," + std::to_string(c.y) + "," + std::to_string(c.z);
            } else {
                r.text(e, "environment", "ball", s.environment.ball, {"detect"});
            }
        }
        r.number(e, "environment", "smoothing", s.environment.smoothing, 0.0f, 1e4f);
        r.path(e, "environment", "file", s.environment.file);
        r.text(e, "environment", "projection", s.environment.projection,
               {"auto", "latlong", "mirrorball", "angular", "hcross", "vcross", "cross"});
        r.number(e, "environment", "rotation", s.environment.rotationDegrees, -3600.0f, 3600.0f);
        r.number(e, "environment", "intensity", s.environment.intensity, 0.0f, 1e6f);
        if (e.contains("lights")) {
            // "off", "auto" or a count (a number or its text).
            const json& v = e.at("lights");
            if (v.is_number_integer()) {
                int n = 0;
                r.integer(e, "environment", "lights", n, 0, 64);
                s.environment.lights = std::to_string(n);
            } else {
                r.text(e, "environment", "lights", s.environment.lights);
                const std::string& t = s.environment.lights;
                if (t != "off" && t != "auto" &&
                    (t.empty() || t.find_first_not_of("0123456789") != std::string::npos || t.size() > 2))
                    r.error("environment.lights", "must be off, auto or a light count (got '" + t + "')");
            }
        }
    }
    if (j.contains("model")) {
        const json& m = j["model"];
        r.allowOnly(m, "model", {"file", "position", "rotation", "scale", "fit"});
        r.path(m, "model", "file", s.model.file);
        r.vector<3>(m, "model", "position", s.model.position);
        r.number(m, "model", "rotation", s.model.rotationDegrees, -3600.0f, 3600.0f);
        r.number(m, "model", "scale", s.model.scale, 1e-6f, 1e6f);
        r.boolean(m, "model", "fit", s.model.fit);
    }
    if (j.contains("material")) {
        const json& m = j["material"];
        r.allowOnly(m, "material", {"preset", "baseColor", "metallic", "roughness", "reflectance"});
        s.material.enabled = true;
        r.text(m, "material", "preset", s.material.preset, {"diffuse", "glossy", "mirror", "metal"});
        if (s.material.preset == "diffuse") s.material.reflectance = 0.0f, s.material.roughness = 1.0f;
        if (s.material.preset == "glossy") s.material.roughness = 0.25f;
        if (s.material.preset == "mirror")
            s.material.metallic = 1.0f, s.material.roughness = 0.0f,
            s.material.baseColor = glm::vec4(0.95f, 0.95f, 0.95f, 1.0f);
        if (s.material.preset == "metal")
            s.material.metallic = 1.0f, s.material.roughness = 0.3f,
            s.material.baseColor = glm::vec4(0.95f, 0.64f, 0.54f, 1.0f);
        glm::vec3 rgb(s.material.baseColor);
        r.vector<3>(m, "material", "baseColor", rgb);
        s.material.baseColor = glm::vec4(rgb, 1.0f);
        r.number(m, "material", "metallic", s.material.metallic, 0.0f, 1.0f);
        r.number(m, "material", "roughness", s.material.roughness, 0.0f, 1.0f);
        r.number(m, "material", "reflectance", s.material.reflectance, 0.0f, 1.0f);
    }
    if (j.contains("camera")) {
        const json& c = j["camera"];
        r.allowOnly(c, "camera", {"position", "target", "up", "fov", "yaw", "pitch", "distance"});
        r.vector<3>(c, "camera", "up", s.camera.up);
        if (c.contains("position")) {
            glm::vec3 p(0.0f);
            r.vector<3>(c, "camera", "position", p);
            s.camera.position = p;
        }
        r.vector<3>(c, "camera", "target", s.camera.target);
        r.number(c, "camera", "fov", s.camera.fovDegrees, 1.0f, 179.0f);
        r.number(c, "camera", "yaw", s.camera.yawDegrees, -3600.0f, 3600.0f);
        r.number(c, "camera", "pitch", s.camera.pitchDegrees, -89.0f, 89.0f);
        r.number(c, "camera", "distance", s.camera.distance, 0.0f, 1e6f);
    }
    if (j.contains("output")) {
        const json& o = j["output"];
        r.allowOnly(o, "output", {"width", "height", "samples", "exposure"});
        r.integer(o, "output", "width", s.output.width, 1, 16384);
        r.integer(o, "output", "height", s.output.height, 1, 16384);
        r.integer(o, "output", "samples", s.output.samples, 1, 8);
        if (s.output.samples & (s.output.samples - 1)) r.error("output.samples", "must be 1, 2, 4 or 8");
        r.number(o, "output", "exposure", s.output.exposure, -30.0f, 30.0f);
    }
    if (j.contains("sh")) {
        const json& h = j["sh"];
        r.allowOnly(h, "sh", {"method", "samples", "window"});
        r.text(h, "sh", "method", s.sh.method, {"exact", "uniform"});
        r.integer(h, "sh", "samples", s.sh.samples, 1, 4096);
        if (h.contains("window")) {
            const json& w = h["window"];
            if (w.is_number() && w.get<double>() > 0)
                s.sh.window = std::to_string(w.get<double>());
            else if (w.is_string() && (w == "off" || w == "auto"))
                s.sh.window = w.get<std::string>();
            else
                r.error("sh.window", "must be \"off\", \"auto\" or a positive number");
        }
    }
    if (j.contains("specular")) {
        const json& p = j["specular"];
        r.allowOnly(p, "specular", {"size", "levels", "samples"});
        r.integer(p, "specular", "size", s.specular.size, 1, 2048);
        if (s.specular.size & (s.specular.size - 1)) r.error("specular.size", "must be a power of two");
        r.integer(p, "specular", "levels", s.specular.levels, 1, 12);
        r.integer(p, "specular", "samples", s.specular.samples, 1, 65536);
    }
    if (j.contains("shadows")) {
        const json& h = j["shadows"];
        r.allowOnly(h, "shadows", {"lights", "mapSize", "blockerSamples", "filterSamples"});
        r.integer(h, "shadows", "lights", s.shadows.lights, 0, 4);
        r.integer(h, "shadows", "mapSize", s.shadows.mapSize, 256, 8192);
        r.integer(h, "shadows", "blockerSamples", s.shadows.blockerSamples, 1, 64);
        r.integer(h, "shadows", "filterSamples", s.shadows.filterSamples, 1, 64);
    }
    if (j.contains("ground")) {
        const json& g = j["ground"];
        r.allowOnly(g, "ground",
                    {"enabled", "height", "size", "baseColor", "metallic", "roughness", "reflectance",
                     "catcher", "proxy"});
        r.path(g, "ground", "proxy", s.ground.proxy);
        if (g.contains("catcher")) {
            bool c = false;
            r.boolean(g, "ground", "catcher", c);
            s.ground.catcher = c;
        }
        s.ground.enabled = true;
        r.boolean(g, "ground", "enabled", s.ground.enabled);
        if (g.contains("height") &&
            !(g.at("height").is_string() && g.at("height").get<std::string>() == "auto")) {
            float h = 0.0f;
            if (!g.at("height").is_number()) r.error("ground.height", "must be a number or \"auto\"");
            r.number(g, "ground", "height", h, -1e6f, 1e6f);
            s.ground.height = h;
        }
        r.number(g, "ground", "size", s.ground.size, 0.0f, 1e6f);
        r.vector<3>(g, "ground", "baseColor", s.ground.baseColor);
        r.number(g, "ground", "metallic", s.ground.metallic, 0.0f, 1.0f);
        r.number(g, "ground", "roughness", s.ground.roughness, 0.0f, 1.0f);
        r.number(g, "ground", "reflectance", s.ground.reflectance, 0.0f, 1.0f);
    }
    if (j.contains("ao")) {
        const json& a = j["ao"];
        r.allowOnly(a, "ao",
                    {"enabled", "method", "passes", "shadow", "blend", "side", "opening", "blendBand",
                     "nearDistance", "device"});
        r.boolean(a, "ao", "enabled", s.ao.enabled);
        auto optText = [&](const char* k, std::optional<std::string>& out,
                           std::initializer_list<const char*> choices) {
            if (!a.contains(k)) return;
            std::string v;
            r.text(a, "ao", k, v, choices);
            out = v;
        };
        auto optNumber = [&](const char* k, std::optional<float>& out, float lo, float hi) {
            if (!a.contains(k)) return;
            float v = 0.0f;
            r.number(a, "ao", k, v, lo, hi);
            out = v;
        };
        optText("method", s.ao.method, {"pairs", "tree"});
        if (a.contains("passes")) {
            int v = 0;
            r.integer(a, "ao", "passes", v, 1, 3);
            s.ao.passes = v;
        }
        optText("shadow", s.ao.shadow, {"bunnell", "disc", "triangle"});
        optText("blend", s.ao.blend, {"last", "average", "weighted", "minmax"});
        optText("side", s.ao.side, {"back", "front"});
        optNumber("opening", s.ao.opening, 1.01f, 1e6f);
        optNumber("blendBand", s.ao.blendBand, 0.0f, 10.0f);
        optNumber("nearDistance", s.ao.nearDistance, 0.0f, 1e3f);
        r.text(a, "ao", "device", s.ao.device, {"auto", "gpu", "cpu"});
    }
    if (j.contains("post")) {
        const json& q = j["post"];
        s.post.present = true;
        r.allowOnly(
            q, "post",
            {"enabled", "operator", "key", "white", "exposure", "samples", "bloom", "glare", "adaptation"});
        r.boolean(q, "post", "enabled", s.post.enabled);
        r.text(q, "post", "operator", s.post.op, {"reinhard", "aces", "neutral", "linear"});
        for (const char* k : {"key", "white"}) {
            if (!q.contains(k)) continue;
            const json& v = q[k];
            std::string& out = std::string(k) == "key" ? s.post.key : s.post.white;
            if (v.is_number() && v.get<double>() > 0)
                out = std::to_string(v.get<double>());
            else if (v.is_string() && v == "auto")
                out = "auto";
            else
                r.error(std::string("post.") + k, "must be \"auto\" or a positive number");
        }
        r.text(q, "post", "exposure", s.post.exposure, {"auto", "manual"});
        r.integer(q, "post", "samples", s.post.samples, 0, 4096);
        r.text(q, "post", "bloom", s.post.bloom, {"off", "paper", "modern"});
        r.text(q, "post", "glare", s.post.glare, {"off", "cross", "snow", "sunny"});
        if (q.contains("adaptation")) {
            const json& a = q["adaptation"];
            r.allowOnly(a, "post.adaptation", {"brighten", "darken"});
            r.number(a, "post.adaptation", "brighten", s.post.brighten, 1e-3f, 1e4f);
            r.number(a, "post.adaptation", "darken", s.post.darken, 1e-3f, 1e4f);
        }
    }
    if (j.contains("animation")) {
        const json& a = j["animation"];
        r.allowOnly(a, "animation", {"deform", "amount", "period", "frames", "fps"});
        r.text(a, "animation", "deform", s.animation.deform, {"none", "twist", "bend"});
        r.number(a, "animation", "amount", s.animation.amountDegrees, -720.0f, 720.0f);
        r.number(a, "animation", "period", s.animation.period, 1e-3f, 1e6f);
        r.integer(a, "animation", "frames", s.animation.frames, 1, 100000);
        r.number(a, "animation", "fps", s.animation.fps, 1e-3f, 1e4f);
    }
    return s;
}

SceneDesc readSceneFile(const fs::path& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) fail(path.string(), "no such file");
    std::ifstream in(path);
    if (!in) fail(path.string(), "cannot open for reading");
    std::stringstream ss;
    ss << in.rdbuf();
    return parseScene(ss.str(), path.string(), path.parent_path());
}

}  // namespace arlight::io
