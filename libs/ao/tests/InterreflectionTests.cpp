// Interreflection (Interreflection.h) against the analytic inside of a closed sphere and against a
// ray-traced bounce (Embree, an independent implementation) on a groove and the shipped models; the disc
// ray visibility against Embree's occlusion rays.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <numeric>

#include "arlight/ao/Interreflection.h"
#include "arlight/ao/Occlusion.h"
#include "arlight/ao/RayTraced.h"
#include "arlight/ao/Surfels.h"
#include "arlight/core/Error.h"
#include "arlight/io/MeshIO.h"
#include "arlight/io/Shapes.h"

using namespace arlight;
using namespace arlight::ao;

namespace {

// The tree of the occlusion, and its accessibility (the defaults).
struct Solved {
    Occlusion occlusion;
    std::vector<float> accessibility;
    explicit Solved(const Surfels& s, Settings st = {}) : occlusion(st) {
        accessibility = occlusion.compute(s);
    }
};

// The direct irradiance a sky brighter above gives each surfel, its occlusion applied.
std::vector<glm::vec3> skyDirect(const Surfels& s, std::span<const float> acc) {
    std::vector<glm::vec3> d(s.size());
    for (std::size_t i = 0; i < s.size(); ++i)
        d[i] = acc[i] * glm::vec3(1.0f + 0.8f * s.normal(i).y, 1.0f + 0.5f * s.normal(i).y, 1.0f);
    return d;
}

// Mean of |a - b| over the surfels, relative to the mean of b's luminance over them.
double relativeError(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
    double err = 0.0, ref = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const glm::vec3 d = glm::abs(a[i] - b[i]);
        err += (d.x + d.y + d.z) / 3.0;
        ref += (b[i].x + b[i].y + b[i].z) / 3.0;
    }
    return ref > 0.0 ? err / ref : 0.0;
}

// Mean of the channels' mean over the surfels.
double meanOf(const std::vector<glm::vec3>& v) {
    double s = 0.0;
    for (const glm::vec3& c : v) s += (c.x + c.y + c.z) / 3.0;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

}  // namespace

TEST(Interreflection, InsideAClosedSphereTheBounceIsTheRadiosity) {
    // Inside a closed sphere every direction sees the sphere, so the irradiance it bounces is its radiosity:
    // B = albedo E_direct after one bounce, albedo E_direct (1 + albedo) after two. The discs' form factors
    // cover 96.5% of the hemisphere there (a 32 x 64 sphere); the gather scales them to the blocked part,
    // all of it, so the result is exact.
    io::Mesh sphere = io::uvSphere(1.0f, 32, 64);
    io::flipInsideOut(sphere);
    const Surfels s(sphere.positions, sphere.indices);
    Settings front;
    front.emitterSide = EmitterSide::Front;
    front.passes = 1;
    const Solved solved(s, front);
    const double meanAcc =
        std::accumulate(solved.accessibility.begin(), solved.accessibility.end(), 0.0) / s.size();
    EXPECT_LT(meanAcc, 0.06);
    const glm::vec3 e0(2.0f, 1.0f, 0.5f);
    const std::vector<glm::vec3> direct(s.size(), e0), albedo(s.size(), glm::vec3(0.5f));
    const std::vector<float> closed(s.size(), 0.0f);
    for (int bounces : {1, 2}) {
        InterreflectionSettings st;
        st.bounces = bounces;
        const std::vector<glm::vec3> e =
            bounceIrradiance(s, solved.occlusion.tree(), closed, direct, albedo, st);
        const glm::vec3 want = 0.5f * e0 * (bounces == 1 ? 1.0f : 1.5f);
        for (std::size_t i = 0; i < s.size(); ++i)
            for (int c = 0; c < 3; ++c) ASSERT_NEAR(e[i][c], want[c], 0.005f * want[c]) << "surfel " << i;
    }
    // The ray-traced reference agrees (every ray meets a front face).
    const std::vector<glm::vec3> radiosity(s.size(), glm::vec3(1.0f, 0.5f, 0.25f));
    const std::vector<glm::vec3> rt = rayTracedBounce(s, radiosity, 64);
    for (std::size_t i = 0; i < s.size(); ++i) ASSERT_NEAR(rt[i].x, 1.0f, 1e-3f);
}

