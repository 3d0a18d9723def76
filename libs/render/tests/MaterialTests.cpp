// The glTF material features on the GPU against independent expectations: normal maps against the
// analytic frame of a sphere, texture sets, transforms and vertex colours in a white furnace (where a
// rough dielectric without specular renders its albedo), MASK coverage against the texture's area above
// the cutoff, BLEND against the over operator and the object layer's coverage.
#include "RenderTestUtil.h"
#include "arlight/io/Tangents.h"

using namespace arlight;
using namespace arlight::render;
using namespace arlight::render::testing;

namespace {
envmap::EnvMap furnace(float radiance) {
    return envmap::EnvMap(ImageRGB(64, 32, glm::vec3(radiance)), envmap::Projection::LatLong);
}

// A camera-facing quad filling [-1, 1]^2 at z = 0 (front +Z), uv (0, 0) top left, its second set the
// first mirrored in u; a rough dielectric without specular, so that in a white furnace it shows its albedo.
io::Mesh furnaceQuad() {
    io::Mesh q;
    q.positions = {{-1, 1, 0}, {-1, -1, 0}, {1, -1, 0}, {1, 1, 0}};
    q.normals.assign(4, glm::vec3(0, 0, 1));
    q.uvs = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
    q.uvs1 = {{1, 0}, {1, 1}, {0, 1}, {0, 0}};
    q.indices = {0, 1, 2, 0, 2, 3};
    q.primitives = {{0, 6, 0}};
    q.materials.resize(1);
    q.materials[0].roughness = 1.0f;
    q.materials[0].specularF0 = 0.0f;
    return q;
}

// 2x2 texels (nearest): top left red, top right green, bottom left blue, bottom right white; alpha a.
io::TextureRef quadrants(float alpha = 1.0f) {
    auto img = std::make_shared<ImageRGBA>(2, 2);
    img->at(0, 0) = {1, 0, 0, alpha}, img->at(1, 0) = {0, 1, 0, alpha};
    img->at(0, 1) = {0, 0, 1, alpha}, img->at(1, 1) = {1, 1, 1, alpha};
    io::TextureRef ref;
    ref.image = img;
    ref.magFilter = ref.minFilter = io::Filter::Nearest;
    ref.mipmaps = false;
    return ref;
}

struct Furnace {
    static constexpr int W = 64, H = 64;
    Renderer r;
    explicit Furnace(float radiance = 1.0f) {
        r.resize(W, H, 1);
        r.setEnvironment(furnace(radiance), EnvironmentSettings{0.0f, 1.0f, 16, 3, 16, {}});
        r.setShProjection(ShMethod::Exact, 1);
    }
    ImageRGBA render(const io::Mesh& m) {
        r.setMesh(m, glm::mat4(1.0f));
        r.render(camera());
        return r.readHdr();
    }
    // The quad fills the middle half of the frame (2.5 m away, 2 m of the frame's half height).
    static Camera camera() {
        Camera cam;
        cam.position = {0, 0, 2.5f};
        cam.fovY = 2.0f * std::atan(2.0f / 2.5f);
        return cam;
    }
    // The quad's quadrant centres (readHdr's row 0 is the top).
    static glm::vec3 at(const ImageRGBA& img, int qx, int qy) {
        return glm::vec3(img.at(W / 2 + (qx == 0 ? -8 : 8), H / 2 + (qy == 0 ? -8 : 8)));
    }
};

void expectColour(const glm::vec3& got, const glm::vec3& want, const char* what) {
    EXPECT_NEAR(glm::length(got - want), 0.0f, 0.02f)
        << what << ": got " << got.r << " " << got.g << " " << got.b;
}
}  // namespace

