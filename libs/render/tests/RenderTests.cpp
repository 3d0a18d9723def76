// GPU passes against their CPU references, on a headless context (llvmpipe without a GPU): SH
// projection, shading, display, ambient occlusion, the post chain.
#include "RenderTestUtil.h"
#include "arlight/ao/RayTraced.h"
#include "arlight/ao/Surfels.h"

using namespace arlight;
using namespace arlight::render;
using namespace arlight::render::testing;
namespace fs = std::filesystem;

TEST_F(RenderTest, GpuShProjectionMatchesCpu) {
    Renderer r;
    r.resize(8, 8, 1);
    r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
    for (const auto& [method, n] :
         {std::pair{ShMethod::Exact, 0}, std::pair{ShMethod::Uniform, 32}, std::pair{ShMethod::Uniform, 7}}) {
        r.setShProjection(method, std::max(n, 1));
        r.projectSh();
        sh::ShCoeffs gpuL, gpuE;
        render::RendererInspection(r).readShCoefficients(gpuL, gpuE);
        const sh::ShCoeffs cpuL =
            method == ShMethod::Exact
                ? residualCoefficients(r)
                : sh::withCapMismatch(sh::projectUniform(RendererInspection(r).residual(), n),
                                      RendererInspection(r).shOffset());
        const sh::ShCoeffs cpuE = sh::convolveCosine(cpuL);
        // Exact: float against double sums. Uniform: GPU bilinear filtering has coarse fixed-point weights
        // (8 bits on llvmpipe), which matters when a few samples land next to the sun.
        const float tol = (method == ShMethod::Exact ? 2e-4f : 3e-3f) * glm::length(cpuL[0]);
        for (std::size_t i = 0; i < 9; ++i) {
            EXPECT_LT(glm::length(gpuL[i] - cpuL[i]), tol) << "coefficient " << i << " n " << n;
            EXPECT_LT(glm::length(gpuE[i] - cpuE[i]), tol * 4.0f) << "coefficient " << i << " n " << n;
        }
    }
}

TEST_F(RenderTest, WhiteFurnaceLambertianRendersAtRadianceOne) {
    Renderer r;
    r.resize(96, 96, 4);
    r.setEnvironment(envmap::EnvMap(ImageRGB(64, 32, glm::vec3(1.0f)), envmap::Projection::LatLong),
                     EnvironmentSettings{0.0f, 1.0f, 16, 3, 16, {}});
    r.setMesh(io::uvSphere(1.0f), glm::mat4(1.0f));
    r.setMaterialOverride(MaterialOverride{glm::vec3(1.0f), 0.0f, 1.0f, 0.0f});
    r.setShProjection(ShMethod::Exact, 1);
    r.render(frontCamera());
    const ImageRGBA hdr = r.readHdr();
    double maxErr = 0;
    for (const glm::vec4& p : hdr.pixels())
        maxErr = std::max(maxErr, static_cast<double>(std::abs(p.g - 1.0f)));
    EXPECT_LT(maxErr, 0.01) << "every pixel, object and background, is radiance 1";
}

TEST_F(RenderTest, DiffuseAndGlossySphereMatchCpuShading) {
    const int W = 160, H = 120;
    Renderer r;
    r.resize(W, H, 1);
    r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 64, 6, 64, {}});
    r.setMesh(io::uvSphere(1.0f), glm::mat4(1.0f));
    r.setShProjection(ShMethod::Exact, 1);
    ASSERT_FALSE(r.lights().empty())
        << "park.exr's sun is extracted, and its light is held against the CPU shading too";
    const sh::Irradiance E(sh::convolveCosine(residualCoefficients(r)), RendererInspection(r).band4());
    const Camera cam = frontCamera();
    for (const MaterialOverride& m : {MaterialOverride{glm::vec3(0.8f, 0.5f, 0.3f), 0.0f, 1.0f, 0.0f},
                                      MaterialOverride{glm::vec3(0.6f), 0.0f, 0.4f, 0.5f},
                                      MaterialOverride{glm::vec3(0.9f), 1.0f, 0.2f, 0.5f}}) {
        r.setMaterialOverride(m);
        r.render(cam);
        const ImageRGBA hdr = r.readHdr();
        const SphereComparison c =
            compareOnSphere(hdr, cam, [&](const glm::vec3& normal, const glm::vec3& v) {
                return shadeCpu({m.baseColor, m.metallic, m.roughness, m.reflectance}, normal, v, E,
                                &render::RendererInspection(r).prefiltered(),
                                &render::RendererInspection(r).dfg(), r.lights());
            });
        ASSERT_GT(c.pixels, 300);
        // Tessellated normals and half-float targets against analytic normals: small errors.
        EXPECT_LT(c.mean, 0.01) << "metallic " << m.metallic << " roughness " << m.roughness;
        EXPECT_LT(c.max, 0.15) << "metallic " << m.metallic << " roughness " << m.roughness;
        if (HasFailure()) writeDiff("sphere", hdr, c.want);
    }
}

// Emission (glTF emissiveFactor) is added after the lighting: an emissive-only sphere in a black
// environment renders its emissive value, over a lit surface it adds to the CPU reference's shading (the
// environment's intensity scales the reflected light, not the emission), and an override removes it.
TEST_F(RenderTest, EmissionAddsAfterTheLighting) {
    const int W = 96, H = 96;
    const Camera cam = frontCamera();
    Renderer r;
    r.resize(W, H, 1);
    io::Mesh sphere = io::uvSphere(1.0f);
    sphere.materials[0].baseColor = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    sphere.materials[0].emissive = {2.0f, 1.0f, 0.5f};
    r.setEnvironment(envmap::EnvMap(ImageRGB(64, 32, glm::vec3(0.0f)), envmap::Projection::LatLong),
                     EnvironmentSettings{0.0f, 1.0f, 16, 3, 16, {}});
    r.setMesh(sphere, glm::mat4(1.0f));
    r.setShProjection(ShMethod::Exact, 1);
    r.render(cam);
    const glm::vec4 centre = r.readHdr().at(W / 2, H / 2);
    EXPECT_NEAR(centre.r, 2.0f, 1e-3f);
    EXPECT_NEAR(centre.g, 1.0f, 1e-3f);
    EXPECT_NEAR(centre.b, 0.5f, 1e-3f);
    r.setMaterialOverride(MaterialOverride{glm::vec3(0.0f), 0.0f, 1.0f, 0.0f});
    r.render(cam);
    EXPECT_NEAR(glm::length(glm::vec3(r.readHdr().at(W / 2, H / 2))), 0.0f, 1e-4f) << "the override has none";

    // Lit: park.exr at intensity 0.5, a diffuse emissive sphere, against shadeCpu.
    r.setMaterialOverride(std::nullopt);
    sphere.materials[0].baseColor = glm::vec4(0.8f, 0.5f, 0.3f, 1.0f);
    sphere.materials[0].roughness = 1.0f;
    sphere.materials[0].emissive = {0.5f, 0.2f, 0.1f};
    r.setMesh(sphere, glm::mat4(1.0f));
    r.setEnvironment(park(), EnvironmentSettings{0.0f, 0.5f, 64, 6, 64, {}});
    r.render(cam);
    const ImageRGBA hdr = r.readHdr();
    const sh::Irradiance E(sh::convolveCosine(residualCoefficients(r)), RendererInspection(r).band4());
    const SphereComparison c = compareOnSphere(hdr, cam, [&](const glm::vec3& normal, const glm::vec3& v) {
        const glm::vec3 reflected = shadeCpu({glm::vec3(0.8f, 0.5f, 0.3f), 0.0f, 1.0f, 0.5f}, normal, v, E,
                                             &render::RendererInspection(r).prefiltered(),
                                             &render::RendererInspection(r).dfg(), r.lights());
        return 0.5f * reflected + glm::vec3(0.5f, 0.2f, 0.1f);
    });
    ASSERT_GT(c.pixels, 100);
    EXPECT_LT(c.mean, 0.01);
}

