// Ambient occlusion: shadow terms against analytic form factors, the classic configurations (open plane,
// closed sphere from inside, a groove), tree against all pairs, bad meshes, and the surfel methods
// against Embree on the shipped models.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <numeric>
#include <string>

#include "arlight/ao/Occlusion.h"
#include "arlight/ao/RayTraced.h"
#include "arlight/ao/ShadowTerm.h"
#include "arlight/ao/Surfels.h"
#include "arlight/core/Error.h"
#include "arlight/io/MeshIO.h"
#include "arlight/io/Shapes.h"

using namespace arlight;
using namespace arlight::ao;

namespace {

constexpr float PI_F = 3.14159265358979f;

Settings settingsFor(Method m, ShadowModel s, int passes) {
    Settings st;
    st.method = m;
    st.shadow = s;
    st.passes = passes;
    return st;
}

std::vector<float> solve(const io::Mesh& mesh, const Settings& st) {
    return vertexAccessibility(mesh.positions, mesh.indices, st);
}

double meanAbs(const std::vector<float>& a, const std::vector<float>& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += std::abs(a[i] - b[i]);
    return a.empty() ? 0.0 : s / static_cast<double>(a.size());
}

// A profile in XY (counter-clockwise seen from +Z for a closed one) resampled every h metres and
// extruded along Z over [-2, 2]; faces point to the right of the direction of travel.
io::Mesh extrude(const std::vector<glm::vec2>& profile, bool closed, float h) {
    std::vector<glm::vec2> ring;
    const std::size_t edges = closed ? profile.size() : profile.size() - 1;
    for (std::size_t k = 0; k < edges; ++k) {
        const glm::vec2 a = profile[k], b = profile[(k + 1) % profile.size()];
        const int steps = std::max(1, static_cast<int>(std::round(glm::length(b - a) / h)));
        for (int i = 0; i < steps; ++i) ring.push_back(a + (b - a) * (static_cast<float>(i) / steps));
    }
    if (!closed) ring.push_back(profile.back());
    io::Mesh m;
    const int rows = static_cast<int>(std::round(4.0f / h)) + 1;
    const auto rn = static_cast<std::uint32_t>(ring.size());
    for (int r = 0; r < rows; ++r)
        for (const glm::vec2& q : ring) m.positions.emplace_back(q.x, q.y, -2.0f + 4.0f * r / (rows - 1));
    for (int r = 0; r + 1 < rows; ++r)
        for (std::uint32_t k = 0; k < (closed ? rn : rn - 1); ++k) {
            const std::uint32_t a = r * rn + k, b = r * rn + (k + 1) % rn, a2 = a + rn, b2 = b + rn;
            m.indices.insert(m.indices.end(), {a, b, b2, a, b2, a2});
        }
    m.normals.assign(m.positions.size(), glm::vec3(0, 1, 0));
    m.uvs.assign(m.positions.size(), glm::vec2(0));
    m.primitives.push_back({0, static_cast<std::uint32_t>(m.indices.size()), 0});
    m.materials.push_back({});
    return m;
}

// A solid bar (4 wide, 2 high, 4 long along Z) with a groove 0.6 wide and 1.2 deep along its top, closed
// with end caps.
io::Mesh groovedBar(float h = 0.05f) {
    io::Mesh m = extrude(
        {{-2, -1}, {2, -1}, {2, 1}, {0.3f, 1}, {0.3f, -0.2f}, {-0.3f, -0.2f}, {-0.3f, 1}, {-2, 1}}, true, h);
    auto quad = [&](glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, glm::vec3 p3) {
        const auto base = static_cast<std::uint32_t>(m.positions.size());
        m.positions.insert(m.positions.end(), {p0, p1, p2, p3});
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    };
    for (float z : {-2.0f, 2.0f})
        for (glm::vec4 r :
             {glm::vec4(-2, -1, -0.3f, 1), glm::vec4(-0.3f, -1, 0.3f, -0.2f), glm::vec4(0.3f, -1, 2, 1)}) {
            const glm::vec3 p0(r.x, r.y, z), p1(r.z, r.y, z), p2(r.z, r.w, z), p3(r.x, r.w, z);
            if (z > 0)
                quad(p0, p1, p2, p3);  // counter-clockwise seen from +Z
            else
                quad(p0, p3, p2, p1);
        }
    m.normals.resize(m.positions.size(), glm::vec3(0, 1, 0));
    m.uvs.resize(m.positions.size(), glm::vec2(0));
    m.primitives.assign(1, {0, static_cast<std::uint32_t>(m.indices.size()), 0});
    return m;
}

// The same groove in an open terrain (single-sided, facing up): only front faces can block there.
io::Mesh grooveTerrain(float h = 0.05f) {
    return extrude({{2, 0}, {0.3f, 0}, {0.3f, -1.2f}, {-0.3f, -1.2f}, {-0.3f, 0}, {-2, 0}}, false, h);
}

std::size_t nearestVertex(const io::Mesh& m, glm::vec3 q) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < m.positions.size(); ++i)
        if (glm::length(m.positions[i] - q) < glm::length(m.positions[best] - q)) best = i;
    return best;
}

}  // namespace

