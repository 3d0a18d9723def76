#pragma once
// The GPU post chain's parts (GpuPost.cpp runs them in order): the shared render targets, then one file
// per stage - metering and exposure (Metering.cpp), the paper's bloom (PaperBloom.cpp), the modern bloom
// (ModernBloom.cpp), glare streaks (Glare.cpp) - each with its typed programs (uniform locations looked up
// once). A stage's outputs are textures the composite (post_final.frag) reads.

#include <map>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "arlight/gpu/Gl.h"
#include "arlight/gpu/ShaderLibrary.h"
#include "arlight/post/Post.h"

namespace arlight::post::gpupost {

/// The targets' format: RGBA32F on a software rasteriser, which converts every half float it reads,
/// filters or writes on the CPU (the chain at 1280x720 on llvmpipe: 53 ms in RGBA16F, 47 ms in RGBA32F),
/// RGBA16F on a GPU (half the memory traffic). Decided once, from the first context that asks.
GLenum targetFormat();

/// A render target in targetFormat().
struct Target {
    gpu::Texture texture;
    gpu::Framebuffer fbo;
    int width = 0, height = 0;
};

/// A new target of w x h.
Target makeTarget(int w, int h);
/// ceil(v / 2): the next mip level's side.
inline int half(int v) {
    return (v + 1) / 2;
}

/// The targets of one chain, kept by role and reallocated when the size changes.
class Targets {
  public:
    Target& get(const std::string& role, int w, int h);

  private:
    std::map<std::string, Target> mTargets;
};

/// Draws `program` (a full-screen fragment pass) over the whole of `out`.
void draw(GLuint program, const Target& out);
/// Draws `program` (its vertex shader post_rect.vert: a box of the glare's source, grown) into `out`,
/// added onto what it holds (`add`), or over it cleared to zero.
void drawBox(GLuint program, const Target& out, bool add);

/// What the stages of one frame share: the source frame, its size, the targets, and what earlier stages
/// left for later ones.
struct Frame {
    GLuint source = 0;
    int width = 0, height = 0;
    bool flipY = false;  // the source is bottom-up (a GL frame)
    Targets* targets = nullptr;
    GLuint bloomA = 0, glare = 0;         // the composite's inputs (0: none)
    const Target* paperBloom = nullptr;   // the paper bloom's image (bloomA), its two levels summed
    float bloomStrength = 0.0f;           // the paper bloom's
    float bloomLevels = 1.0f;             // modern bloom: the mip levels summed
    const Target* glareBright = nullptr;  // the glare's bright pass, when the paper bloom's also wrote it
};

/// The bright pass (threshold and soft knee; DUAL: two thresholds into two outputs) fused with the first
/// `levels` 2 x 2 downsamples (1 or 2).
struct BrightProgram {
    gpu::Program program;
    gpu::Uniform<float> threshold, knee, threshold2, knee2;
    BrightProgram(const gpu::ShaderLibrary& lib, bool dual, int levels);
};

/// The programs and sampler more than one stage uses: the bright passes (each built on first use), the
/// 2 x 2 downsample, and bilinear edge-clamped taps.
class SharedPrograms {
  public:
    explicit SharedPrograms(const gpu::ShaderLibrary& lib)
        : down2(lib.build({"fullscreen.vert", "post_down2.frag"})), mLib(lib) {}
    /// The bright pass into level `levels` (1 or 2), of one threshold or two (dual).
    const BrightProgram& bright(bool dual, int levels) const;
    gpu::Program down2;
    gpu::Sampler linearClamp = gpu::createSampler(GL_LINEAR, GL_CLAMP_TO_EDGE);

  private:
    const gpu::ShaderLibrary& mLib;
    mutable std::map<std::pair<bool, int>, std::unique_ptr<BrightProgram>> mBright;
};

/// Metering (log-average and histogram) and exposure with eye adaptation, into the state buffer.
class Metering {
  public:
    explicit Metering(const gpu::ShaderLibrary& lib);
    void run(const Frame& f, const ExposureSettings& s, float dt, float brighten, float darken);
    /// The state buffer (exposure scale, white, adaptation).
    GLuint state() const { return mState.id(); }
    void reset();