TEST(Interreflection, AFlatPlaneBouncesNothing) {
    const io::Mesh plane = io::planeGrid(2.0f, 16);
    const Surfels s(plane.positions, plane.indices);
    const Solved solved(s);
    const std::vector<glm::vec3> e =
        bounceIrradiance(s, solved.occlusion.tree(), solved.accessibility, skyDirect(s, solved.accessibility),
                         std::vector<glm::vec3>(s.size(), glm::vec3(0.8f)));
    for (const glm::vec3& v : e) ASSERT_LT(glm::length(v), 1e-4f);
}

TEST(Interreflection, BadInputIsRefused) {
    const io::Mesh plane = io::planeGrid(1.0f, 4);
    const Surfels s(plane.positions, plane.indices);
    const Solved solved(s);
    const std::vector<glm::vec3> ones(s.size(), glm::vec3(1.0f));
    EXPECT_THROW(
        bounceIrradiance(s, solved.occlusion.tree(), solved.accessibility, std::vector<glm::vec3>(3), ones),
        Error);
    InterreflectionSettings three;
    three.bounces = 3;
    EXPECT_THROW(bounceIrradiance(s, solved.occlusion.tree(), solved.accessibility, ones, ones, three),
                 Error);
    const std::vector<glm::vec3> two(2, glm::vec3(0.0f, 1.0f, 0.0f));
    EXPECT_THROW(rayTracedBounceAt(s, ones, two, std::span<const glm::vec3>(two).first(1), 8), Error);
    EXPECT_THROW(rayTracedBounceAt(s, std::vector<glm::vec3>(3), two, two, 8), Error);
    EXPECT_THROW(rayTracedBounceAt(s, ones, two, two, 0), Error);
}

TEST(Interreflection, AgainstARayTracedBounceOnShippedModels) {
    // One and two bounces of a sky brighter above, albedo 0.8 (0.8, 0.6, 0.4 for colour bleeding), against
    // Embree gathering the same radiosity (512 rays a surfel). The error is relative to the reference's
    // mean; docs/interreflection.md keeps the table.
    for (const char* name : {"bunny", "suzanne"}) {
        const io::Mesh mesh = io::readMesh(std::string(ARLIGHT_ASSET_DIR "/models/") + name + ".obj");
        const Surfels s(mesh.positions, mesh.indices);
        const Solved solved(s);
        const RayTraceResult truthAo = rayTracedAccessibility(s);
        const std::vector<glm::vec3> direct = skyDirect(s, truthAo.accessibility),
                                     albedo(s.size(), glm::vec3(0.8f, 0.6f, 0.4f));
        std::vector<glm::vec3> radiosity(s.size());
        for (std::size_t i = 0; i < s.size(); ++i) radiosity[i] = albedo[i] * direct[i];
        const std::vector<glm::vec3> truth1 = rayTracedBounce(s, radiosity, 512);
        for (std::size_t i = 0; i < s.size(); ++i) radiosity[i] = albedo[i] * (direct[i] + truth1[i]);
        const std::vector<glm::vec3> truth2 = rayTracedBounce(s, radiosity, 512);
        const std::vector<glm::vec3> ours1 =
            bounceIrradiance(s, solved.occlusion.tree(), solved.accessibility, direct, albedo);
        InterreflectionSettings two;
        two.bounces = 2;
        const std::vector<glm::vec3> ours2 =
            bounceIrradiance(s, solved.occlusion.tree(), solved.accessibility, direct, albedo, two);
        const double err1 = relativeError(ours1, truth1), err2 = relativeError(ours2, truth2);
        // What the bounce adds to the surfels' light, and how far off that leaves their total.
        std::vector<glm::vec3> total(s.size()), ourTotal(s.size());
        for (std::size_t i = 0; i < s.size(); ++i)
            total[i] = direct[i] + truth2[i], ourTotal[i] = direct[i] + ours2[i];
        std::printf(
            "%s: bounce / direct %.3f (Embree %.3f); error of the bounce: one %.3f, two %.3f; of the total "
            "light %.4f (without any bounce %.4f)\n",
            name, meanOf(ours2) / meanOf(direct), meanOf(truth2) / meanOf(direct), err1, err2,
            relativeError(ourTotal, total), relativeError(direct, total));
        EXPECT_LT(err1, 0.2) << name;
        EXPECT_LT(err2, 0.2) << name;
        EXPECT_LT(relativeError(ourTotal, total), 0.25 * relativeError(direct, total)) << name;
    }
}