TEST(ShadowTerm, DiscOnAxisIsItsSolidAngleFraction) {
    // A disc of radius rho facing the receiver at distance r: Bunnell's term is Omega / (2 pi) with
    // Omega = 2 pi (1 - r / sqrt(r^2 + rho^2)); the cosine-weighted disc is sin^2 of the half-angle.
    for (float r : {0.1f, 0.5f, 1.0f, 3.0f, 20.0f}) {
        const float rho = 0.7f, area = PI_F * rho * rho;
        const glm::vec3 d(0, r, 0), nE(0, 1, 0), nR(0, 1, 0);
        const float solidFraction = 1.0f - r / std::sqrt(r * r + rho * rho);
        EXPECT_NEAR(discShadow(d, nE, area, nR), solidFraction, 1e-5f) << "r = " << r;
        EXPECT_NEAR(discFormFactor(d, nE, area, nR), rho * rho / (rho * rho + r * r), 1e-5f) << "r = " << r;
        // Seen from its front, a disc casts no shadow (back faces occlude).
        EXPECT_EQ(discShadow(d, -nE, area, nR), 0.0f);
    }
}

TEST(ShadowTerm, TriangleFanMatchesTheDiscFormFactor) {
    // A disc of radius rho at height h as a fan of 256 triangles: sum of exact form factors against the
    // analytic rho^2 / (rho^2 + h^2), also off axis (Lambert's formula is exact for any polygon).
    const float rho = 1.0f;
    for (float h : {0.05f, 0.5f, 2.0f}) {
        double f = 0;
        const int k = 256;
        const glm::vec3 c(0, h, 0);
        for (int i = 0; i < k; ++i) {
            const float a0 = 2 * PI_F * i / k, a1 = 2 * PI_F * (i + 1) / k;
            // Normal +Y: the receiver at the origin sees the back face.
            f += triangleFormFactor({0, 0, 0}, {0, 1, 0}, c,
                                    c + rho * glm::vec3(std::cos(a1), 0, std::sin(a1)),
                                    c + rho * glm::vec3(std::cos(a0), 0, std::sin(a0)));
        }
        const double polygonArea = 0.5 * k * std::sin(2 * PI_F / k);  // inscribed polygon, rho = 1
        const double rhoEff2 = polygonArea / PI_F;
        EXPECT_NEAR(f, rhoEff2 / (rhoEff2 + h * h), 2e-3) << "h = " << h;
    }
}

TEST(ShadowTerm, ClippedWallIsHalfTheHemisphere) {
    // An (almost) infinite wall standing on the receiver's tangent plane, seen from behind, covers half of
    // the cosine-weighted hemisphere whatever its distance: the part below the plane must be clipped away.
    for (float x : {0.01f, 1.0f, 10.0f}) {
        const float big = 1e5f;
        const glm::vec3 a(x, -big, -big), b(x, -big, big), c(x, big, big), d(x, big, -big);
        const glm::vec3 p(0), n(0, 1, 0);
        // Wall normal +X (facing away from the receiver): (a, c, b) and (a, d, c).
        const float f = triangleFormFactor(p, n, a, c, b) + triangleFormFactor(p, n, a, d, c);
        EXPECT_NEAR(f, 0.5f, 2e-3f) << "x = " << x;
    }
}

TEST(Surfels, WeldSeamsAreasAndDegenerates) {
    // A UV sphere duplicates its seam vertices and collapses its poles into degenerate triangles.
    const io::Mesh sphere = io::uvSphere(1.0f, 24, 48);
    const Surfels s(sphere.positions, sphere.indices);
    EXPECT_EQ(s.size(), static_cast<std::size_t>(2 + 23 * 48));
    const float total = std::accumulate(s.area().begin(), s.area().end(), 0.0f);
    EXPECT_NEAR(total, 4 * PI_F, 0.03f * 4 * PI_F);  // inscribed polyhedron, slightly less than 4 pi
    for (std::size_t i = 0; i < s.size(); ++i) {
        EXPECT_NEAR(glm::dot(s.normal(i), glm::normalize(s.position(i))), 1.0f, 5e-3f);
        EXPECT_GT(s.area()[i], 0.0f);
    }
    // Seam vertices get the same value as their twins.
    const auto perVertex = s.toVertices(std::vector<float>(s.size(), 0.25f));
    EXPECT_EQ(perVertex.size(), sphere.positions.size());
}