  private:
    struct Meter {
        gpu::Program program;
        gpu::Uniform<int> grid;
    } mMeter;
    struct ExposureProgram {
        gpu::Program program;
        gpu::Uniform<int> groups, count, manual;
        gpu::Uniform<float> ev, key, white, dt, brighten, darken;
    } mExposure;
    gpu::Buffer mState, mHistogram, mPartials;
};

/// The paper's bloom: a bright pass, two blurred reductions (1/2^firstLevel and half that), summed at the
/// first one's size (Post.h: bloom).
class PaperBloom {
  public:
    PaperBloom(const gpu::ShaderLibrary& lib, const SharedPrograms& shared);
    void run(Frame& f, const BloomSettings& b, const GlareSettings& glare);

  private:
    // The bright pass into the first level (the glare's too, when on); returns the first level's target.
    Target& brightPass(Frame& f, const BloomSettings& b, const GlareSettings& glare);
    const SharedPrograms& mShared;
    // The separable Gaussian of one radius (a constant of the program: llvmpipe runs a loop of constant
    // count unrolled), built on first use; addLower: plus the image at unit 1 (post_blur.frag ADD_LOWER).
    struct Blur {
        gpu::Program program;
        gpu::Uniform<float> weights;
        GLint direction = -1;
    };
    const Blur& blur(int radius, bool addLower);
    const gpu::ShaderLibrary& mLib;
    std::map<std::pair<int, bool>, std::unique_ptr<Blur>> mBlurs;
    gpu::Framebuffer mDualFbo;
};

/// The modern bloom: a 13-tap mip chain and tent upsampling (Jimenez 2014; Post.h: modernBloom).
class ModernBloom {
  public:
    explicit ModernBloom(const gpu::ShaderLibrary& lib);
    void run(Frame& f, const BloomSettings& b);

  private:
    gpu::Program mDownFirst, mDown, mTent;
};

/// Glare streaks (Kawase): from the quarter-size bright pass, every direction in each pass's one draw,
/// drawn only over the bright pass's box of non-zero texels grown by the streaks' reach.
class Glare {
  public:
    Glare(const gpu::ShaderLibrary& lib, const SharedPrograms& shared);
    void run(Frame& f, const GlareSettings& g);

  private:
    struct Streaks {
        gpu::Program program;
        gpu::Uniform<float> step, weights, glareScale;
        gpu::Uniform<glm::vec3> tints;
        gpu::Uniform<glm::vec2> dirs, grow, size;
        Streaks(const gpu::ShaderLibrary& lib, int n, bool sum);
    };
    struct Programs {
        Streaks split, sum;  // sum: the last pass, every streak added into one image
    };
    Programs& programs(int n);  // built on first use for n directions
    void findSourceBox(const Target& source);
    // One pass of split streaks into `out` (one per direction, through `fbo`), cleared to zero first;
    // leaves them bound to units 0.. for the next pass.
    void drawStreaks(const Streaks& s, std::span<Target* const> out, const gpu::Framebuffer& fbo);
    const gpu::ShaderLibrary& mLib;
    const SharedPrograms& mShared;
    std::map<int, std::unique_ptr<Programs>> mPrograms;
    gpu::Program mBoxProgram;  // post_bounds.comp
    gpu::Buffer mBox;          // the source's box of non-zero texels (post_rect.vert reads it)
    gpu::Framebuffer mStreakFbo[2];
    gpu::Sampler mLinearZero;
};

/// At most this many streak directions.
inline constexpr int MAX_STREAKS = 8;
/// The glare bright pass's soft knee (Post.cpp).
inline constexpr float GLARE_KNEE = 0.5f;

}  // namespace arlight::post::gpupost
