#pragma once
// One extracted light as JSON, shared by `arlight probe lights` and `arlight sh`.

#include <nlohmann/json.hpp>

#include "arlight/core/Math.h"
#include "arlight/sh/Lights.h"

namespace arlight::tool {

inline nlohmann::ordered_json lightJson(const sh::Light& l) {
    return {{"direction", {l.direction.x, l.direction.y, l.direction.z}},
            {"solid_angle_sr", l.solidAngle},
            {"half_angle_deg", l.halfAngle() * 180.0 / PI},
            {"radiance", {l.radiance.r, l.radiance.g, l.radiance.b}},
            {"power", {l.power.r, l.power.g, l.power.b}},
            {"texels", l.texels}};
}

}  // namespace arlight::tool
