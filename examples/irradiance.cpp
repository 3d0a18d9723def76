// The diffuse irradiance a light probe gives a surface facing up and one facing the horizon: nine SH
// coefficients (exact projection), convolved with the clamped cosine (Ramamoorthi & Hanrahan 2001).
//   irradiance PROBE.exr
#include "arlight/sh/Irradiance.h"

#include <cstdio>
#include <exception>

#include "arlight/envmap/EnvMap.h"
#include "arlight/sh/Projection.h"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: irradiance PROBE.exr\n");
        return 2;
    }
    try {
        using namespace arlight;
        const sh::ShCoeffs radiance = sh::projectExact(envmap::loadEnvMap(argv[1]));
        const sh::ShCoeffs irradiance = sh::convolveCosine(radiance);
        for (const glm::vec3 n : {glm::vec3(0, 1, 0), glm::vec3(1, 0, 0)}) {
            const glm::vec3 e = sh::irradiance(irradiance, n);
            std::printf("E(%g, %g, %g) = %.4f %.4f %.4f\n", n.x, n.y, n.z, e.r, e.g, e.b);
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "irradiance: %s\n", e.what());
        return 1;
    }
}