// A baked occlusion texture (glTF occlusionTexture, with its strength) darkens the ambient light as the
// CPU reference's occlusion does, and the smaller of it and the dynamic AO counts (here AO is off).
TEST_F(RenderTest, BakedOcclusionDarkensLikeTheCpuReference) {
    const Camera cam = frontCamera();
    ParkRenderer lit(96, 96);
    Renderer& r = lit.r;
    const sh::Irradiance& E = lit.irradiance;
    for (const float strength : {1.0f, 0.5f}) {
        io::Mesh sphere = io::uvSphere(1.0f);
        sphere.materials[0].baseColor = glm::vec4(0.7f, 0.7f, 0.7f, 1.0f);
        sphere.materials[0].roughness = 0.6f;
        sphere.materials[0].occlusionTexture.image =
            std::make_shared<const ImageRGBA>(4, 4, glm::vec4(0.25f, 0, 0, 1));
        sphere.materials[0].occlusionStrength = strength;
        r.setMesh(sphere, glm::mat4(1.0f));
        r.render(cam);
        const ImageRGBA hdr = r.readHdr();
        render::SurfacePoint sp{glm::vec3(0.7f), 0.0f, 0.6f, 0.5f};
        sp.occlusion = 1.0f + strength * (0.25f - 1.0f);
        const SphereComparison c =
            compareOnSphere(hdr, cam, [&](const glm::vec3& normal, const glm::vec3& v) {
                return shadeCpu(sp, normal, v, E, &render::RendererInspection(r).prefiltered(),
                                &render::RendererInspection(r).dfg(), r.lights());
            });
        ASSERT_GT(c.pixels, 100);
        EXPECT_LT(c.mean, 0.01) << "strength " << strength;
    }
}

// glTF's doubleSided: a one-sided material's back faces are culled (the background shows through), a
// double-sided one's are drawn, lit with the flipped normal.
TEST_F(RenderTest, OneSidedMaterialsCullTheirBackFaces) {
    const int W = 64, H = 64;
    Renderer r;
    r.resize(W, H, 1);
    r.setEnvironment(envmap::EnvMap(ImageRGB(64, 32, glm::vec3(1.0f)), envmap::Projection::LatLong),
                     EnvironmentSettings{0.0f, 1.0f, 16, 3, 16, {}});
    r.setShProjection(ShMethod::Exact, 1);
    // A quad in the z = 0 plane whose front (counter-clockwise) faces -Z, away from the camera on +Z.
    io::Mesh quad;
    quad.positions = {{-1, -1, 0}, {-1, 1, 0}, {1, 1, 0}, {1, -1, 0}};
    quad.normals.assign(4, glm::vec3(0, 0, -1));
    quad.uvs.assign(4, glm::vec2(0.0f));
    quad.indices = {0, 1, 2, 0, 2, 3};
    quad.primitives = {{0, 6, 0}};
    quad.materials.resize(1);
    quad.materials[0].baseColor = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);  // black: the background is white
    quad.materials[0].roughness = 1.0f;
    for (const bool two : {true, false}) {
        quad.materials[0].doubleSided = two;
        r.setMesh(quad, glm::mat4(1.0f));
        r.render(frontCamera());
        const float centre = r.readHdr().at(W / 2, H / 2).g;
        if (two)
            EXPECT_LT(centre, 0.2f) << "the back face is drawn";
        else
            EXPECT_NEAR(centre, 1.0f, 0.01f) << "the back face is culled: the white background";
    }
}

TEST_F(RenderTest, DisplayEncodingMatchesCpu) {
    Renderer r;
    r.resize(64, 32, 1);
    r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
    r.setShProjection(ShMethod::Exact, 1);
    r.render(frontCamera());
    const float ev = -1.5f;
    const std::vector<unsigned char> gpu = r.readDisplay(ev);
    ImageRGBA hdr = r.readHdr();
    for (auto& p : hdr.pixels()) p = glm::vec4(glm::vec3(p) * std::exp2(ev), p.a);
    const std::vector<unsigned char> cpu = io::encodeSrgb8(hdr);
    ASSERT_EQ(gpu.size(), cpu.size());
    int maxDiff = 0;
    for (std::size_t i = 0; i < gpu.size(); ++i)
        maxDiff = std::max(maxDiff, std::abs(int(gpu[i]) - int(cpu[i])));
    EXPECT_LE(maxDiff, 1);
}