// A normal map on a sphere (MikkTSpace tangents from its uvs) tilts every normal as the analytic frame
// says: tangent along +u, bitangent up the image (v decreasing), compared with shadeCpu at that normal.
TEST_F(RenderTest, NormalMapTiltsNormalsInTheTangentFrame) {
    const Camera cam = frontCamera();
    ParkRenderer lit(128, 128);
    Renderer& r = lit.r;
    const sh::Irradiance& E = lit.irradiance;
    const glm::vec3 texel(0.8f, 0.6f, 0.9f), m = 2.0f * texel - 1.0f;
    io::Mesh sphere = io::uvSphere(1.0f, 96, 192);
    sphere.materials[0].baseColor = glm::vec4(0.7f, 0.6f, 0.5f, 1.0f);
    sphere.materials[0].roughness = 0.7f;
    const auto shade = [&](const glm::vec3& n, const glm::vec3& v) {
        return shadeCpu({glm::vec3(0.7f, 0.6f, 0.5f), 0.0f, 0.7f, 0.5f}, n, v, E,
                        &render::RendererInspection(r).prefiltered(), &render::RendererInspection(r).dfg(),
                        r.lights());
    };
    for (const float scale : {1.0f, 0.0f}) {
        sphere.materials[0].normalTexture.image =
            std::make_shared<const ImageRGBA>(4, 4, glm::vec4(texel, 1.0f));
        sphere.materials[0].normalScale = scale;
        io::Mesh mapped = sphere;
        const std::size_t all[] = {0};
        io::generateTangents(mapped, all);
        r.setMesh(mapped, glm::mat4(1.0f));
        r.render(cam);
        const ImageRGBA hdr = r.readHdr();
        const SphereComparison c = compareOnSphere(hdr, cam, [&](const glm::vec3& n, const glm::vec3& v) {
            // uvSphere: P = (sin t cos p, cos t, sin t sin p), u = p / 2pi, v = t / pi.
            const float phi = std::atan2(n.z, n.x), theta = std::acos(std::clamp(n.y, -1.0f, 1.0f));
            const glm::vec3 t(-std::sin(phi), 0.0f, std::cos(phi));
            const glm::vec3 up = -glm::vec3(std::cos(theta) * std::cos(phi), -std::sin(theta),
                                            std::cos(theta) * std::sin(phi));
            const glm::vec3 tilted = glm::normalize(t * scale * m.x + up * scale * m.y + n * m.z);
            return shade(tilted, v);
        });
        ASSERT_GT(c.pixels, 300);
        EXPECT_LT(c.mean, 0.015) << "scale " << scale;
        if (HasFailure()) writeDiff("normal-map", hdr, c.want);
        if (scale == 1.0f) {
            const SphereComparison flat = compareOnSphere(hdr, cam, shade);
            EXPECT_GT(flat.mean, 0.05) << "the map changes the picture";
        }
    }
}

// Each texture reads its own set through its transform; COLOR_0 multiplies the base colour.
TEST_F(RenderTest, TextureSetsTransformsAndVertexColours) {
    Furnace f;
    io::Mesh q = furnaceQuad();
    q.materials[0].baseColorTexture = quadrants();
    expectColour(Furnace::at(f.render(q), 0, 0), {1, 0, 0}, "set 0, top left");
    expectColour(Furnace::at(f.render(q), 1, 1), {1, 1, 1}, "set 0, bottom right");
    q.materials[0].baseColorTexture.texCoord = 1;  // mirrored in u
    const ImageRGBA second = f.render(q);
    expectColour(Furnace::at(second, 0, 0), {0, 1, 0}, "set 1, top left");
    expectColour(Furnace::at(second, 1, 1), {0, 0, 1}, "set 1, bottom right");
    // KHR_texture_transform: offset 0.5 in v wraps the rows (repeat).
    q.materials[0].baseColorTexture.texCoord = 0;
    q.materials[0].baseColorTexture.transform =
        glm::mat3(glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0.5f, 1));
    const ImageRGBA shifted = f.render(q);
    expectColour(Furnace::at(shifted, 0, 0), {0, 0, 1}, "offset, top left");
    expectColour(Furnace::at(shifted, 1, 1), {0, 1, 0}, "offset, bottom right");
    q.materials[0].baseColorTexture.transform = glm::mat3(1.0f);
    q.colors.assign(4, glm::vec4(0.5f, 1.0f, 0.25f, 1.0f));
    expectColour(Furnace::at(f.render(q), 1, 1), {0.5f, 1.0f, 0.25f}, "vertex colour");
}