TEST(Occlusion, OpenPlaneIsUnoccluded) {
    const io::Mesh plane = io::planeGrid(2.0f, 33);
    for (Method m : {Method::Pairs, Method::Tree})
        for (ShadowModel sm : {ShadowModel::Bunnell, ShadowModel::Disc, ShadowModel::Triangle})
            for (int passes : {1, 2, 3}) {
                const auto a = solve(plane, settingsFor(m, sm, passes));
                for (float v : a) ASSERT_NEAR(v, 1.0f, 1e-5f) << toString(m) << " " << toString(sm);
            }
}

TEST(Occlusion, ClosedSphereFromInsideIsDark) {
    // A small patch inside a closed sphere sees only the sphere's back faces: every direction is blocked.
    // One pass is close to 0 (the cosine-weighted terms sum to about 1; Bunnell's 4 cos_R cut loses the
    // grazing eighth). Further passes multiply by that near-zero accessibility of the sphere's own
    // surfels... which are outward-facing and unoccluded, so they stay dark too.
    io::Mesh scene = io::uvSphere(1.0f, 32, 64);
    io::Mesh patch = io::planeGrid(0.2f, 5);
    const auto base = static_cast<std::uint32_t>(scene.positions.size());
    scene.positions.insert(scene.positions.end(), patch.positions.begin(), patch.positions.end());
    for (std::uint32_t i : patch.indices) scene.indices.push_back(base + i);
    // The inside-out sphere, with front faces blocking, is the same configuration for EmitterSide::Front.
    io::Mesh inverted = io::uvSphere(1.0f, 32, 64);
    io::flipInsideOut(inverted);
    for (Method m : {Method::Pairs, Method::Tree})
        for (ShadowModel sm : {ShadowModel::Bunnell, ShadowModel::Disc, ShadowModel::Triangle}) {
            const double bound = sm == ShadowModel::Bunnell ? 0.2 : 0.06;
            for (int passes : {1, 2, 3}) {
                const auto a = solve(scene, settingsFor(m, sm, passes));
                for (std::size_t i = base; i < a.size(); ++i)
                    ASSERT_LT(a[i], bound) << toString(m) << " " << toString(sm) << " passes " << passes;
            }
            Settings front = settingsFor(m, sm, 1);
            front.emitterSide = EmitterSide::Front;
            const auto inv = solve(inverted, front);
            const double mean = std::accumulate(inv.begin(), inv.end(), 0.0) / inv.size();
            EXPECT_LT(mean, bound) << toString(m) << " " << toString(sm) << " front faces";
        }
}

TEST(Occlusion, GrooveBottomIsDarkerThanItsRim) {
    // Closed solid with back faces blocking (the default), and an open terrain with front faces blocking.
    const io::Mesh bar = groovedBar();
    const io::Mesh terrain = grooveTerrain();
    for (Method m : {Method::Pairs, Method::Tree})
        for (ShadowModel sm : {ShadowModel::Bunnell, ShadowModel::Disc, ShadowModel::Triangle})
            for (EmitterSide side : {EmitterSide::Back, EmitterSide::Front}) {
                const io::Mesh& g = side == EmitterSide::Back ? bar : terrain;
                const float top = side == EmitterSide::Back ? 1.0f : 0.0f;
                Settings st = settingsFor(m, sm, 2);
                st.emitterSide = side;
                const auto a = solve(g, st);
                const float bottom = a[nearestVertex(g, {0, top - 1.2f, 0})];
                const float rim = a[nearestVertex(g, {0.4f, top, 0})];
                const float far = a[nearestVertex(g, {1.5f, top, 0})];
                const std::string what = std::string(toString(m)) + " " + toString(sm) + " " + toString(side);
                EXPECT_LT(bottom, rim - 0.2f) << what;
                EXPECT_LT(rim, far + 1e-4f) << what;
                EXPECT_GT(far, 0.9f) << what;
            }
}

TEST(Occlusion, TreeConvergesToAllPairs) {
    // With the opening distance going to infinity every node is opened: exactly all pairs.
    io::Mesh mesh = io::readMesh(ARLIGHT_ASSET_DIR "/models/bunny.obj");
    for (ShadowModel sm : {ShadowModel::Bunnell, ShadowModel::Disc, ShadowModel::Triangle}) {
        const auto pairs = solve(mesh, settingsFor(Method::Pairs, sm, 2));
        double previous = 1.0;
        for (float opening : {1.5f, 2.0f, 4.0f, 8.0f, 1e6f}) {
            Settings st = settingsFor(Method::Tree, sm, 2);
            st.opening = opening;
            const double err = meanAbs(solve(mesh, st), pairs);
            std::printf("tree vs pairs [%s] opening %g: mean abs %.5f\n", toString(sm), opening, err);
            EXPECT_LE(err, previous + 1e-4) << "error must shrink as the opening distance grows";
            previous = err;
            if (opening >= 1e6f) {
                EXPECT_LT(err, 1e-5);
            }
            if (opening == 2.0f) {
                EXPECT_LT(err, 0.02);
            }
        }
    }
}