TEST(Interreflection, DiscVisibilityAgreesWithEmbree) {
    // A ray from every surfel of Suzanne and the bunny toward a few directions: blocked by the discs where
    // Embree's ray from the same point is blocked by the triangles, for nearly all of them.
    for (const char* name : {"bunny", "suzanne"}) {
        const io::Mesh mesh = io::readMesh(std::string(ARLIGHT_ASSET_DIR "/models/") + name + ".obj");
        const Surfels s(mesh.positions, mesh.indices);
        const Solved solved(s);
        int agree = 0, total = 0, blocked = 0;
        for (glm::vec3 dir :
             {glm::vec3(0, 1, 0), glm::normalize(glm::vec3(1, 1, 1)),
              glm::normalize(glm::vec3(-1, 0.3f, 0.5f)), glm::normalize(glm::vec3(0.2f, -0.4f, -1))}) {
            std::vector<glm::vec3> points, dirs;
            std::vector<std::uint32_t> which;
            for (std::uint32_t i = 0; i < s.size(); ++i) {
                if (!(glm::dot(s.normal(i), dir) > 0.0f)) continue;
                points.push_back(s.position(i) + 0.5f * std::sqrt(s.area()[i] / 3.14159265f) * s.normal(i));
                dirs.push_back(dir);
                which.push_back(i);
            }
            const std::vector<float> rt = rayTracedVisibility(s, points, dirs);
            for (std::size_t k = 0; k < which.size(); ++k) {
                ++total;
                blocked += rt[k] < 0.5f;
                agree += (discVisibility(s, solved.occlusion.tree(), which[k], dir) > 0.5f) == (rt[k] > 0.5f);
            }
        }
        const double rate = static_cast<double>(agree) / total;
        std::printf("%s: disc visibility agrees with Embree on %d of %d rays (%.1f%%; %d blocked)\n", name,
                    agree, total, 100.0 * rate, blocked);
        EXPECT_GT(rate, 0.95) << name;
        EXPECT_GT(blocked, total / 50) << name;  // the directions do meet the mesh
    }
}