// MASK: a fragment whose alpha is below the cutoff is not drawn; the covered share of the quad is the
// share of the texture above it. BLEND: the surface covers alpha of the background, and the object layer's
// alpha is that coverage.
TEST_F(RenderTest, AlphaMaskCutsAndBlendCovers) {
    Furnace f;
    io::Mesh q = furnaceQuad();
    q.materials[0].baseColor = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);  // black on the white furnace
    auto img = std::make_shared<ImageRGBA>(4, 4, glm::vec4(1.0f));
    for (int x = 0; x < 4; ++x) img->at(x, 0).a = img->at(x, 1).a = img->at(x, 2).a = 0.2f;  // 1/4 above
    q.materials[0].baseColorTexture.image = img;
    q.materials[0].baseColorTexture.magFilter = io::Filter::Nearest;
    const ImageRGBA opaque = f.render(q);
    q.materials[0].alphaMode = io::AlphaMode::Mask;
    const ImageRGBA masked = f.render(q);
    int quad = 0, covered = 0;
    for (int y = 0; y < Furnace::H; ++y)
        for (int x = 0; x < Furnace::W; ++x) {
            if (opaque.at(x, y).g > 0.5f) continue;  // the background
            ++quad;
            covered += masked.at(x, y).g < 0.5f;
        }
    ASSERT_GT(quad, 500);
    EXPECT_NEAR(static_cast<double>(covered) / quad, 0.25, 0.03) << "the texture's area above the cutoff";

    q.materials[0].baseColorTexture = io::TextureRef{};
    q.materials[0].baseColor = glm::vec4(0.0f, 0.0f, 0.0f, 0.25f);
    q.materials[0].alphaMode = io::AlphaMode::Blend;
    const ImageRGBA blended = f.render(q);
    expectColour(Furnace::at(blended, 0, 0), glm::vec3(0.75f), "black over white at alpha 0.25");
    const ArPasses passes = f.r.renderPasses(Furnace::camera());
    EXPECT_NEAR(passes.object.at(Furnace::W / 2, Furnace::H / 2).a, 0.25f, 0.01f) << "object layer coverage";
}