namespace {

// A dark sphere before a uniform white probe (its outline the only edge) at w x h, `samples` a pixel and
// `mode`; the display bytes at `ev`.
std::vector<unsigned char> sphereDisplay(Renderer& r, int w, int h, int samples, Antialiasing mode,
                                         float ev) {
    r.setAntialiasing(mode);
    r.resize(w, h, samples);
    r.setEnvironment(envmap::sunAndSky({64, {}, glm::vec3(1.0f), glm::vec3(1.0f), 1}),
                     EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
    r.setMesh(io::uvSphere(0.6f, 24, 48), glm::mat4(1.0f));
    r.setMaterialOverride(MaterialOverride{glm::vec3(0.05f), 0.0f, 1.0f, 0.0f});
    r.setShProjection(ShMethod::Exact, 1);
    r.render(frontCamera());
    return r.readDisplay(ev);
}

// The jaggies: over the rows that cross the outline, the mean of each row's largest step between
// neighbouring pixels (green channel, codes). A hard edge steps all the way at once; a smooth one in parts.
double largestSteps(const std::vector<unsigned char>& img, int w, int h) {
    double sum = 0.0;
    int rows = 0;
    for (int y = 0; y < h; ++y) {
        int most = 0;
        for (int x = 0; x + 1 < w; ++x)
            most =
                std::max(most, std::abs(int(img[4 * (y * w + x) + 1]) - int(img[4 * (y * w + x + 1) + 1])));
        if (most > 8) sum += most, ++rows;
    }
    return rows ? sum / rows : 0.0;
}

}  // namespace

TEST_F(RenderTest, FxaaMatchesTheCpuReferenceAndSoftensEdges) {
    const int w = 96, h = 64;
    const float ev = -1.0f;
    Renderer r;
    const std::vector<unsigned char> gpu = sphereDisplay(r, w, h, 4, Antialiasing::Fxaa, ev);
    // The one-sample frame FXAA read, through the CPU reference.
    const std::vector<unsigned char> cpu = io::encodeSrgb8(fxaaCpu(r.readHdr(), std::exp2(ev)));
    ASSERT_EQ(gpu.size(), cpu.size());
    int off = 0, maxDiff = 0;
    for (std::size_t i = 0; i < gpu.size(); ++i) {
        const int d = std::abs(int(gpu[i]) - int(cpu[i]));
        maxDiff = std::max(maxDiff, d);
        off += d > 1;
    }
    std::printf("FXAA, GPU against CPU: %d of %zu bytes differ by more than 1 code (largest %d)\n", off,
                gpu.size(), maxDiff);
    EXPECT_LE(off, static_cast<int>(gpu.size() / 500)) << "rounding may flip a pixel's choice, not more";
    // The outline's steps: FXAA spreads them over pixels as MSAA does, where one sample takes them at once.
    Renderer r8, r1;
    const std::vector<unsigned char> ref = sphereDisplay(r8, w, h, 8, Antialiasing::Msaa, ev);
    const std::vector<unsigned char> aliased = sphereDisplay(r1, w, h, 1, Antialiasing::Msaa, ev);
    const double hard = largestSteps(aliased, w, h), soft = largestSteps(gpu, w, h),
                 msaa = largestSteps(ref, w, h);
    std::printf("the outline's largest steps: one sample %.1f codes, FXAA %.1f, 8x MSAA %.1f\n", hard, soft,
                msaa);
    EXPECT_LT(soft, 0.75 * hard);
}

// Without a plate, FXAA smooths the object's edges and leaves the environment's own detail as the plain
// encode has it (so does MSAA): an environment of hard slanted stripes, which FXAA would soften, around a
// small sphere.
TEST_F(RenderTest, FxaaSoftensTheObjectAndLeavesTheEnvironmentAlone) {
    const int w = 160, h = 96;
    const float ev = -1.0f;
    ImageRGB stripes(256, 128);
    for (int y = 0; y < stripes.height(); ++y)
        for (int x = 0; x < stripes.width(); ++x)
            stripes.at(x, y) = glm::vec3(((x + 2 * y) / 8) % 2 ? 4.0f : 1.0f);
    Renderer r;
    r.setAntialiasing(Antialiasing::Fxaa);
    r.resize(w, h, 4);
    r.setEnvironment(envmap::EnvMap(stripes, envmap::Projection::LatLong),
                     EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
    r.setMesh(io::uvSphere(0.3f, 24, 48), glm::mat4(1.0f));
    r.setMaterialOverride(MaterialOverride{glm::vec3(0.05f), 0.0f, 1.0f, 0.0f});
    r.setShProjection(ShMethod::Exact, 1);
    r.render(frontCamera());
    const std::vector<unsigned char> gpu = r.readDisplay(ev);
    const ImageRGBA hdr = r.readHdr();
    const std::vector<unsigned char> fxaa = io::encodeSrgb8(fxaaCpu(hdr, std::exp2(ev)));
    ImageRGBA exposed = hdr;
    for (glm::vec4& p : exposed.pixels()) p = glm::vec4(glm::vec3(p) * std::exp2(ev), 1.0f);
    const std::vector<unsigned char> plain = io::encodeSrgb8(exposed);
    // The sphere (dark against the stripes) and the box around it, 4 pixels wider.
    glm::ivec2 lo(w, h), hi(-1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (luminance(glm::vec3(hdr.at(x, y))) < 0.5f)
                lo = glm::min(lo, glm::ivec2(x, y)), hi = glm::max(hi, glm::ivec2(x, y));
    ASSERT_GT(hi.x - lo.x, 10) << "the sphere is in the frame";
    int touched = 0, farOff = 0, nearOff = 0, near = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const bool inBox = x >= lo.x - 4 && x <= hi.x + 4 && y >= lo.y - 4 && y <= hi.y + 4;
            for (int c = 0; c < 3; ++c) {
                const std::size_t i = 4 * (static_cast<std::size_t>(y) * w + x) + c;
                const int toPlain = std::abs(int(gpu[i]) - int(plain[i])),
                          toFxaa = std::abs(int(gpu[i]) - int(fxaa[i]));
                if (inBox) {
                    ++near;
                    nearOff += toFxaa > 1;
                } else {
                    touched += std::abs(int(fxaa[i]) - int(plain[i])) > 1;
                    farOff += toPlain > 1;
                }
            }
        }
    std::printf(
        "FXAA without a plate: %d environment bytes FXAA would change, %d changed; by the sphere %d of %d "
        "bytes "
        "off the CPU's FXAA\n",
        touched, farOff, nearOff, near);
    EXPECT_GT(touched, 200) << "the stripes have edges FXAA softens";
    EXPECT_EQ(farOff, 0);
    EXPECT_LE(nearOff, near / 500);
}

TEST_F(RenderTest, FxaaOverAPlateSoftensTheObjectAndLeavesThePhotographAlone) {
    // A plate of noise, as grainy as a photograph can be (FXAA would smear it), behind the dark sphere.
    const int w = 96, h = 64;
    const float ev = -1.0f;
    ImageRGBA plate(w, h);
    std::uint32_t seed = 12345u;
    for (glm::vec4& p : plate.pixels()) {
        seed = seed * 1664525u + 1013904223u;
        p = glm::vec4(glm::vec3(0.05f + 1.5f * static_cast<float>(seed >> 8) / 16777216.0f), 1.0f);
    }
    Renderer r;
    r.setPlate(plate);
    const std::vector<unsigned char> gpu = sphereDisplay(r, w, h, 4, Antialiasing::Fxaa, ev);
    const ImageRGBA hdr = r.readHdr();
    const std::vector<unsigned char> cpu = io::encodeSrgb8(fxaaCpu(hdr, std::exp2(ev), true));
    ASSERT_EQ(gpu.size(), cpu.size());
    int off = 0, plateOff = 0, plateTexels = 0, objectTexels = 0, opaque = 0;
    // The photograph as the frame holds it (half floats on a GPU), exposed and encoded without FXAA.
    ImageRGBA exposedPlate = hdr;
    for (glm::vec4& p : exposedPlate.pixels()) p = glm::vec4(glm::vec3(p) * std::exp2(ev), 1.0f);
    const std::vector<unsigned char> photo = io::encodeSrgb8(exposedPlate);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = 4 * (static_cast<std::size_t>(y) * w + x);
            for (int c = 0; c < 4; ++c) off += std::abs(int(gpu[i + c]) - int(cpu[i + c])) > 1;
            opaque += gpu[i + 3] == 255;
            // The frame's alpha is the sphere's coverage: 0 on the plate.
            float cover = 0.0f;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    cover =
                        std::max(cover, hdr.at(std::clamp(x + dx, 0, w - 1), std::clamp(y + dy, 0, h - 1)).a);
            if (cover > 0.0f) {
                ++objectTexels;
                continue;
            }
            ++plateTexels;
            for (int c = 0; c < 3; ++c) plateOff += gpu[i + c] != photo[i + c];
        }
    std::printf(
        "FXAA over a plate: %d plate pixels (%d bytes off the photograph), %d at the sphere; %d bytes "
        "off the CPU reference\n",
        plateTexels, plateOff, objectTexels, off);
    EXPECT_GT(plateTexels, w * h / 2);
    EXPECT_GT(objectTexels, w * h / 20);
    EXPECT_EQ(plateOff, 0) << "the photograph away from the object is shown as it is";
    EXPECT_EQ(opaque, w * h) << "a picture over a plate is opaque";
    EXPECT_LE(off, static_cast<int>(gpu.size() / 500));
    // The sphere's outline is still softened: on the rows that cross it, FXAA against one sample.
    Renderer r1;
    r1.setPlate(ImageRGBA(w, h, glm::vec4(1.0f, 1.0f, 1.0f, 1.0f)));
    const std::vector<unsigned char> aliased = sphereDisplay(r1, w, h, 1, Antialiasing::Msaa, ev);
    Renderer rf;
    rf.setPlate(ImageRGBA(w, h, glm::vec4(1.0f, 1.0f, 1.0f, 1.0f)));
    const std::vector<unsigned char> soft = sphereDisplay(rf, w, h, 4, Antialiasing::Fxaa, ev);
    EXPECT_LT(largestSteps(soft, w, h), 0.75 * largestSteps(aliased, w, h));
}

TEST_F(RenderTest, BackgroundFollowsTheLatLongConvention) {
    // A camera looking along +X sees the lat-long image's centre texel.
    ImageRGB img(64, 32, glm::vec3(0.0f));
    img.at(32, 16) = img.at(31, 16) = img.at(32, 15) = img.at(31, 15) = glm::vec3(10.0f);
    Renderer r;
    r.resize(33, 33, 1);
    r.setEnvironment(envmap::EnvMap(img, envmap::Projection::LatLong),
                     EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
    Camera c;
    c.position = glm::vec3(0.0f);
    c.target = glm::vec3(1, 0, 0);
    c.fovY = 0.2f;
    r.setShProjection(ShMethod::Exact, 1);
    r.render(c);
    EXPECT_GT(r.readHdr().at(16, 16).r, 5.0f);
    // Turned a quarter about +Y, the light that came from +X comes from rotateY(+X, pi/2) = -Z.
    r.setEnvironment(envmap::EnvMap(img, envmap::Projection::LatLong),
                     EnvironmentSettings{static_cast<float>(PI / 2), 1.0f, 16, 2, 8, {}});
    c.target = glm::vec3(0, 0, -1);
    r.render(c);
    EXPECT_GT(r.readHdr().at(16, 16).r, 5.0f);
    c.target = glm::vec3(1, 0, 0);
    r.render(c);
    EXPECT_LT(r.readHdr().at(16, 16).r, 0.1f);
}

TEST_F(RenderTest, AStillBackgroundIsCopiedBackAndRedrawnWhenItsInputsChange) {
    // From the third frame with the same camera, environment and plate, the background is a copy of the
    // second's: it must equal a fresh draw, and any change of those inputs must draw it again (of the
    // camera, only without a plate).
    ImageRGB img(64, 32);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 64; ++x) img.at(x, y) = glm::vec3(0.05f + x / 64.0f, 0.1f + y / 32.0f, 0.3f);
    const envmap::EnvMap env(img, envmap::Projection::LatLong);
    for (int samples : {1, 4}) {
        Renderer r, fresh;
        for (Renderer* q : {&r, &fresh}) {
            q->resize(40, 24, samples);
            q->setAntialiasing(Antialiasing::Msaa);
            q->setEnvironment(env, EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
            q->setShProjection(ShMethod::Exact, 1);
        }
        Camera c;
        c.position = glm::vec3(0.0f), c.target = glm::vec3(1, 0.2f, 0), c.fovY = 1.0f;
        const auto frame = [&](Renderer& q) {
            q.render(c);
            return q.readHdr();
        };
        const auto same = [](const ImageRGBA& a, const ImageRGBA& b) {
            for (int y = 0; y < a.height(); ++y)
                for (int x = 0; x < a.width(); ++x)
                    if (a.at(x, y) != b.at(x, y)) return false;
            return true;
        };
        const ImageRGBA first = frame(r);
        for (int k = 0; k < 3; ++k)
            EXPECT_TRUE(same(frame(r), first)) << samples << " samples, frame " << k + 2;
        r.setEnvironmentIntensity(2.0f), fresh.setEnvironmentIntensity(2.0f);
        EXPECT_NEAR(frame(r).at(20, 12).r, 2.0f * first.at(20, 12).r, 0.01f * first.at(20, 12).r);
        (void)frame(r), (void)frame(r);
        r.setEnvironmentRotation(0.5f), fresh.setEnvironmentRotation(0.5f);
        (void)frame(r), (void)frame(r);
        EXPECT_TRUE(same(frame(r), frame(fresh))) << samples << " samples: turned";
        c.target = glm::vec3(1, -0.3f, 0.4f);
        EXPECT_TRUE(same(frame(r), frame(fresh))) << samples << " samples: the camera moved";
        ImageRGBA plate(40, 24, glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
        r.setPlate(plate), fresh.setPlate(plate);
        EXPECT_NEAR(frame(r).at(7, 5).g, 0.5f, 0.01f) << samples << " samples: the plate";
        plate.at(7, 5) = glm::vec4(2.0f);
        r.setPlate(plate);
        EXPECT_NEAR(frame(r).at(7, 5).g, 2.0f, 0.05f) << samples << " samples: a new plate";
        // A plate does not depend on the camera: a moving camera over it keeps the copy, and the frame is
        // the fresh one.
        fresh.setPlate(plate);
        (void)frame(r), (void)frame(r);
        c.target = glm::vec3(1, 0.1f, -0.2f);
        EXPECT_TRUE(same(frame(r), frame(fresh))) << samples << " samples: the camera moved over a plate";
    }
}

TEST_F(RenderTest, RejectsBadFrameSizes) {
    Renderer r;
    EXPECT_THROW(r.resize(0, 10, 1), Error);
    EXPECT_THROW(r.resize(100000, 100000, 1), Error);
}

namespace {

io::Mesh suzanne() {
    return io::readMesh(fs::path(ARLIGHT_ASSET_DIR) / "models" / "suzanne.obj");
}

std::vector<glm::vec3> worldPositions(const io::Mesh& mesh, const glm::mat4& model) {
    std::vector<glm::vec3> world(mesh.positions.size());
    for (std::size_t i = 0; i < world.size(); ++i)
        world[i] = glm::vec3(model * glm::vec4(mesh.positions[i], 1.0f));
    return world;
}

std::vector<float> cpuAo(const io::Mesh& mesh, const glm::mat4& model, const ao::Settings& st) {
    return ao::vertexAccessibility(worldPositions(mesh, model), mesh.indices, st);
}

// The surfels of a mesh placed by `model` (world space), as the renderer builds them for opaque materials.
ao::Surfels worldSurfels(const io::Mesh& mesh, const glm::mat4& model) {
    return ao::Surfels(worldPositions(mesh, model), mesh.indices);
}

}  // namespace

TEST_F(RenderTest, AmbientOcclusionGpuAndCpuPathsAgree) {
    const io::Mesh mesh = suzanne();
    const glm::mat4 model = glm::scale(glm::mat4(1.0f), glm::vec3(0.5f));
    Renderer r;
    r.resize(96, 72, 1);
    r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 16, 3, 16, {}});
    r.setMesh(mesh, model);
    Camera cam = frontCamera();
    ImageRGBA images[2];
    for (bool gpu : {true, false}) {
        AoOptions o;
        o.device = gpu ? AoDevice::Gpu : AoDevice::Cpu;
        o.rays = AoRays::Off;  // (the surfels: RayTracedOcclusion* below test the rays)
        r.setAmbientOcclusion(o);
        r.render(cam);
        images[gpu ? 0 : 1] = r.readHdr();
        const std::vector<float> got = render::RendererInspection(r).readAo(),
                                 want = cpuAo(mesh, model, o.settings);
        ASSERT_EQ(got.size(), want.size());
        double maxErr = 0;
        for (std::size_t i = 0; i < got.size(); ++i)
            maxErr = std::max(maxErr, static_cast<double>(std::abs(got[i] - want[i])));
        EXPECT_LT(maxErr, gpu ? 1e-4 : 1e-7) << (gpu ? "gpu" : "cpu");
    }
    double diff = 0;
    for (std::size_t i = 0; i < images[0].size(); ++i)
        diff += glm::length(glm::vec3(images[0].data()[i] - images[1].data()[i]));
    EXPECT_LT(diff / static_cast<double>(images[0].size()), 1e-3);
    if (HasFailure()) {
        writeDiff("ao-gpu-vs-cpu", images[0], images[1]);
        io::writeImage(fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "render" / "ao-cpu-path.exr", images[1]);
    }
}

namespace {
// Suzanne at half size, matte white (0.8), in park.exr, 128 x 96 at one sample: the AO tests' scene.
void matteSuzanneInPark(Renderer& r) {
    r.resize(128, 96, 1);
    r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 16, 3, 16, {}});
    r.setMesh(suzanne(), glm::scale(glm::mat4(1.0f), glm::vec3(0.5f)));
    r.setMaterialOverride(MaterialOverride{glm::vec3(0.8f), 0.0f, 1.0f, 0.0f});
}
}  // namespace

