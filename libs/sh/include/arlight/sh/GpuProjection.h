#pragma once
// GpuProjection: Projection.h's SH projection on the GPU (OpenGL 4.5 compute, two passes, nothing read
// back): the paper's uniform N x N sampling or the exact per-texel sum over a lat-long texture, then the
// clamped-cosine convolution (Irradiance.h) and an optional per-band window, into a buffer of 9 radiance
// and 9 irradiance coefficients (std430 vec4[18]) that shaders read. The CPU references are
// projectUniform and projectExact; the tests hold them together.
// Requires a current GL 4.5 context. This header includes no GL header.

#include <glm/vec3.hpp>
#include <memory>

#include "arlight/sh/Basis.h"

namespace arlight::sh {

/// How the GPU projects: the paper's uniform N x N samples, or every texel by its solid angle.
enum class GpuMethod { Exact, Uniform };

class GpuProjection {
  public:
    /// Compiles the programs and allocates the buffers; a GL 4.5 context must be current.
    GpuProjection();
    ~GpuProjection();
    GpuProjection(const GpuProjection&) = delete;
    GpuProjection& operator=(const GpuProjection&) = delete;

    /// Projects the lat-long radiance texture `texture` (GL name, width x height texels) onto SH:
    /// `uniformN` samples per axis for Uniform; `offset` is added to the projection (the lights' cap
    /// mismatch, Lights.h); `window` scales bands 0, 1, 2; `blend` in (0, 1] moves the stored coefficients
    /// that far toward the new ones (1: replaced; temporal smoothing below 1).
    void project(unsigned texture, int width, int height, GpuMethod method, int uniformN,
                 const ShCoeffs& offset, glm::vec3 window, float blend);
    /// GL name of the coefficient buffer: vec4 radiance[9], then vec4 irradiance[9] (std430).
    unsigned coefficientBuffer() const;
    /// The coefficients of the last projection, read back (tests and tools).
    void read(ShCoeffs& radiance, ShCoeffs& irradiance) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

}  // namespace arlight::sh
