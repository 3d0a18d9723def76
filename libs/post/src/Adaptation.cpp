#include "arlight/post/Adaptation.h"

#include <algorithm>
#include <cmath>

#include "arlight/core/Error.h"

namespace arlight::post {

EyeAdaptation::EyeAdaptation(float brighten, float darken) : mBrighten(brighten), mDarken(darken) {
    if (!(brighten > 0.0f) || !(darken > 0.0f)) throw Error("adaptation half-lives must be positive seconds");
}

float EyeAdaptation::update(float targetScale, float dt) {
    const float target = std::log2(std::max(targetScale, 1e-30f));
    if (!mStarted || !std::isfinite(mEv)) {
        mEv = target;
        mStarted = true;
        return scale();
    }
    const float halfLife = target > mEv ? mBrighten : mDarken;
    mEv = target + (mEv - target) * std::exp2(-std::max(dt, 0.0f) / halfLife);
    return scale();
}

float EyeAdaptation::scale() const {
    return std::exp2(mEv);
}

}  // namespace arlight::post
