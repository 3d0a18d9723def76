// Ambient occlusion's settings, declared once (core/Settings.h).
#include "arlight/ao/Occlusion.h"

namespace arlight::ao {

const std::vector<std::pair<std::string, Method>>& methodNames() {
    static const std::vector<std::pair<std::string, Method>> names = {{"pairs", Method::Pairs},
                                                                      {"tree", Method::Tree}};
    return names;
}
const std::vector<std::pair<std::string, ShadowModel>>& shadowModelNames() {
    static const std::vector<std::pair<std::string, ShadowModel>> names = {
        {"bunnell", ShadowModel::Bunnell}, {"disc", ShadowModel::Disc}, {"triangle", ShadowModel::Triangle}};
    return names;
}
const std::vector<std::pair<std::string, PassBlend>>& passBlendNames() {
    static const std::vector<std::pair<std::string, PassBlend>> names = {{"last", PassBlend::Last},
                                                                         {"average", PassBlend::Average},
                                                                         {"weighted", PassBlend::Weighted},
                                                                         {"minmax", PassBlend::MinMax}};
    return names;
}
const std::vector<std::pair<std::string, EmitterSide>>& emitterSideNames() {
    static const std::vector<std::pair<std::string, EmitterSide>> names = {{"back", EmitterSide::Back},
                                                                           {"front", EmitterSide::Front}};
    return names;
}

const settings::Schema<Settings>& settingsSchema() {
    static const settings::Schema<Settings> schema = [] {
        settings::Schema<Settings> s("Dynamic ambient occlusion (Bunnell), docs/ambient-occlusion.md.");
        s.choice("method", &Settings::method, methodNames(), "All pairs O(n^2), or the disc tree O(n log n)")
            .flag = "--ao-method";
        s.integer("passes", &Settings::passes, 1, 3, "Occlusion passes (2: Bunnell's, 3: converged)").flag =
            "--ao-passes";
        s.choice(
             "shadow", &Settings::shadow, shadowModelNames(),
             "Shadow term: the paper's disc, the cosine-weighted disc, or exact triangles near the receiver")
            .flag = "--ao-shadow";
        s.choice("blend", &Settings::blend, passBlendNames(), "Blend of the last two passes").flag =
            "--ao-blend";
        s.choice("side", &Settings::emitterSide, emitterSideNames(),
                 "Which face of an element blocks light (front: open single-sided surfaces)")
            .flag = "--ao-side";
        s.number("opening", &Settings::opening, 1.01, 1e6,
                 "Tree: a node is used whole beyond this many radii")
            .flag = "--ao-opening";
        s.number("blendBand", &Settings::blendBand, 0.0, 10.0, "Tree: parent/children blend band (fraction)");
        s.number("nearDistance", &Settings::nearDistance, 0.0, 1e3,
                 "Triangle: exact form factors within this many disc radii");
        return s;
    }();
    return schema;
}

}  // namespace arlight::ao