TEST_F(RenderTest, AmbientOcclusionDarkensOnlyWhereOccluded) {
    Renderer r;
    matteSuzanneInPark(r);
    AoOptions o;
    o.interreflection = 0;  // the occlusion alone (InterreflectionBrightensOnlyWhereOccluded)
    r.setAmbientOcclusion(o);
    r.render(frontCamera());
    const ImageRGBA on = r.readHdr();
    o.enabled = false;
    r.setAmbientOcclusion(o);
    r.render(frontCamera());
    const ImageRGBA off = r.readHdr();
    const std::vector<float> disabled = render::RendererInspection(r).readAo();
    EXPECT_TRUE(std::all_of(disabled.begin(), disabled.end(), [](float v) { return v == 1.0f; }));
    double darkest = 1.0;
    int brighter = 0;
    for (std::size_t i = 0; i < on.size(); ++i) {
        const float a = on.data()[i].g, b = off.data()[i].g;
        if (a > b * 1.002f + 1e-4f) ++brighter;
        if (b > 0.05f) darkest = std::min(darkest, static_cast<double>(a / b));
    }
    EXPECT_EQ(brighter, 0) << "occlusion never brightens";
    EXPECT_LT(darkest, 0.7) << "the creases (eyes, mouth, ears) are darker";
}

