#pragma once
// Dynamic ambient occlusion after Bunnell (GPU Gems 2, ch. 14), done completely: several passes,
// all pairs (O(n^2)) or a disc hierarchy (O(n log n)), Bunnell's disc term or the exact triangle form
// factor near the receiver. CPU reference; GpuOcclusion.h runs the same on the GPU.
//
// Passes: pass 1 is A1(R) = 1 - sum_E S(R, E). Pass k multiplies each emitter's term by that emitter's own
// accessibility from pass k-1: Ak(R) = 1 - sum_E S(R, E) A(k-1)(E), clamped to [0, 1]. The result blends
// the last two passes (PassBlend); docs/ambient-occlusion.md gives the measured errors behind the default.
//
// Tree: a node is used whole when the receiver is farther than `opening` times its radius; closer than
// that it is opened. Between opening * r and opening * r * (1 + blendBand) the node's term and its
// children's are mixed by a smoothstep, so moving geometry never pops when a node switches.

#include <atomic>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "arlight/ao/Interactions.h"
#include "arlight/ao/SurfelTree.h"
#include "arlight/ao/Surfels.h"
#include "arlight/core/Settings.h"

namespace arlight::ao {

enum class Method { Pairs, Tree };
/// Bunnell: the paper's disc term; Disc: the cosine-weighted disc form factor; Triangle: exact triangle
/// form factors near the receiver, the cosine-weighted disc beyond (ShadowTerm.h).
enum class ShadowModel { Bunnell, Disc, Triangle };
enum class PassBlend { Last, Average, Weighted, MinMax };
/// Which face of an emitter blocks light: Back (Bunnell; right for closed meshes, and the default) or
/// Front (for open single-sided surfaces such as a terrain or a ground plane). See ShadowTerm.h.
enum class EmitterSide { Back, Front };

struct Settings {
    Method method = Method::Tree;
    int passes = 2;                              ///< 1, 2 or 3
    ShadowModel shadow = ShadowModel::Triangle;  ///< Triangle: exact form factors near the receiver
    float nearDistance = 2.0f;  ///< Triangle: exact within this many emitter disc radii (blended to 1.5x)
    float opening = 2.0f;       ///< Tree: use a node whole beyond this many of its radii (> 1)
    float blendBand = 0.5f;     ///< Tree: parent/children blend band, fraction of the opening distance
    int leafSize = 8;           ///< Tree: surfels per leaf
    PassBlend blend = PassBlend::Weighted;  ///< 0.4 previous + 0.6 last: the least error measured
    EmitterSide emitterSide = EmitterSide::Back;
    bool operator==(const Settings&) const = default;
};

/// Throws Error naming the bad field unless the settings are valid.
void validate(const Settings& settings);

/// Blends the last two passes' accessibility as `mode` says (previous = pass k-1, last = pass k).
float blendPasses(float previous, float last, PassBlend mode);

/// The names of the methods, shadow models, pass blends and emitter sides, in the order docs list them.
const std::vector<std::pair<std::string, Method>>& methodNames();
const std::vector<std::pair<std::string, ShadowModel>>& shadowModelNames();
const std::vector<std::pair<std::string, PassBlend>>& passBlendNames();
const std::vector<std::pair<std::string, EmitterSide>>& emitterSideNames();

/// The settings above, declared once (core/Settings.h): the scene file's "ao" keys, the flags, the panel.
const settings::Schema<Settings>& settingsSchema();

/// Parses "pairs"/"tree", "bunnell"/"disc"/"triangle", "last"/"average"/"weighted"/"minmax" and
/// "back"/"front"; throws Error.
Method parseMethod(const std::string& text);
ShadowModel parseShadowModel(const std::string& text);
PassBlend parsePassBlend(const std::string& text);
EmitterSide parseEmitterSide(const std::string& text);
const char* toString(Method m);
const char* toString(ShadowModel m);
const char* toString(PassBlend m);
const char* toString(EmitterSide m);

namespace detail {
/// The triangle model's near field of one receiver, geometry only (the same for every pass): the disc
/// terms it replaces and the exact triangles' form factors, each times its corners' accessibility.
struct NearField {
    struct Disc {
        std::uint32_t emitter;
        float term;  ///< near weight times the disc term
    };
    struct Triangle {
        std::uint32_t corner[3];
        float weight[3];  ///< each corner's near weight
        float term;       ///< a third of the form factor, times the triangle's opacity
    };
    std::vector<Disc> discs;
    std::vector<Triangle> triangles;
    /// The correction to the disc sum for the emitters' accessibility `acc` (indexed by surfel).
    float correction(const float* acc) const {
        float sum = 0.0f;
        for (const Disc& d : discs) sum -= d.term * acc[d.emitter];
        for (const Triangle& t : triangles)
            sum += t.term * (t.weight[0] * acc[t.corner[0]] + t.weight[1] * acc[t.corner[1]] +
                             t.weight[2] * acc[t.corner[2]]);
        return sum;
    }
};
}  // namespace detail

/// CPU ambient occlusion that keeps its tree between frames: construct once per mesh topology, call
/// compute() every frame with the updated surfels.
class Occlusion {
  public:
    explicit Occlusion(const Settings& settings = {});
    /// Changes the settings (validated); the tree is rebuilt on the next compute if the leaf size changed.
    void setSettings(const Settings& settings);
    const Settings& settings() const { return mSettings; }