TEST(Occlusion, TheTreeBlocksAsMuchAsAllPairs) {
    // A node's shadow with its mean normal alone is less than its surfels' (sat is convex), and the tree
    // came out light: the bunny's and Suzanne's blocked part 13% and 12% under all pairs'. With the nodes'
    // spread (ShadowTerm.h nodeSpread) it is within 5% at the default opening, on every shadow model.
    for (const char* name : {"bunny", "suzanne"}) {
        const io::Mesh mesh = io::readMesh(std::string(ARLIGHT_ASSET_DIR "/models/") + name + ".obj");
        for (ShadowModel sm : {ShadowModel::Bunnell, ShadowModel::Disc, ShadowModel::Triangle}) {
            const auto blocked = [](const std::vector<float>& a) {
                double b = 0.0;
                for (float v : a) b += 1.0 - v;
                return b / static_cast<double>(a.size());
            };
            const double pairs = blocked(solve(mesh, settingsFor(Method::Pairs, sm, 2)));
            const double tree = blocked(solve(mesh, settingsFor(Method::Tree, sm, 2)));
            std::printf("%s [%s]: blocked part, tree %.4f, all pairs %.4f\n", name, toString(sm), tree,
                        pairs);
            EXPECT_NEAR(tree / pairs, 1.0, 0.05) << name << " " << toString(sm);
        }
    }
}

TEST(Occlusion, DeformingMeshRefitEqualsRebuild) {
    io::Mesh mesh = io::torus(1.0f, 0.4f, 48, 24);
    Surfels s(mesh.positions, mesh.indices);
    Occlusion occ(settingsFor(Method::Tree, ShadowModel::Triangle, 2));
    occ.compute(s);
    // Twist the torus and refit; compare with a fresh solver (fresh tree).
    for (auto& p : mesh.positions) {
        const float a = 1.2f * p.x;
        p = glm::vec3(p.x, std::cos(a) * p.y - std::sin(a) * p.z, std::sin(a) * p.y + std::cos(a) * p.z);
    }
    s.update(mesh.positions);
    const std::vector<float> refitted = occ.compute(s);
    Occlusion fresh(settingsFor(Method::Tree, ShadowModel::Triangle, 2));
    const std::vector<float> rebuilt = fresh.compute(s);
    // A refitted tree has looser nodes than a rebuilt one, so the two differ a little, never much.
    EXPECT_LT(meanAbs(refitted, rebuilt), 0.01);
}

TEST(Occlusion, BadMeshesGiveValidResults) {
    auto finite01 = [](const std::vector<float>& a) {
        for (float v : a)
            if (!(v >= 0.0f && v <= 1.0f)) return false;
        return true;
    };
    std::vector<io::Mesh> meshes;
    meshes.push_back({});  // 0 vertices
    io::Mesh tri;
    tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
    tri.indices = {0, 2, 1};
    meshes.push_back(tri);  // a single triangle
    io::Mesh zero = tri;
    zero.positions.push_back({2, 2, 2});
    zero.indices.insert(zero.indices.end(), {3, 3, 3, 0, 1, 1, 0, 0, 0});  // zero-area and collapsed
    meshes.push_back(zero);
    io::Mesh dup = tri;
    dup.positions.insert(dup.positions.end(), tri.positions.begin(), tri.positions.end());
    dup.indices.insert(dup.indices.end(), {3, 5, 4, 0, 2, 1});  // duplicate vertices and faces
    meshes.push_back(dup);
    io::Mesh fan = tri;  // non-manifold: four triangles on one edge
    fan.positions.insert(fan.positions.end(), {{0, 1, 0}, {0, -1, 0}, {-1, 0, 0}});
    fan.indices.insert(fan.indices.end(), {0, 2, 3, 0, 4, 2, 0, 2, 5});
    meshes.push_back(fan);
    io::Mesh collinear;
    collinear.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    collinear.indices = {0, 1, 2};
    meshes.push_back(collinear);
    for (const io::Mesh& m : meshes)
        for (Method method : {Method::Pairs, Method::Tree})
            for (ShadowModel sm : {ShadowModel::Bunnell, ShadowModel::Disc, ShadowModel::Triangle}) {
                const auto a = solve(m, settingsFor(method, sm, 3));
                EXPECT_EQ(a.size(), m.positions.size());
                EXPECT_TRUE(finite01(a)) << m.positions.size() << " vertices";
            }
    io::Mesh broken = tri;
    broken.indices = {0, 1, 7};
    EXPECT_THROW(solve(broken, {}), Error);
    broken.indices = {0, 1};
    EXPECT_THROW(solve(broken, {}), Error);
    Settings bad;
    bad.passes = 4;
    EXPECT_THROW(validate(bad), Error);
    bad = {};
    bad.opening = 0.5f;
    EXPECT_THROW(validate(bad), Error);
}