TEST_F(RenderTest, InterreflectionBrightensOnlyWhereOccluded) {
    // The light the model bounces onto itself (on by default) adds to the diffuse term: nothing darkens,
    // the creases that the occlusion darkens get some of it back, and open parts keep what they had.
    Renderer r;
    matteSuzanneInPark(r);
    AoOptions o;
    EXPECT_EQ(o.interreflection, 2);
    r.setAmbientOcclusion(o);
    r.render(frontCamera());
    const ImageRGBA on = r.readHdr();
    o.interreflection = 0;
    r.setAmbientOcclusion(o);
    r.render(frontCamera());
    const ImageRGBA off = r.readHdr();
    o.enabled = false;
    r.setAmbientOcclusion(o);
    r.render(frontCamera());
    const ImageRGBA open = r.readHdr();
    int darker = 0, lit = 0;
    double gainCreases = 0.0, gainOpen = 0.0;
    int creases = 0, opens = 0;
    for (std::size_t i = 0; i < on.size(); ++i) {
        const float a = on.data()[i].g, b = off.data()[i].g, c = open.data()[i].g;
        if (!(b > 0.02f)) continue;
        ++lit;
        if (a < b * 0.999f - 1e-4f) ++darker;
        // Where the occlusion takes over a fifth, and where it takes almost nothing.
        if (b < 0.8f * c) gainCreases += (a - b) / b, ++creases;
        if (b > 0.98f * c) gainOpen += (a - b) / b, ++opens;
    }
    ASSERT_GT(creases, 20);
    ASSERT_GT(opens, 200);
    gainCreases /= creases, gainOpen /= opens;
    std::printf("interreflection: +%.1f%% in the creases, +%.2f%% on open parts (%d and %d of %d pixels)\n",
                100.0 * gainCreases, 100.0 * gainOpen, creases, opens, lit);
    EXPECT_EQ(darker, 0) << "interreflection never darkens";
    EXPECT_GT(gainCreases, 0.05) << "the creases get light back";
    EXPECT_LT(gainOpen, 0.25 * gainCreases) << "open parts see little of the model";
}