    /// Per-surfel accessibility in [0, 1] (1 = unoccluded). Builds the tree the first time or when the
    /// surfel count changes (a new topology), refits it otherwise.
    const std::vector<float>& compute(const Surfels& surfels);
    /// How far the running (or last) compute is: receivers done over all its passes' receivers, in [0, 1].
    /// Safe to read from another thread while compute runs (a progress bar).
    double progress() const;
    /// Forces a rebuild of the tree on the next compute (call when the topology changes at equal size).
    void invalidateTopology() { mTreeBuiltFor = 0; }

    /// Each pass's raw accessibility from the last compute (passes[k] = pass k + 1), before blending.
    const std::vector<std::vector<float>>& passes() const { return mPasses; }
    /// The tree as last refitted (empty for Method::Pairs).
    const SurfelTree& tree() const { return mTree; }
    /// The first pass's tree walk (Method::Tree; none for Pairs), which the later passes replay and the
    /// interreflection's gather can (bounceIrradiance); valid until the next compute.
    const Interactions& interactions() const { return mInteractions; }
    /// The triangle model's near emitters of `receiver` from the last compute (its own surfel included, in
    /// no particular order; empty for the other models): every surfel nearer than 1.5 nearDistance of its
    /// own disc radii.
    const std::vector<std::uint32_t>& nearEmitters(std::uint32_t receiver) const {
        return mNear.at(receiver);
    }

  private:
    void pass(const Surfels& s, const std::vector<float>* previous, std::vector<float>& out);
    Settings mSettings;
    SurfelTree mTree;
    std::size_t mTreeBuiltFor = 0;
    int mTreeLeafSize = 0;
    std::vector<std::vector<float>> mPasses;
    std::vector<float> mResult;
    // The triangle model's near emitters of each receiver, and its near field.
    std::vector<std::vector<std::uint32_t>> mNear;
    std::vector<detail::NearField> mNearField;
    Interactions mInteractions;
    // Receivers done by the running compute, and their total (shared by copies: a counter, not state).
    std::shared_ptr<std::atomic<std::int64_t>> mDone = std::make_shared<std::atomic<std::int64_t>>(0);
    std::int64_t mTotal = 0;
};

/// One-shot convenience: per-vertex accessibility (mesh vertex order) of a triangle mesh.
std::vector<float> vertexAccessibility(std::span<const glm::vec3> positions,
                                       std::span<const std::uint32_t> indices, const Settings& settings = {});

}  // namespace arlight::ao
