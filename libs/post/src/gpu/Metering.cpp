// Metering and exposure (compute): a log-average and a luminance histogram of the frame, then the key,
// the white point and the eye's adaptation into the state buffer, nothing read back (Post.h:
// measureLuminance, computeExposure; Adaptation.h).
#include <algorithm>

#include "PostPasses.h"

namespace arlight::post::gpupost {

namespace {
constexpr int METER_GROUPS_MAX = 64;
}

Metering::Metering(const gpu::ShaderLibrary& lib) {
    mMeter.program = lib.build({"post_meter.comp"});
    mMeter.grid = gpu::Uniform<int>(mMeter.program.id(), "uGrid");
    ExposureProgram& e = mExposure;
    e.program = lib.build({"post_exposure.comp"}, {"EXPOSURE_WRITE"});
    const GLuint p = e.program.id();
    e.groups = {p, "uGroups"}, e.count = {p, "uCount"}, e.manual = {p, "uManual"};
    e.ev = {p, "uEv"}, e.key = {p, "uKey"}, e.white = {p, "uWhite"}, e.dt = {p, "uDt"};
    e.brighten = {p, "uBrighten"}, e.darken = {p, "uDarken"};
    const float zeros[8] = {};
    mState = gpu::createBuffer(sizeof zeros, zeros);
    mHistogram = gpu::createBuffer(256 * sizeof(std::uint32_t), nullptr);
    mPartials = gpu::createBuffer(METER_GROUPS_MAX * sizeof(float), nullptr);
}

void Metering::reset() {
    const float zeros[8] = {};
    glNamedBufferSubData(mState.id(), 0, sizeof zeros, zeros);
}

void Metering::run(const Frame& f, const ExposureSettings& s, float dt, float brighten, float darken) {
    const int count = s.sampleGrid > 0 ? std::min(s.sampleGrid, f.width) * std::min(s.sampleGrid, f.height)
                                       : f.width * f.height;
    const int groups = std::clamp((count + 255) / 256, 1, METER_GROUPS_MAX);
    const GLuint zero = 0;
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, mState.id());
    glClearNamedBufferData(mHistogram.id(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, mHistogram.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, mPartials.id());
    glBindTextureUnit(0, f.source);
    mMeter.grid.set(s.sampleGrid);
    glUseProgram(mMeter.program.id());
    glDispatchCompute(static_cast<GLuint>(groups), 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    const ExposureProgram& e = mExposure;
    e.groups.set(groups);
    e.count.set(count);
    e.manual.set(static_cast<int>(s.manual));
    e.ev.set(s.ev);
    e.key.set(s.key ? *s.key : -1.0f);
    e.white.set(s.white ? *s.white : -1.0f);
    e.dt.set(dt);
    e.brighten.set(brighten);
    e.darken.set(darken);
    glUseProgram(e.program.id());
    glDispatchCompute(1, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_UNIFORM_BARRIER_BIT);
}

}  // namespace arlight::post::gpupost