TEST_F(RenderTest, InterreflectionIsTheSameOnBothAoDevices) {
    // The renderer's bounce through the GPU AO (GpuOcclusion::computeBounce) and through the CPU reference:
    // the same per-vertex light (the two AOs agree to 1e-4), with the extracted lights' visibility.
    Renderer r;
    r.resize(64, 48, 1);
    r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 16, 3, 16, {}});
    r.setMesh(suzanne(), glm::mat4(1.0f));
    std::vector<glm::vec3> perDevice[2];
    for (AoDevice device : {AoDevice::Cpu, AoDevice::Gpu}) {
        AoOptions o;
        o.device = device;
        o.rays = AoRays::Off;
        r.setAmbientOcclusion(o);
        r.render(frontCamera());
        perDevice[device == AoDevice::Gpu] = render::RendererInspection(r).readBounce();
    }
    ASSERT_EQ(perDevice[0].size(), perDevice[1].size());
    double largest = 0.0, worst = 0.0;
    for (std::size_t v = 0; v < perDevice[0].size(); ++v) {
        largest = std::max(largest, static_cast<double>(glm::length(perDevice[0][v])));
        worst = std::max(worst, static_cast<double>(glm::length(perDevice[0][v] - perDevice[1][v])));
    }
    std::printf("interreflection, CPU against GPU: largest difference %.2e of %.3f\n", worst, largest);
    EXPECT_GT(largest, 0.01);
    EXPECT_LT(worst, 2e-3 * largest);
}

TEST_F(RenderTest, InterreflectionTakesTheBaseColourTexture) {
    // The bounce's albedo is the material's at each vertex: a white factor over a black texture reflects
    // nothing, over a mid-grey one half of what a white one does (the bounce is linear in the albedo for
    // one bounce).
    std::vector<glm::vec3> bounce[3];
    const float greys[3] = {0.0f, 0.5f, 1.0f};
    for (int k = 0; k < 3; ++k) {
        io::Mesh mesh = suzanne();
        mesh.materials.assign(1, io::Material{});
        mesh.materials[0].baseColorTexture.image =
            std::make_shared<const ImageRGBA>(2, 2, glm::vec4(glm::vec3(greys[k]), 1.0f));
        for (io::Primitive& p : mesh.primitives) p.material = 0;
        if (mesh.uvs.empty()) mesh.uvs.assign(mesh.positions.size(), glm::vec2(0.5f));
        Renderer r;
        r.resize(64, 48, 1);
        r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 16, 3, 16, {}});
        r.setMesh(mesh, glm::mat4(1.0f));
        AoOptions o;
        o.interreflection = 1;
        r.setAmbientOcclusion(o);
        r.render(frontCamera());
        bounce[k] = render::RendererInspection(r).readBounce();
    }
    double black = 0.0, half = 0.0, white = 0.0;
    for (std::size_t v = 0; v < bounce[0].size(); ++v)
        black += bounce[0][v].g, half += bounce[1][v].g, white += bounce[2][v].g;
    EXPECT_EQ(black, 0.0);
    EXPECT_GT(white, 0.0);
    EXPECT_NEAR(half / white, 0.5, 1e-3);
}

TEST_F(RenderTest, DeformingMeshUpdatesTheOcclusion) {
    io::Mesh torus = io::torus(1.0f, 0.4f, 48, 24);
    Renderer r;
    r.resize(32, 32, 1);
    r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
    r.setMesh(torus, glm::mat4(1.0f));
    // All pairs: the result does not depend on how the tree was refitted, so a fresh solve must match.
    AoOptions o;
    o.settings.method = ao::Method::Pairs;
    o.rays = AoRays::Off;  // (the rays: RayTracedOcclusionFollowsADeformingMesh)
    r.setAmbientOcclusion(o);
    r.computeAo();
    const std::vector<float> rest = render::RendererInspection(r).readAo();
    for (auto& p : torus.positions) p = glm::vec3(p.x, p.y + 0.6f * p.x * p.x, p.z);  // bend the ring up
    io::computeNormals(torus);
    r.updateMeshVertices(torus.positions, torus.normals);
    r.computeAo();
    const std::vector<float> moved = render::RendererInspection(r).readAo(),
                             want = cpuAo(torus, glm::mat4(1.0f), o.settings);
    double change = 0, maxErr = 0;
    for (std::size_t i = 0; i < moved.size(); ++i) {
        change = std::max(change, static_cast<double>(std::abs(moved[i] - rest[i])));
        maxErr = std::max(maxErr, static_cast<double>(std::abs(moved[i] - want[i])));
    }
    EXPECT_GT(change, 0.02) << "the occlusion follows the motion";
    EXPECT_LT(maxErr, 1e-4) << "and equals a fresh CPU solve of the moved mesh";
    EXPECT_THROW(r.updateMeshVertices(std::vector<glm::vec3>(3), std::vector<glm::vec3>(3)), Error);
}