TEST(Interreflection, OtherReceiversGatherAsTheSurfelsDo) {
    // bounceAt at the surfels' own points, normals and accessibility gives what one bounce gives them (a
    // surfel's own disc adds nothing to itself); at the centre of a closed sphere, looking up, everything
    // it sees is the sphere: its radiosity.
    const io::Mesh mesh = io::readMesh(ARLIGHT_ASSET_DIR "/models/bunny.obj");
    const Surfels s(mesh.positions, mesh.indices);
    const Solved solved(s);
    const std::vector<glm::vec3> direct = skyDirect(s, solved.accessibility),
                                 albedo(s.size(), glm::vec3(0.8f, 0.6f, 0.4f));
    std::vector<glm::vec3> radiosity(s.size()), points(s.size()), normals(s.size());
    for (std::size_t i = 0; i < s.size(); ++i)
        radiosity[i] = albedo[i] * direct[i], points[i] = s.position(i), normals[i] = s.normal(i);
    const std::vector<glm::vec3> self =
        bounceIrradiance(s, solved.occlusion.tree(), solved.accessibility, direct, albedo);
    const std::vector<glm::vec3> other =
        bounceAt(s, solved.occlusion.tree(), radiosity, points, normals, solved.accessibility);
    for (std::size_t i = 0; i < s.size(); ++i)
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(other[i][c], self[i][c], 1e-5f + 1e-5f * self[i][c]) << i;

    io::Mesh sphere = io::uvSphere(1.0f, 32, 64);
    io::flipInsideOut(sphere);
    const Surfels inside(sphere.positions, sphere.indices);
    const Solved closed(inside);
    const std::vector<glm::vec3> b(inside.size(), glm::vec3(0.3f, 0.2f, 0.1f));
    const glm::vec3 centre(0.0f), up(0.0f, 1.0f, 0.0f);
    const float hidden = 0.0f;
    const std::vector<glm::vec3> e = bounceAt(inside, closed.occlusion.tree(), b, std::span(&centre, 1),
                                              std::span(&up, 1), std::span(&hidden, 1));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(e[0][c], b[0][c], 0.005f * b[0][c]);
    EXPECT_THROW(bounceAt(inside, closed.occlusion.tree(), b, std::span(&centre, 1), std::span(&up, 1), {}),
                 Error);
}

TEST(Interreflection, DiscEmittersGiveTheFormFactorOfADisc) {
    // A small receiver facing down at height h over the axis of a disc of radius R that emits B from its
    // upper face, cut into square cells: the irradiance on the axis is B R^2 / (R^2 + h^2).
    constexpr float e = 0.002f, h = 0.3f, R = 0.5f, cell = 0.01f;
    const std::vector<glm::vec3> positions = {{-e, h, -e}, {e, h, -e}, {e, h, e}, {-e, h, e}};
    const std::vector<std::uint32_t> indices = {0, 1, 2, 0, 2, 3};
    const Surfels s(positions, indices);
    ASSERT_LT(s.normal(0).y, -0.99f);
    DiscEmitters d;
    for (float x = -R + 0.5f * cell; x < R; x += cell)
        for (float z = -R + 0.5f * cell; z < R; z += cell) {
            if (x * x + z * z > R * R) continue;
            d.positions.emplace_back(x, 0.0f, z);
            d.normals.emplace_back(0.0f, 1.0f, 0.0f);
            d.areas.push_back(cell * cell);
            d.radiosity.emplace_back(2.0f, 1.0f, -0.5f);
        }
    const std::vector<float> open(s.size(), 1.0f), half(s.size(), 0.5f);
    const std::vector<glm::vec3> got = irradianceFromDiscs(s, open, d);
    const float want = R * R / (R * R + h * h);
    for (const glm::vec3& g : got) {
        EXPECT_NEAR(g.x, 2.0f * want, 0.01f * 2.0f * want);
        EXPECT_NEAR(g.z, -0.5f * want, 0.01f * 0.5f * want);
    }
    // The accessibility scales it; a receiver facing away takes nothing.
    EXPECT_NEAR(irradianceFromDiscs(s, half, d)[0].y, 0.5f * got[0].y, 1e-6f);
    for (glm::vec3& n : d.normals) n = -n;
    EXPECT_EQ(irradianceFromDiscs(s, open, d)[0], glm::vec3(0.0f));
    d.areas.pop_back();
    EXPECT_THROW(irradianceFromDiscs(s, open, d), Error);
}

