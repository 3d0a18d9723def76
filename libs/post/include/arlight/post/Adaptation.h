#pragma once
// Eye adaptation: the exposure follows the frame's measured exposure over time, exponentially in EV
// (stops), so a step change converges the same way at any frame rate:
//   ev <- target + (ev - target) * 2^(-dt / halfLife),
// with one half-life for brightening (the scene got darker, the eye opens up) and another for darkening
// (the scene got brighter). The first update jumps straight to the target.

namespace arlight::post {

class EyeAdaptation {
  public:
    /// Half-lives in seconds (> 0): `brighten` when the exposure must rise, `darken` when it must fall.
    EyeAdaptation(float brightenHalfLife = 0.6f, float darkenHalfLife = 0.25f);
    /// Advances by dt seconds toward the target exposure scale; returns the adapted scale.
    float update(float targetScale, float dt);
    /// The adapted exposure scale (1 before the first update).
    float scale() const;
    /// Forgets the history: the next update jumps to its target.
    void reset() { mStarted = false; }

  private:
    float mBrighten, mDarken, mEv = 0.0f;
    bool mStarted = false;
};

}  // namespace arlight::post