namespace {

// Per surfel, one of its vertices' values (every vertex of a surfel has its value).
template <class T>
std::vector<T> perSurfel(const ao::Surfels& s, const std::vector<T>& perVertex) {
    std::vector<T> out(s.size());
    const auto& v2s = s.vertexToSurfel();
    for (std::size_t v = 0; v < v2s.size(); ++v) out[v2s[v]] = perVertex[v];
    return out;
}

// `count` cosine-weighted directions about the unit `n` (a Fibonacci spiral in cos^2 theta and phi).
std::vector<glm::vec3> cosineDirections(glm::vec3 n, int count) {
    const glm::vec3 helper = std::abs(n.y) < 0.9f ? glm::vec3(0.0f, 1.0f, 0.0f) : glm::vec3(1.0f, 0.0f, 0.0f);
    const glm::vec3 t = glm::normalize(glm::cross(helper, n)), b = glm::cross(n, t);
    std::vector<glm::vec3> dirs;
    for (int k = 0; k < count; ++k) {
        const float u = (static_cast<float>(k) + 0.5f) / static_cast<float>(count);
        const float sn = std::sqrt(u), phi = 2.39996323f * static_cast<float>(k);
        dirs.push_back(std::sqrt(1.0f - u) * n + sn * (std::cos(phi) * t + std::sin(phi) * b));
    }
    return dirs;
}

// The object's ray-traced accessibility per vertex (AoRays) under a sky of one radiance, where the weighing
// changes nothing: its rays' own (counted in regions, every surfel casts the same directions about its
// normal).
std::vector<float> objectRays(const io::Mesh& mesh) {
    const ao::Surfels s = worldSurfels(mesh, glm::mat4(1.0f));
    ao::RayTraceSettings st;
    st.rays = kObjectRays;
    st.bins = 1;
    st.binOf = [](const glm::vec3&) { return 0; };
    return s.toVertices(ao::rayTracedAccessibility(s, st).accessibility);
}

}  // namespace

TEST_F(RenderTest, RayTracedOcclusionIsWeighedByTheSkysLight) {
    // AoOptions::rays (the default): each surfel's accessibility is the share of its irradiance from
    // the residual sky that the model leaves it, counted per sky region. Against a brute force that carries
    // the residual's own radiance along 1024 cosine-weighted rays a surfel (Embree, no regions), on Suzanne
    // in park.exr, whose sky is brighter than its ground: weighed, the accessibility is further from the
    // uniform one than the two disagree with each other.
    const io::Mesh mesh = suzanne();
    const glm::mat4 model = glm::scale(glm::mat4(1.0f), glm::vec3(0.5f));
    Renderer r;
    r.resize(32, 32, 1);
    r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
    r.setMesh(mesh, model);
    AoOptions o;
    EXPECT_EQ(o.rays, AoRays::Auto);
    o.interreflection = 0;
    r.setAmbientOcclusion(o);
    r.render(frontCamera());
    const ao::Surfels s = worldSurfels(mesh, model);
    const std::vector<float> got = perSurfel(s, render::RendererInspection(r).readAo());
    const envmap::EnvMap& residual = render::RendererInspection(r).residual();
    ao::RayTraceSettings uniformRays;
    uniformRays.rays = kObjectRays;
    const std::vector<float> uniform = ao::rayTracedAccessibility(s, uniformRays).accessibility;
    constexpr int kRays = 1024;
    std::vector<glm::vec3> from, along;
    for (std::size_t i = 0; i < s.size(); ++i)
        for (const glm::vec3& d : cosineDirections(s.normal(i), kRays))
            from.push_back(ao::rayOrigin(s, i)), along.push_back(d);
    const std::vector<float> seen = ao::rayTracedVisibility(s, from, along);
    double err = 0.0, weighing = 0.0;
    int occluded = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        double all = 0.0, visible = 0.0;
        for (int k = 0; k < kRays; ++k) {
            const std::size_t j = i * kRays + static_cast<std::size_t>(k);
            const double l = luminance(residual.sample(along[j]));
            all += l, visible += l * seen[j];
        }
        const double want = all > 0.0 ? visible / all : 1.0;
        if (want > 0.99) continue;
        ++occluded;
        err += std::abs(got[i] - want);
        weighing += std::abs(uniform[i] - want);
    }
    ASSERT_GT(occluded, 100);
    err /= occluded, weighing /= occluded;
    std::printf(
        "ray-traced accessibility against a brute force with the sky's light: %.4f mean error "
        "(uniform: %.4f), over %d occluded surfels\n",
        err, weighing, occluded);
    EXPECT_LT(err, 0.02);
    EXPECT_LT(err, 0.5 * weighing) << "the weighing is what brings it to the brute force";
}

TEST_F(RenderTest, RayTracedInterreflectionMatchesAnIndependentRayTrace) {
    // The ray-traced bounces (each gathered where the surfels' 256 rays met a front face) against two
    // bounces of ao::rayTracedBounce with 1024 fresh rays a surfel from the same direct light (no lights
    // extracted: each surfel's accessibility times the SH irradiance at its normal), albedo 0.8; and
    // against the surfels' bounce (AoOptions::rays off) from the same.
    const io::Mesh mesh = suzanne();
    const glm::mat4 model = glm::scale(glm::mat4(1.0f), glm::vec3(0.5f));
    Renderer r;
    r.resize(32, 32, 1);
    EnvironmentSettings env{0.0f, 1.0f, 16, 2, 8, {}};
    env.lights.maxLights = 0;
    r.setEnvironment(park(), env);
    r.setMesh(mesh, model);
    r.setMaterialOverride(MaterialOverride{glm::vec3(0.8f), 0.0f, 1.0f, 0.0f});
    r.render(frontCamera());
    const ao::Surfels s = worldSurfels(mesh, model);
    const render::RendererInspection look(r);
    const std::vector<float> acc = perSurfel(s, look.readAo());
    const std::vector<glm::vec3> got = perSurfel(s, look.readBounce());
    sh::ShCoeffs radiance, irradiance;
    look.readShCoefficients(radiance, irradiance);
    std::vector<glm::vec3> direct(s.size()), want(s.size(), glm::vec3(0.0f)), radiosity(s.size());
    for (std::size_t i = 0; i < s.size(); ++i)
        direct[i] = acc[i] * glm::max(sh::evaluate(irradiance, s.normal(i)), glm::vec3(0.0f));
    for (int b = 0; b < 2; ++b) {
        for (std::size_t i = 0; i < s.size(); ++i) radiosity[i] = 0.8f * (direct[i] + want[i]);
        want = ao::rayTracedBounce(s, radiosity, 1024, 11 + static_cast<std::uint32_t>(b));
    }
    AoOptions o;
    o.rays = AoRays::Off;
    r.setAmbientOcclusion(o);
    r.render(frontCamera());
    const std::vector<glm::vec3> surfels = perSurfel(s, look.readBounce());
    const auto measure = [&](const std::vector<glm::vec3>& v, double& ratio) {
        double sumGot = 0.0, sumWant = 0.0, err = 0.0;
        for (std::size_t i = 0; i < s.size(); ++i) {
            sumGot += v[i].g, sumWant += want[i].g;
            err += std::abs(v[i].g - want[i].g);
        }
        ratio = sumGot / sumWant;
        return err / sumWant;
    };
    double raysRatio = 0.0, surfelsRatio = 0.0;
    const double raysErr = measure(got, raysRatio), surfelsErr = measure(surfels, surfelsRatio);
    std::printf(
        "ray-traced bounces against 1024 fresh rays: %.3fx, %.1f%% error (the surfels': %.3fx, "
        "%.1f%%)\n",
        raysRatio, 100.0 * raysErr, surfelsRatio, 100.0 * surfelsErr);
    EXPECT_NEAR(raysRatio, 1.0, 0.02);
    EXPECT_LT(raysErr, 0.12);
    EXPECT_LT(raysErr, surfelsErr);
}