TEST(Interreflection, TheOcclusionsRecordedWalkGivesTheWalkedBounce) {
    // The gather replayed from the occlusion's first pass (Interactions.h) against the tree walked again,
    // for both shadow models' recordings and two bounces; a walk recorded with another opening is not used.
    const io::Mesh mesh = io::readMesh(ARLIGHT_ASSET_DIR "/models/suzanne.obj");
    const Surfels s(mesh.positions, mesh.indices);
    for (ShadowModel model : {ShadowModel::Triangle, ShadowModel::Bunnell}) {
        Settings st;
        st.shadow = model;
        const Solved solved(s, st);
        ASSERT_TRUE(solved.occlusion.interactions().matches(s.size(), st.opening, st.blendBand));
        const std::vector<glm::vec3> direct = skyDirect(s, solved.accessibility),
                                     albedo(s.size(), glm::vec3(0.8f, 0.6f, 0.4f));
        InterreflectionSettings two;
        two.bounces = 2;
        const auto& tree = solved.occlusion.tree();
        const std::vector<glm::vec3> walked =
            bounceIrradiance(s, tree, solved.accessibility, direct, albedo, two);
        const std::vector<glm::vec3> replayed = bounceIrradiance(
            s, tree, solved.accessibility, direct, albedo, two, &solved.occlusion.interactions());
        EXPECT_LT(relativeError(replayed, walked), 1e-5) << toString(model);
        EXPECT_GT(meanOf(walked), 0.01 * meanOf(direct)) << toString(model);
        two.opening = 3.0f;
        EXPECT_FALSE(solved.occlusion.interactions().matches(s.size(), two.opening, two.blendBand));
    }
}

