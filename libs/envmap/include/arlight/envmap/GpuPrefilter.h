#pragma once
// GpuPrefilter: the GGX-prefiltered specular cube (Prefilter.h) on the GPU, for environments that change
// every frame, and the cube's home on the GPU either way. build() resamples a lat-long radiance texture into
// a cube with its mip chain (compute), then writes each roughness level as the NoL-weighted mean of GGX
// importance samples read from that chain at the level matching each sample's solid angle (Colbert &
// Krivanek, GPU Gems 3 ch. 20); the CPU reference is prefilterGgx. upload() puts a CPU-built cube on the
// GPU instead; read() reads the GPU cube back, in arlight's face layout, either way.
// Requires a current GL 4.5 context. This header includes no GL header.

#include <memory>

#include "arlight/envmap/Prefilter.h"

namespace arlight::envmap {

class GpuPrefilter {
  public:
    /// Compiles the programs; a GL 4.5 context must be current.
    GpuPrefilter();
    ~GpuPrefilter();
    GpuPrefilter(const GpuPrefilter&) = delete;
    GpuPrefilter& operator=(const GpuPrefilter&) = delete;

    /// Prefilters the lat-long radiance texture `texture` (GL name, width x height texels) into a cube of
    /// `levels` levels (clamped to log2(size) + 1) of side `size` (a power of two), `samples` GGX
    /// samples per texel; level l holds perceptual roughness l / (levels - 1).
    void build(unsigned texture, int width, int height, int size, int levels, int samples);
    /// Uploads a cube prefiltered on the CPU (remapped texel for texel from arlight's faces to GL's).
    void upload(const PrefilteredCube& cube);
    /// The GPU cube read back in arlight's face layout.
    PrefilteredCube read() const;
    /// GL name of the cube (GL_TEXTURE_CUBE_MAP, RGBA16F, trilinear).
    unsigned cube() const;
    /// Its level count (0 before build or upload).
    int levels() const;
    /// Its level-0 face side.
    int size() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

}  // namespace arlight::envmap