TEST_F(RenderTest, RayTracedOcclusionOfADeformingMesh) {
    // Under a sky of one radiance the weighing changes nothing, so the ray-traced accessibility is the
    // rays' own (objectRays). AoRays::On casts them again for the moved vertices; Auto (the default) gives
    // way to the surfels (a fresh CPU solve of the moved mesh) once the mesh deforms, and takes the rays
    // again for a new mesh.
    const auto largestDifference = [](const std::vector<float>& a, const std::vector<float>& b) {
        EXPECT_EQ(a.size(), b.size());
        double d = 0.0;
        for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
            d = std::max(d, static_cast<double>(std::abs(a[i] - b[i])));
        return d;
    };
    for (const AoRays rays : {AoRays::On, AoRays::Auto}) {
        const char* name = rays == AoRays::On ? "on" : "auto";
        io::Mesh torus = io::torus(1.0f, 0.4f, 48, 24);
        const io::Mesh rest = torus;
        Renderer r;
        r.resize(32, 32, 1);
        r.setEnvironment(envmap::EnvMap(ImageRGB(64, 32, glm::vec3(1.0f)), envmap::Projection::LatLong),
                         EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
        r.setMesh(torus, glm::mat4(1.0f));
        AoOptions o;
        o.device = AoDevice::Cpu;
        o.rays = rays;
        r.setAmbientOcclusion(o);
        r.render(frontCamera());
        const std::vector<float> before = render::RendererInspection(r).readAo();
        EXPECT_LT(largestDifference(before, objectRays(torus)), 1e-6) << name << ": the rays as set";
        for (auto& p : torus.positions) p = glm::vec3(p.x, p.y + 0.6f * p.x * p.x, p.z);  // bend the ring up
        io::computeNormals(torus);
        r.updateMeshVertices(torus.positions, torus.normals);
        r.render(frontCamera());
        const std::vector<float> moved = render::RendererInspection(r).readAo();
        EXPECT_GT(largestDifference(moved, before), 0.02) << name << ": the occlusion follows the motion";
        const std::vector<float> want =
            rays == AoRays::On ? objectRays(torus) : cpuAo(torus, glm::mat4(1.0f), o.settings);
        EXPECT_LT(largestDifference(moved, want), 1e-6)
            << name << ": " << (rays == AoRays::On ? "the rays cast again" : "the surfels while it deforms");
        r.setMesh(rest, glm::mat4(1.0f));
        r.render(frontCamera());
        EXPECT_LT(largestDifference(render::RendererInspection(r).readAo(), objectRays(rest)), 1e-6)
            << name << ": the rays for a new mesh";
    }
}

TEST_F(RenderTest, PostChainOnTheFrameMatchesTheCpuReference) {
    // The GPU post chain runs on the bottom-up resolved frame (glare direction flipped); read back top-down
    // it must equal the CPU chain on readHdr(). Sizes divisible by 8 keep the 2 x 2 pairings of rows the
    // same both ways up.
    Renderer r;
    r.resize(96, 64, 1);
    r.setEnvironment(park(), EnvironmentSettings{0.0f, 1.0f, 16, 3, 16, {}});
    r.setMesh(io::uvSphere(1.0f, 24, 48), glm::mat4(1.0f));
    r.setMaterialOverride(MaterialOverride{glm::vec3(0.9f), 1.0f, 0.05f, 0.5f});
    post::PostSettings s;
    s.bloom.mode = post::BloomMode::Paper;
    s.glare = post::glarePreset(post::GlarePreset::Sunny);
    s.glare.threshold = 1.0f;  // make sure something streaks at this size
    s.exposure.key.reset();
    r.setPost(s);
    Camera cam = frontCamera();
    r.render(cam);
    const ImageRGBA hdr = r.readHdr();
    const ImageRGBA got = render::RendererInspection(r).readPostLinear();
    const post::Exposure e = post::computeExposure(post::measureLuminance(hdr, 0), s.exposure);
    EXPECT_NEAR(render::RendererInspection(r).postExposure().scale / e.scale, 1.0, 1e-3);
    const ImageRGBA want = post::applyPost(hdr, s, e);
    double maxErr = 0, sum = 0;
    for (std::size_t i = 0; i < got.size(); ++i) {
        const double d = glm::length(glm::vec3(got.data()[i] - want.data()[i]));
        maxErr = std::max(maxErr, d);
        sum += d;
    }
    EXPECT_LT(maxErr, 2e-2);
    EXPECT_LT(sum / static_cast<double>(got.size()), 2e-3);
    if (HasFailure()) writeDiff("post-on-frame", got, want);
    // The display bytes are the post result, sRGB-encoded.
    const std::vector<unsigned char> bytes = r.readDisplay(0.0f);
    EXPECT_EQ(bytes.size(), got.size() * 4);
    EXPECT_NEAR(bytes[4 * (32 * 96 + 48) + 1], 255.0 * linearToSrgb(got.at(48, 32).g), 1.5);
}

// ---------------------------------------------------------------------------------------------------------
// Shadows: a sphere on a plane under a synthetic sun, against a ray-traced CPU reference.