TEST(Interreflection, TheGroundsBounceAgainstARayTracedOne) {
    // The object's light onto a ground it stands on against Embree gathering the same radiosity from the
    // ground points, 1024 rays a point (docs/interreflection.md). Two ways:
    // - the surfels' gather (bounceAt, with the ground's accessibility ray traced as GroundReceiver has it):
    //   0.835x and 0.924x of it, 19.8% and 11.3% of error (with the occlusion's node spread in the gather
    //   too, 0.991x and 1.024x);
    // - what render's ground does since 2026-12-18: the hits of its own 256 rays a vertex, cast for its
    //   occlusion (the same directions at every point, counted per sky region), gathered for the radiosity
    //   (bounceFromHits): 1.002x and 1.001x, 9.4% and 10.7% of error, the noise of 256 rays.
    // The test fails when either gets worse.
    for (const char* name : {"bunny", "suzanne"}) {
        const io::Mesh mesh = io::readMesh(std::string(ARLIGHT_ASSET_DIR "/models/") + name + ".obj");
        const Surfels s(mesh.positions, mesh.indices);
        const Solved solved(s);
        glm::vec3 lo(1e30f), hi(-1e30f);
        for (std::size_t i = 0; i < s.size(); ++i)
            lo = glm::min(lo, s.position(i)), hi = glm::max(hi, s.position(i));
        const glm::vec3 c = 0.5f * (lo + hi);
        const float r = 0.5f * glm::length(hi - lo);
        std::vector<glm::vec3> points, normals;
        for (int j = 0; j < 48; ++j)
            for (int i = 0; i < 48; ++i) {
                points.emplace_back(c.x + r * (-3.0f + 6.0f * (i + 0.5f) / 48.0f), lo.y - 1e-4f,
                                    c.z + r * (-3.0f + 6.0f * (j + 0.5f) / 48.0f));
                normals.emplace_back(0.0f, 1.0f, 0.0f);
            }
        const std::vector<glm::vec3> direct = skyDirect(s, solved.accessibility),
                                     albedo(s.size(), glm::vec3(0.8f));
        InterreflectionSettings two;
        two.bounces = 2;
        const std::vector<glm::vec3> bounce =
            bounceIrradiance(s, solved.occlusion.tree(), solved.accessibility, direct, albedo, two);
        std::vector<glm::vec3> radiosity(s.size());
        for (std::size_t i = 0; i < s.size(); ++i) radiosity[i] = albedo[i] * (direct[i] + bounce[i]);
        RayTraceSettings rt;
        rt.rays = 256;
        rt.bins = 8;
        rt.binOf = [](const glm::vec3& d) {
            return d.x > 0.0f ? (d.z > 0.0f ? 0 : 1) : (d.z > 0.0f ? 2 : 3);
        };
        rt.recordHits = true;
        const RayTraceResult acc = rayTracedAccessibilityAt(s, points, normals, rt);
        const std::vector<glm::vec3> ours =
            bounceAt(s, solved.occlusion.tree(), radiosity, points, normals, acc.accessibility, two);
        const std::vector<glm::vec3> hits = bounceFromHits(s, acc, radiosity);
        const std::vector<glm::vec3> truth = rayTracedBounceAt(s, radiosity, points, normals, 1024);
        const double ratio = meanOf(ours) / meanOf(truth), err = relativeError(ours, truth);
        const double hitRatio = meanOf(hits) / meanOf(truth), hitErr = relativeError(hits, truth);
        std::printf(
            "%s: the ground's bounce against Embree: the gather %.3f, error %.3f; its rays' hits %.3f, "
            "error %.3f (of the mean)\n",
            name, ratio, err, hitRatio, hitErr);
        EXPECT_GT(ratio, std::string(name) == "bunny" ? 0.82 : 0.91) << name;
        EXPECT_LT(ratio, 1.1) << name;
        EXPECT_LT(err, std::string(name) == "bunny" ? 0.21 : 0.125) << name;
        EXPECT_NEAR(hitRatio, 1.0, 0.02) << name;
        // (Its error is the rays' noise: 256 a point against 1024.)
        EXPECT_LT(hitErr, std::min(err, 0.12)) << name;
    }
    // A point 1 above a wide plane of uniform radiosity B, facing it, takes B times the part of its cosine
    // hemisphere the plane fills (1 - 1 / (1 + (s/2)^2) for a disc of diameter s; a 1000-wide square is
    // within 1e-5 of 1). From below, its back faces send nothing.
    const io::Mesh quad = io::planeGrid(1000.0f, 2);
    const Surfels q(quad.positions, quad.indices);
    const glm::vec3 b(0.3f, 0.5f, 0.7f);
    RayTraceSettings facing;
    facing.rays = 256;
    facing.recordHits = true;
    const std::vector<glm::vec3> above{glm::vec3(0.0f, 1.0f, 0.0f)}, down{glm::vec3(0.0f, -1.0f, 0.0f)};
    const glm::vec3 e = bounceFromHits(q, rayTracedAccessibilityAt(q, above, down, facing),
                                       std::vector<glm::vec3>(q.size(), b))[0];
    EXPECT_NEAR(e.x, b.x, 1e-3f);
    EXPECT_NEAR(e.z, b.z, 1e-3f);
    const std::vector<glm::vec3> under{glm::vec3(0.0f, -1.0f, 0.0f)}, upward{glm::vec3(0.0f, 1.0f, 0.0f)};
    EXPECT_EQ(bounceFromHits(q, rayTracedAccessibilityAt(q, under, upward, facing),
                             std::vector<glm::vec3>(q.size(), b))[0],
              glm::vec3(0.0f));
    // Recorded hits are needed, and one radiosity per surfel.
    const std::vector<glm::vec3> below{glm::vec3(0.0f, -1.0f, 0.0f)}, up{glm::vec3(0.0f, 1.0f, 0.0f)};
    EXPECT_THROW(bounceFromHits(q, rayTracedAccessibilityAt(q, below, up), std::vector<glm::vec3>(q.size())),
                 Error);
    RayTraceSettings keep;
    keep.rays = 64;
    keep.recordHits = true;
    EXPECT_THROW(bounceFromHits(q, rayTracedAccessibilityAt(q, below, up, keep), {}), Error);
}