// A MASK cut-out casts the shadow of what its alpha leaves: a leaf (a horizontal quad 0.5 m above the
// ground, the sun 45 degrees up from +X) whose left half is cut away leaves the ground where that half's
// shadow falls lit as if nothing were there; drawn opaque, or with its right half cut instead, it shades
// it.
TEST_F(RenderTest, AMaskCutOutCastsTheShadowOfWhatItLeaves) {
    const glm::vec3 sun = glm::normalize(glm::vec3(1.0f, 1.0f, 0.0f));
    const int size = 192;
    Camera cam;
    cam.position = {0.0f, 6.0f, 0.0f};
    cam.up = {0.0f, 0.0f, -1.0f};
    cam.fovY = 0.6f;
    Renderer r;
    r.resize(size, size, 1);
    const double half = 0.02, omega = TWO_PI * (1.0 - std::cos(half));
    r.setEnvironment(envmap::sunAndSky({512,
                                        {{sun, half, glm::vec3(static_cast<float>(5.0 / omega))}},
                                        glm::vec3(0.05f),
                                        glm::vec3(0.0f),
                                        8}),
                     EnvironmentSettings{0.0f, 1.0f, 16, 2, 8, {}});
    r.setGround(
        GroundPlane{0.0f, 6.0f, MaterialOverride{glm::vec3(0.5f), 0.0f, 1.0f, 0.0f}, false, std::nullopt});
    AoOptions ao;
    ao.enabled = false;
    r.setAmbientOcclusion(ao);
    r.setShProjection(ShMethod::Exact, 1);
    io::Mesh leaf;
    leaf.positions = {{-0.5f, 0.5f, -0.5f}, {-0.5f, 0.5f, 0.5f}, {0.5f, 0.5f, 0.5f}, {0.5f, 0.5f, -0.5f}};
    leaf.normals.assign(4, glm::vec3(0, 1, 0));
    leaf.uvs = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};  // u along +x
    leaf.indices = {0, 1, 2, 0, 2, 3};
    leaf.primitives = {{0, 6, 0}};
    leaf.materials.resize(1);
    leaf.materials[0].baseColor = glm::vec4(0.1f, 0.3f, 0.1f, 1.0f);
    const auto cut = [](bool left) {
        auto img = std::make_shared<ImageRGBA>(8, 8, glm::vec4(1.0f));
        for (int y = 0; y < 8; ++y)
            for (int x = left ? 0 : 4; x < (left ? 4 : 8); ++x) img->at(x, y).a = 0.0f;
        io::TextureRef ref;
        ref.image = img;
        ref.magFilter = io::Filter::Nearest;
        return ref;
    };
    // The ground where the left half's shadow falls (x from -1 to -0.5, outside the leaf's own footprint),
    // and beside the shadow (z = 0.8): the ground's unshadowed brightness.
    const glm::ivec2 px = pixelOfPoint(cam, size, glm::vec3(-0.8f, 0.0f, 0.0f));
    const glm::ivec2 beside = pixelOfPoint(cam, size, glm::vec3(-0.8f, 0.0f, 0.8f));
    float open = 0.0f;
    const auto groundAt = [&](const io::Mesh& m) {
        r.setMesh(m, glm::mat4(1.0f));
        r.render(cam);
        const ImageRGBA hdr = r.readHdr();
        open = hdr.at(beside.x, beside.y).g;
        return hdr.at(px.x, px.y).g;
    };
    leaf.materials[0].baseColorTexture = cut(true);
    const float opaque = groundAt(leaf);  // OPAQUE ignores the alpha
    leaf.materials[0].alphaMode = io::AlphaMode::Mask;
    const float leftCut = groundAt(leaf);
    leaf.materials[0].baseColorTexture = cut(false);
    const float rightCut = groundAt(leaf);
    EXPECT_GT(open, 0.3f);
    EXPECT_LT(opaque, 0.3f * open) << "the opaque leaf shades the ground";
    EXPECT_NEAR(leftCut, open, 0.05f * open) << "the cut half casts nothing";
    EXPECT_LT(rightCut, 0.3f * open) << "the half that is left still shades";
}

// KHR_materials_specular's colour tints a dielectric's F0: a glossy sphere with an orange-tinted specular
// matches the CPU reference with the same tint, and differs from the untinted one.
TEST_F(RenderTest, SpecularColorTintsTheDielectricReflection) {
    const Camera cam = frontCamera();
    ParkRenderer lit(96, 96);
    const glm::vec3 tint(1.0f, 0.4f, 0.1f);
    io::Mesh sphere = io::uvSphere(1.0f);
    sphere.materials[0].baseColor = glm::vec4(0.2f, 0.2f, 0.2f, 1.0f);
    sphere.materials[0].roughness = 0.3f;
    sphere.materials[0].specularF0 = 0.08f;
    sphere.materials[0].specularColor = tint;
    lit.r.setMesh(sphere, glm::mat4(1.0f));
    lit.r.render(cam);
    const ImageRGBA hdr = lit.r.readHdr();
    const auto shade = [&](const glm::vec3& colour) {
        return [&, colour](const glm::vec3& n, const glm::vec3& v) {
            render::SurfacePoint sp{glm::vec3(0.2f), 0.0f, 0.3f, std::sqrt(0.08f / 0.16f)};
            sp.specularColor = colour;
            return shadeCpu(sp, n, v, lit.irradiance, &render::RendererInspection(lit.r).prefiltered(),
                            &render::RendererInspection(lit.r).dfg(), lit.r.lights());
        };
    };
    const SphereComparison c = compareOnSphere(hdr, cam, shade(tint));
    ASSERT_GT(c.pixels, 100);
    EXPECT_LT(c.mean, 0.01);
    if (HasFailure()) writeDiff("specular-color", hdr, c.want);
    EXPECT_GT(compareOnSphere(hdr, cam, shade(glm::vec3(1.0f))).mean, 0.03) << "the tint changes the picture";
}
