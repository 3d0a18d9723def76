// Rendering into a distorted camera (capture/Lens.h): small spheres drawn by the renderer through the lens
// map's pinhole render, warped into the plate's geometry, land where cv::projectPoints puts their centres.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <opencv2/calib3d.hpp>

#include "arlight/capture/Lens.h"
#include "arlight/capture/PlateLook.h"
#include "arlight/gpu/GlTest.h"
#include "arlight/io/Shapes.h"
#include "arlight/render/Renderer.h"

using namespace arlight;

namespace {

using LensRenderTest = gpu::testing::GlTest;

// Coverage-weighted centroid of the alpha of `img` within `r` pixels of `around`.
glm::dvec2 centroid(const ImageRGBA& img, glm::dvec2 around, int r) {
    double sx = 0.0, sy = 0.0, sw = 0.0;
    for (int y = static_cast<int>(around.y) - r; y <= static_cast<int>(around.y) + r; ++y)
        for (int x = static_cast<int>(around.x) - r; x <= static_cast<int>(around.x) + r; ++x) {
            if (x < 0 || y < 0 || x >= img.width() || y >= img.height()) continue;
            const double a = img.at(x, y).a;
            sx += a * x, sy += a * y, sw += a;
        }
    return sw > 0.0 ? glm::dvec2(sx / sw, sy / sw) : glm::dvec2(-1.0);
}

}  // namespace

TEST_F(LensRenderTest, APointRenderedIntoTheDistortedCameraLandsWhereOpenCvProjectsIt) {
    // OpenCV's sample camera: strong barrel distortion (its corners reach 30 pixels beyond the pinhole's).
    const capture::Calibration cal{
        536.07, 536.02, 342.37, 235.54, 640, 480, {-0.2651, -0.0467, 0.00183, -0.00031, 0.2523}};
    const capture::LensMap lens = capture::lensMap(cal);
    render::Renderer r;
    r.resize(lens.renderWidth, lens.renderHeight, 4);
    render::EnvironmentSettings env;
    env.specularSize = 16, env.specularLevels = 1, env.specularSamples = 4, env.lights.maxLights = 0;
    r.setEnvironment(envmap::EnvMap(ImageRGB(32, 16, glm::vec3(1.0f)), envmap::Projection::LatLong), env);
    render::AoOptions ao;
    ao.enabled = false;
    r.setAmbientOcclusion(ao);
    // The camera at the origin looking down -Z (OpenCV's camera frame: x right, y down, z forward).
    render::Camera cam;
    cam.position = glm::vec3(0.0f), cam.target = glm::vec3(0.0f, 0.0f, -1.0f),
    cam.up = glm::vec3(0.0f, 1.0f, 0.0f);
    cam.intrinsics =
        render::Intrinsics{lens.fx, lens.fy, lens.cx, lens.cy, lens.renderWidth, lens.renderHeight};
    const cv::Mat k = (cv::Mat_<double>(3, 3) << cal.fx, 0, cal.cx, 0, cal.fy, cal.cy, 0, 0, 1);
    // The middle, half-way out, and near each corner of the plate, where the distortion is strongest.
    const glm::dvec3 points[] = {{0.0, 0.0, 2.0},   {0.3, -0.2, 2.0},  {-0.62, -0.45, 1.5},
                                 {0.58, 0.44, 1.5}, {-0.6, 0.43, 1.5}, {0.57, -0.46, 1.5}};
    for (const glm::dvec3& p : points) {
        SCOPED_TRACE(p.x);
        std::vector<cv::Point2d> plate;
        cv::projectPoints(std::vector<cv::Point3d>{{p.x, p.y, p.z}}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                          k, cv::Mat(cal.distortion), plate);
        const glm::dvec2 want(plate[0].x, plate[0].y);
        ASSERT_TRUE(want.x > 8 && want.y > 8 && want.x < cal.width - 8 && want.y < cal.height - 8) << want.x;
        // A sphere of 4 mm: about 1.5 pixels across (its image's centroid is its centre's projection, to
        // well under a tenth of a pixel at this size).
        const glm::vec3 world(static_cast<float>(p.x), static_cast<float>(-p.y), static_cast<float>(-p.z));
        r.setMesh(io::uvSphere(0.004f, 12, 24), glm::translate(glm::mat4(1.0f), world));
        r.projectSh();
        r.computeAo();
        const render::ArPasses layers = r.renderLayers(cam, false);
        const ImageRGBA out = capture::redistort(layers.object, lens, glm::vec4(0.0f));
        const glm::dvec2 got = centroid(out, want, 6);
        std::printf("(%.2f, %.2f, %.2f): OpenCV (%.2f, %.2f), rendered (%.2f, %.2f)\n", p.x, p.y, p.z, want.x,
                    want.y, got.x, got.y);
        EXPECT_LT(glm::length(got - want), 0.5) << "pixels";
    }
}