TEST(RayTraced, AnalyticConfigurations) {
    // Open plane: 1. Sphere from inside: 0. Ray-traced AO of a vertex at the centre of a square floor
    // under an infinite-ish ceiling-less box is not analytic, so the groove is checked by ordering.
    const io::Mesh plane = io::planeGrid(2.0f, 9);
    const auto open = rayTracedAccessibility(Surfels(plane.positions, plane.indices));
    for (float v : open.accessibility) EXPECT_NEAR(v, 1.0f, 1e-6f);
    io::Mesh sphere = io::uvSphere(1.0f, 16, 32);
    io::flipInsideOut(sphere);
    const auto inside = rayTracedAccessibility(Surfels(sphere.positions, sphere.indices));
    for (float v : inside.accessibility) EXPECT_NEAR(v, 0.0f, 1e-6f);
    EXPECT_LE(inside.maxStandardError, 0.005f);

    // A vertex at the bottom of a square well of depth h and half-width w over a plane: cosine-weighted
    // visibility of the opening is the form factor of a square, known in closed form.
    const float w = 0.5f, h = 1.0f;
    io::Mesh floor = io::planeGrid(2 * w, 3);  // centre vertex index 4
    io::Mesh well = floor;
    auto addQuad = [&](glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
        const auto base = static_cast<std::uint32_t>(well.positions.size());
        well.positions.insert(well.positions.end(), {a, b, c, d});
        // Outward-facing walls: the centre sees their back faces, which block (the default side).
        well.indices.insert(well.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
    };
    addQuad({-w, 0, -w}, {w, 0, -w}, {w, h, -w}, {-w, h, -w});
    addQuad({w, 0, w}, {-w, 0, w}, {-w, h, w}, {w, h, w});
    addQuad({-w, 0, w}, {-w, 0, -w}, {-w, h, -w}, {-w, h, w});
    addQuad({w, 0, -w}, {w, 0, w}, {w, h, w}, {w, h, -w});
    const Surfels ws(well.positions, well.indices);
    const auto rt = rayTracedAccessibility(ws);
    // Form factor of a square of side 2w at height h, centred above: 4 * F(rectangle a x b at corner),
    // F = 1/(2 pi) (A/sqrt(1+A^2) atan(B/sqrt(1+A^2)) + B/sqrt(1+B^2) atan(A/sqrt(1+B^2))), A = w/h = B.
    const double A = w / h, s1 = std::sqrt(1 + A * A);
    const double quarter = (2 * A / s1 * std::atan(A / s1)) / (2 * 3.14159265358979);
    const std::uint32_t centre = ws.vertexToSurfel()[4];
    EXPECT_NEAR(rt.accessibility[centre], 4 * quarter, 0.01);
    // The exact triangle model gets the same closed form (the walls are the only occluders).
    Occlusion occ(settingsFor(Method::Pairs, ShadowModel::Triangle, 1));
    occ.setSettings([&] {
        Settings st = settingsFor(Method::Pairs, ShadowModel::Triangle, 1);
        st.nearDistance = 100.0f;
        return st;
    }());
    EXPECT_NEAR(occ.compute(ws)[centre], 4 * quarter, 0.01);
}

TEST(RayTraced, SurfelMethodsAgainstEmbreeOnShippedModels) {
    // The table behind the defaults (docs/ambient-occlusion.md): mean absolute error against Embree per
    // pass count, shadow model and pass blend. The default settings must be within 0.05 on both models.
    for (const char* name : {"bunny", "suzanne"}) {
        const io::Mesh mesh = io::readMesh(std::string(ARLIGHT_ASSET_DIR "/models/") + name + ".obj");
        const Surfels s(mesh.positions, mesh.indices);
        const auto t0 = std::chrono::steady_clock::now();
        const RayTraceResult truth = rayTracedAccessibility(s);
        const double rtSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("%s: %zu surfels, Embree %.0f rays (%.1f s), max standard error %.4f\n", name, s.size(),
                    truth.totalRays, rtSeconds, truth.maxStandardError);
        EXPECT_LE(truth.maxStandardError, 0.005f);
        for (ShadowModel sm : {ShadowModel::Bunnell, ShadowModel::Disc, ShadowModel::Triangle}) {
            Occlusion occ(settingsFor(Method::Pairs, sm, 3));
            occ.compute(s);
            const auto& p = occ.passes();
            std::printf("  %-8s pass1 %.4f pass2 %.4f pass3 %.4f", toString(sm),
                        meanAbs(p[0], truth.accessibility), meanAbs(p[1], truth.accessibility),
                        meanAbs(p[2], truth.accessibility));
            for (PassBlend b : {PassBlend::Average, PassBlend::Weighted, PassBlend::MinMax}) {
                std::vector<float> b12(s.size()), b23(s.size());
                for (std::size_t i = 0; i < s.size(); ++i) {
                    b12[i] = blendPasses(p[0][i], p[1][i], b);
                    b23[i] = blendPasses(p[1][i], p[2][i], b);
                }
                std::printf("  %s(1,2) %.4f (2,3) %.4f", toString(b), meanAbs(b12, truth.accessibility),
                            meanAbs(b23, truth.accessibility));
            }
            std::printf("\n");
        }
        Occlusion def;
        const double err = meanAbs(def.compute(s), truth.accessibility);
        std::printf("  default (tree, %s, %d passes, %s): %.4f\n", toString(def.settings().shadow),
                    def.settings().passes, toString(def.settings().blend), err);
        EXPECT_LT(err, 0.05) << name;
    }
}

TEST(Occlusion, TreeBlendDoesNotPopUnderMotion) {
    // A ball moving in small steps over a plane: the plane's occlusion must change smoothly. The largest
    // step-to-step change of any vertex with the blend band stays near all pairs'; without the band
    // (a hard switch between a node and its children) it jumps.
    const io::Mesh ball = io::uvSphere(0.3f, 12, 24);
    const io::Mesh plane = io::planeGrid(3.0f, 41);
    auto scene = [&](float x) {
        io::Mesh m = plane;
        const auto base = static_cast<std::uint32_t>(m.positions.size());
        for (const glm::vec3& p : ball.positions) m.positions.push_back(p + glm::vec3(x, 0.45f, 0.1f));
        for (std::uint32_t i : ball.indices) m.indices.push_back(base + i);
        return m;
    };
    auto maxJump = [&](Method method, float band) {
        Settings st = settingsFor(method, ShadowModel::Disc, 1);
        st.blendBand = band;
        io::Mesh m = scene(-1.0f);
        Surfels s(m.positions, m.indices);
        Occlusion occ(st);
        std::vector<float> prev = occ.compute(s);
        double jump = 0;
        for (int k = 1; k <= 100; ++k) {
            m = scene(-1.0f + 0.02f * k);
            s.update(m.positions);
            const std::vector<float> cur = occ.compute(s);
            for (std::size_t i = 0; i < plane.positions.size(); ++i)
                jump = std::max(jump, static_cast<double>(std::abs(cur[i] - prev[i])));
            prev = cur;
        }
        return jump;
    };
    const double pairs = maxJump(Method::Pairs, 0.5f), smooth = maxJump(Method::Tree, 0.5f),
                 hard = maxJump(Method::Tree, 0.0f);
    std::printf("largest step change: pairs %.4f, tree with blend band %.4f, tree without %.4f\n", pairs,
                smooth, hard);
    EXPECT_LT(smooth, 1.5 * pairs + 2e-3);
    EXPECT_GT(hard, smooth);
}

TEST(RayTraced, MaximumDistance) {
    // Occluders beyond the maximum distance do not count: seen from inside a closed sphere, a tiny maximum
    // distance leaves every vertex open, and 0.5 blocks only the chords shorter than that.
    io::Mesh sphere = io::uvSphere(1.0f, 16, 32);
    io::flipInsideOut(sphere);
    const Surfels s(sphere.positions, sphere.indices);
    RayTraceSettings st;
    st.maxDistance = 1e-4f;
    const auto open = rayTracedAccessibility(s, st);
    double mean = std::accumulate(open.accessibility.begin(), open.accessibility.end(), 0.0) / s.size();
    EXPECT_GT(mean, 0.99);
    st.maxDistance = 0.5f;  // rays near the tangent plane hit within 0.5, steep ones do not
    const auto partial = rayTracedAccessibility(s, st);
    mean = std::accumulate(partial.accessibility.begin(), partial.accessibility.end(), 0.0) / s.size();
    // A chord of length L from a point on the unit sphere leaves at angle theta from the tangent plane
    // with L = 2 sin(theta); L < 0.5 is sin(theta) < 0.25: cosine-weighted fraction 1 - sin^2 = 0.9375 open.
    EXPECT_NEAR(mean, 1.0 - 0.0625, 0.01);
}

TEST(RayTraced, OtherReceiversSeeTheMeshAsACap) {
    // A ball of radius R centred h above a ground point hides a cap of half-angle asin(R / h) around the
    // point's normal: the cosine-weighted hidden share is sin^2 = (R / h)^2.
    const io::Mesh ball = io::uvSphere(0.5f, 64, 128);
    std::vector<glm::vec3> moved;
    for (const glm::vec3& p : ball.positions) moved.push_back(p + glm::vec3(0.0f, 2.0f, 0.0f));
    const ao::Surfels s(moved, ball.indices);
    const std::vector<glm::vec3> points{glm::vec3(0.0f), glm::vec3(10.0f, 0.0f, 0.0f)},
        normals(2, glm::vec3(0.0f, 1.0f, 0.0f));
    ao::RayTraceSettings st;
    st.targetError = 0.002f;
    const ao::RayTraceResult r = ao::rayTracedAccessibilityAt(s, points, normals, st);
    EXPECT_NEAR(r.accessibility[0], 1.0 - 0.25 * 0.25, 0.006);
    EXPECT_NEAR(r.accessibility[1], 1.0 - 0.5 * 0.5 / (100.0 + 4.0) * (2.0 / std::sqrt(104.0)), 0.006)
        << "far away: a small cap near the horizon";
    EXPECT_THROW(ao::rayTracedAccessibilityAt(s, points, std::vector<glm::vec3>(1), st), Error);
    const ao::Surfels none;
    EXPECT_EQ(ao::rayTracedAccessibilityAt(none, points, normals, st).accessibility,
              std::vector<float>(2, 1.0f));
}

TEST(RayTraced, BinnedRaysCountTheCapWhereItIs) {
    // The same ball over a ground point, the rays counted in two regions: the cap around the zenith
    // (directions within 30 degrees of it, where the ball's whole cap of 14.5 degrees lies) and the rest.
    // The shares of the rays are the regions' cosine-weighted shares (sin^2 30 = 0.25 and 0.75), all the
    // blocked rays fall in the cap, and their share is the cap's (R / h)^2 = 1/16.
    const io::Mesh ball = io::uvSphere(0.5f, 64, 128);
    std::vector<glm::vec3> moved;
    for (const glm::vec3& p : ball.positions) moved.push_back(p + glm::vec3(0.0f, 2.0f, 0.0f));
    const ao::Surfels s(moved, ball.indices);
    const glm::vec3 point(0.0f), up(0.0f, 1.0f, 0.0f);
    ao::RayTraceSettings st;
    st.rays = 1 << 14;
    st.bins = 2;
    st.binOf = [](const glm::vec3& d) { return d.y > std::cos(glm::radians(30.0f)) ? 0 : 1; };
    const ao::RayTraceResult r = ao::rayTracedAccessibilityAt(s, std::span(&point, 1), std::span(&up, 1), st);
    ASSERT_EQ(r.binned.size(), 2u);
    EXPECT_NEAR(r.binned[0], 0.25, 0.005);
    EXPECT_NEAR(r.binned[1], 0.75, 0.005);
    EXPECT_NEAR(r.binnedBlocked[0], 1.0 / 16.0, 0.003);
    EXPECT_EQ(r.binnedBlocked[1], 0.0f);
    EXPECT_NEAR(r.binnedBlocked[0], 1.0f - r.accessibility[0], 1e-6);
    ao::RayTraceSettings half = st;
    half.binOf = nullptr;
    EXPECT_THROW(ao::rayTracedAccessibilityAt(s, std::span(&point, 1), std::span(&up, 1), half), Error);
}

TEST(RayTraced, HiddenShareOfALightIsTheCosineWhereItsRaysAreBlocked) {
    // The same ball over a ground point; a "light" of 4096 directions over the zenith's cap of 30 degrees
    // (equal solid angles). The share of its power the ball hides is the mean over the directions of the
    // cosine where they meet the ball: the ball's cap of half-angle asin(1/4) holds a share
    // (1 - cos 14.48) / (1 - cos 30) of the directions, with a mean cosine of (1 + cos 14.48) / 2. A point
    // far away, a receiver facing away from the light and rays culled by a bound that holds the ball hide
    // nothing more.
    const io::Mesh ball = io::uvSphere(0.5f, 64, 128);
    std::vector<glm::vec3> moved;
    for (const glm::vec3& p : ball.positions) moved.push_back(p + glm::vec3(0.0f, 2.0f, 0.0f));
    const ao::Surfels s(moved, ball.indices);
    std::vector<glm::vec3> light;
    const float cosEdge = std::cos(glm::radians(30.0f));
    for (int k = 0; k < 4096; ++k) {
        const float c = 1.0f - (k + 0.5f) / 4096.0f * (1.0f - cosEdge), sn = std::sqrt(1.0f - c * c);
        const float phi = 2.39996323f * static_cast<float>(k);
        light.emplace_back(sn * std::cos(phi), c, sn * std::sin(phi));
    }
    const std::vector<glm::vec3> points{glm::vec3(0.0f), glm::vec3(10.0f, 0.0f, 0.0f)},
        normals(2, glm::vec3(0.0f, 1.0f, 0.0f));
    const std::vector<float> hidden = ao::rayTracedHiddenShare(s, points, normals, light);
    const double cosCap = std::cos(std::asin(0.25));
    const double want = (1.0 - cosCap) / (1.0 - cosEdge) * (1.0 + cosCap) / 2.0;
    EXPECT_NEAR(hidden[0], want, 0.01 * want);
    EXPECT_EQ(hidden[1], 0.0f);
    const glm::vec4 bound(0.0f, 2.0f, 0.0f, 0.51f);
    EXPECT_EQ(ao::rayTracedHiddenShare(s, points, normals, light, &bound), hidden);
    EXPECT_EQ(ao::rayTracedHiddenShare(s, points, std::vector<glm::vec3>(2, glm::vec3(0, -1, 0)), light)[0],
              0.0f)
        << "the light behind the receiver's surface";
    EXPECT_THROW(ao::rayTracedHiddenShare(s, points, std::vector<glm::vec3>(1), light), Error);
}

// A see-through occluder occludes by its opacity (a MASK cut-out's holes, a BLEND surface's alpha): a
// sphere above the middle of a floor takes from the floor's centre in proportion to its triangles'
// opacity (exactly so for far discs and the exact triangles; the disc term is nearly linear in area at
// this distance), nothing at opacity 0, and the CPU reference's triangle near field scales the same.
TEST(Occlusion, SeeThroughTrianglesOccludeByTheirOpacity) {
    io::Mesh scene = io::planeGrid(4.0f, 41);
    const std::uint32_t floorTriangles = static_cast<std::uint32_t>(scene.indices.size() / 3);
    io::Mesh ball = io::uvSphere(0.25f, 12, 24);
    const auto base = static_cast<std::uint32_t>(scene.positions.size());
    for (const glm::vec3& p : ball.positions) scene.positions.push_back(p + glm::vec3(0, 1.0f, 0));
    for (const std::uint32_t i : ball.indices) scene.indices.push_back(base + i);
    std::size_t centre = 0;
    for (std::size_t v = 0; v < base; ++v)
        if (glm::length(scene.positions[v]) < glm::length(scene.positions[centre])) centre = v;
    for (const ShadowModel model : {ShadowModel::Disc, ShadowModel::Triangle}) {
        const Settings st = settingsFor(Method::Pairs, model, 1);
        std::vector<float> taken;
        for (const float opacity : {0.0f, 0.5f, 1.0f}) {
            std::vector<float> o(scene.indices.size() / 3, opacity);
            std::fill(o.begin(), o.begin() + floorTriangles, 1.0f);
            const Surfels s(scene.positions, scene.indices, o);
            Occlusion occ(st);
            taken.push_back(1.0f - s.toVertices(occ.compute(s))[centre]);
        }
        EXPECT_LT(taken[0], 1e-4f) << toString(model) << ": a fully transparent ball occludes nothing";
        EXPECT_GT(taken[2], 0.02f) << toString(model);
        EXPECT_NEAR(taken[1] / taken[2], 0.5f, 0.03f)
            << toString(model) << ": half opaque, half the occlusion";
    }
    EXPECT_THROW(Surfels(scene.positions, scene.indices, std::vector<float>(3, 1.0f)), Error)
        << "one opacity per triangle";
}

TEST(Occlusion, TheNearSearchFindsEveryNearEmitterThroughTheTree) {
    // The triangle model's near emitters, found through the tree (a node skipped when no lane is within its
    // radius plus the reach of its largest disc), against every surfel tried: Suzanne (creases, ears near
    // the head) and a ball just above a floor (emitters of another part near the receiver).
    io::Mesh ball = io::uvSphere(0.5f, 20, 40);
    for (glm::vec3& p : ball.positions) p.y += 0.52f;
    io::Mesh scene = io::planeGrid(3.0f, 48);
    const auto base = static_cast<std::uint32_t>(scene.positions.size());
    scene.positions.insert(scene.positions.end(), ball.positions.begin(), ball.positions.end());
    for (std::uint32_t i : ball.indices) scene.indices.push_back(base + i);
    for (const io::Mesh& mesh : {io::readMesh(ARLIGHT_ASSET_DIR "/models/suzanne.obj"), scene}) {
        const Surfels s(mesh.positions, mesh.indices);
        Occlusion occ(settingsFor(Method::Tree, ShadowModel::Triangle, 1));
        occ.compute(s);
        const float reach = 1.5f * occ.settings().nearDistance;
        std::size_t total = 0;
        for (std::uint32_t i = 0; i < s.size(); ++i) {
            std::vector<std::uint32_t> found = occ.nearEmitters(i);
            std::sort(found.begin(), found.end());
            ASSERT_TRUE(std::adjacent_find(found.begin(), found.end()) == found.end()) << "receiver " << i;
            for (std::uint32_t j = 0; j < s.size(); ++j) {
                const float ratio =
                    glm::length(s.position(j) - s.position(i)) / std::sqrt(s.area()[j] / PI_F);
                const bool listed = std::binary_search(found.begin(), found.end(), j);
                const bool near = j == i || ratio < reach * (1.0f - 1e-4f);
                const bool far = j != i && !(ratio < reach * (1.0f + 1e-4f));
                ASSERT_FALSE((near && !listed) || (far && listed)) << "receiver " << i << ", emitter " << j;
            }
            total += found.size();
        }
        std::printf("%zu surfels: %.1f near emitters each\n", s.size(),
                    static_cast<double>(total) / s.size());
    }
}
