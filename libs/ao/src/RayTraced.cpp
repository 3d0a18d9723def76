#include "arlight/ao/RayTraced.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <glm/geometric.hpp>
#include <memory>
#include <string>

#include "arlight/core/Error.h"
#include "arlight/core/Parallel.h"

namespace arlight::ao {

namespace {

constexpr double PI_D = 3.14159265358979323846;

struct DeviceDeleter {
    void operator()(RTCDeviceTy* d) const { rtcReleaseDevice(d); }
};
struct SceneDeleter {
    void operator()(RTCSceneTy* s) const { rtcReleaseScene(s); }
};

void check(RTCDevice device, const char* what) {
    const RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE)
        throw Error(std::string("ao: Embree failed to ") + what + " (error " + std::to_string(e) + ")");
}

// Orthonormal basis around n (Duff et al. 2017).
void basis(glm::vec3 n, glm::vec3& t, glm::vec3& b) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float c = n.x * n.y * a;
    t = glm::vec3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
    b = glm::vec3(c, sign + n.y * n.y * a, -n.y);
}

// Hash to [0, 1) for the per-surfel sequence shift.
float hashUnit(std::uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return static_cast<float>(x >> 8) * (1.0f / 16777216.0f);
}

}  // namespace

namespace {

void checkSettings(const RayTraceSettings& st) {
    if (st.rays < 0 || (st.rays == 0 && !(st.targetError > 0.0f)) || st.minRays < 1 ||
        st.maxRays < st.minRays)
        throw Error("ao: ray count must be positive (or 0 with a positive target error)");
    if ((st.bins > 0) != static_cast<bool>(st.binOf) || st.bins < 0)
        throw Error("ao: binning the rays needs both the number of regions and the region of a direction");
}

// The scene: the surfels' own welded triangles (null when there are none).
struct EmbreeScene {
    std::unique_ptr<RTCDeviceTy, DeviceDeleter> device;
    std::unique_ptr<RTCSceneTy, SceneDeleter> scene;
};

EmbreeScene buildScene(const Surfels& s) {
    EmbreeScene e;
    const std::size_t n = s.size(), triCount = s.triangles().size() / 3;
    if (n == 0 || triCount == 0) return e;
    e.device.reset(rtcNewDevice(nullptr));
    if (!e.device) throw Error("ao: cannot create an Embree device");
    e.scene.reset(rtcNewScene(e.device.get()));
    rtcSetSceneBuildQuality(e.scene.get(), RTC_BUILD_QUALITY_HIGH);
    RTCGeometry geom = rtcNewGeometry(e.device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), n));
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triCount));
    check(e.device.get(), "allocate geometry");
    for (std::size_t i = 0; i < n; ++i)
        vb[3 * i] = s.px()[i], vb[3 * i + 1] = s.py()[i], vb[3 * i + 2] = s.pz()[i];
    std::copy(s.triangles().begin(), s.triangles().end(), ib);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(e.scene.get(), geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(e.scene.get());
    check(e.device.get(), "build the scene");
    return e;
}

// Malley's method: (u1, u2) uniform on the disc, projected up to the hemisphere about n (cosine-weighted).
glm::vec3 cosineDirection(float u1, float u2, const glm::vec3& t, const glm::vec3& b, const glm::vec3& n) {
    const float rad = std::sqrt(u1), phi = 2.0f * static_cast<float>(PI_D) * u2;
    const float x = rad * std::cos(phi), y = rad * std::sin(phi);
    const float z = std::sqrt(std::max(0.0f, 1.0f - u1));
    return x * t + y * b + z * n;
}

// Whether the ray from `origin` along `dir` meets a triangle within `maxDistance`.
bool occluded(const EmbreeScene& e, RTCIntersectContext& ctx, const glm::vec3& origin, const glm::vec3& dir,
              float maxDistance) {
    RTCRay ray{};
    ray.org_x = origin.x, ray.org_y = origin.y, ray.org_z = origin.z;
    ray.dir_x = dir.x, ray.dir_y = dir.y, ray.dir_z = dir.z;
    ray.tnear = 0.0f;
    ray.tfar = maxDistance;
    ray.mask = 0xFFFFFFFFu;
    ray.time = 0.0f;
    ray.flags = 0;
    rtcOccluded1(e.scene.get(), &ctx, &ray);
    return ray.tfar == -std::numeric_limits<float>::infinity();
}

// Where the ray from `origin` along `dir` first meets a triangle, if it does.
bool nearestHit(const EmbreeScene& e, RTCIntersectContext& ctx, const glm::vec3& origin, const glm::vec3& dir,
                float maxDistance, RTCRayHit& rh) {
    rh = RTCRayHit{};
    rh.ray.org_x = origin.x, rh.ray.org_y = origin.y, rh.ray.org_z = origin.z;
    rh.ray.dir_x = dir.x, rh.ray.dir_y = dir.y, rh.ray.dir_z = dir.z;
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = maxDistance;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(e.scene.get(), &ctx, &rh);
    return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
}

// Whether a ray along `dir` meets triangle t's front face (its corners in Surfels::triangles' winding).
bool frontFace(const Surfels& s, std::uint32_t t, const glm::vec3& dir) {
    const std::uint32_t* c = &s.triangles()[static_cast<std::size_t>(t) * 3];
    const glm::vec3 face =
        glm::cross(s.position(c[1]) - s.position(c[0]), s.position(c[2]) - s.position(c[0]));
    return glm::dot(face, dir) < 0.0f;
}

// The radiosity at a hit, interpolated from its triangle's corners.
glm::vec3 hitRadiosity(const Surfels& s, const RayHit& h, std::span<const glm::vec3> radiosity) {
    const std::uint32_t* c = &s.triangles()[static_cast<std::size_t>(h.triangle) * 3];
    return (1.0f - h.u - h.v) * radiosity[c[0]] + h.u * radiosity[c[1]] + h.v * radiosity[c[2]];
}

// Cosine-weighted rays from `count` receivers; receiver(i, origin, normal) gives each one's ray origin
// (already lifted off its surface) and unit normal.
template <class Receiver>
RayTraceResult trace(const Surfels& s, const EmbreeScene& e, std::size_t count, Receiver&& receiver,
                     const RayTraceSettings& st) {
    RayTraceResult result;
    result.accessibility.assign(count, 1.0f);
    result.rays.assign(count, 0);
    result.binned.assign(count * static_cast<std::size_t>(st.bins), 0.0f);
    result.binnedBlocked = result.binned;
    if (count == 0 || !e.scene) return result;
    std::atomic<double> totalRays{0.0};
    std::vector<float> stdError(count, 0.0f);
    std::vector<std::vector<RayHit>> hitsOf(st.recordHits ? count : 0);
    const float g = 1.32471795724474602596f;  // plastic number: the R2 sequence
    const float a1 = 1.0f / g, a2 = 1.0f / (g * g);
    parallelFor(
        static_cast<std::int64_t>(count),
        [&](std::int64_t i) {
            glm::vec3 origin, nrm;
            receiver(static_cast<std::size_t>(i), origin, nrm);
            glm::vec3 t, b;
            basis(nrm, t, b);
            // With bins, every receiver shares one set of directions about its normal: neighbours' counts in
            // a region then change smoothly as the blocker moves across it, not by each one's own noise.
            const std::uint32_t which = st.bins > 0 ? 0u : static_cast<std::uint32_t>(i);
            const float shift1 = hashUnit(which * 2 + st.seed * 7919u);
            const float shift2 = hashUnit(which * 2 + 1 + st.seed * 7919u);
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            int cast = 0, hits = 0;
            const std::size_t k = static_cast<std::size_t>(st.bins);
            std::vector<int> all(k, 0), blocked(k, 0);
            std::vector<RayHit> own;
            const int fixed = st.rays;
            const int batch = 256;
            while (true) {
                const int until = fixed > 0 ? fixed : std::min(cast + batch, st.maxRays);
                for (; cast < until; ++cast) {
                    float u1 = shift1 + a1 * static_cast<float>(cast + 1);
                    float u2 = shift2 + a2 * static_cast<float>(cast + 1);
                    u1 -= std::floor(u1);
                    u2 -= std::floor(u2);
                    const glm::vec3 dir = cosineDirection(u1, u2, t, b, nrm);
                    bool hit = false;
                    if (st.recordHits) {
                        RTCRayHit rh;
                        hit = nearestHit(e, ctx, origin, dir, st.maxDistance, rh);
                        if (hit && frontFace(s, rh.hit.primID, dir))
                            own.push_back({rh.hit.primID, rh.hit.u, rh.hit.v});
                    } else {
                        hit = occluded(e, ctx, origin, dir, st.maxDistance);
                    }
                    hits += hit ? 1 : 0;
                    if (k > 0) {
                        const int bin = st.binOf(dir);
                        if (bin >= 0 && static_cast<std::size_t>(bin) < k) {
                            ++all[static_cast<std::size_t>(bin)];
                            blocked[static_cast<std::size_t>(bin)] += hit ? 1 : 0;
                        }
                    }
                }
                const double pHit = static_cast<double>(hits) / cast;
                const double se = std::sqrt(pHit * (1.0 - pHit) / cast);
                if (fixed > 0 || cast >= st.maxRays || (cast >= st.minRays && se < st.targetError)) {
                    result.accessibility[static_cast<std::size_t>(i)] = static_cast<float>(1.0 - pHit);
                    stdError[static_cast<std::size_t>(i)] = static_cast<float>(se);
                    for (std::size_t c = 0; c < k; ++c) {
                        result.binned[static_cast<std::size_t>(i) * k + c] =
                            static_cast<float>(all[c]) / cast;
                        result.binnedBlocked[static_cast<std::size_t>(i) * k + c] =
                            static_cast<float>(blocked[c]) / cast;
                    }
                    break;
                }
            }
            result.rays[static_cast<std::size_t>(i)] = cast;
            if (st.recordHits) hitsOf[static_cast<std::size_t>(i)] = std::move(own);
            totalRays.fetch_add(static_cast<double>(cast), std::memory_order_relaxed);
        },
        8);
    if (st.recordHits) {
        result.hitStart.assign(1, 0);
        for (std::vector<RayHit>& h : hitsOf) {
            result.hits.insert(result.hits.end(), h.begin(), h.end());
            result.hitStart.push_back(result.hits.size());
        }
    }
    result.totalRays = totalRays.load();
    result.maxStandardError = *std::max_element(stdError.begin(), stdError.end());
    return result;
}

}  // namespace

glm::vec3 rayOrigin(const Surfels& s, std::size_t i) {
    const float lift = 1e-3f * std::sqrt(std::max(s.area()[i], 1e-12f) / static_cast<float>(PI_D));
    return s.position(i) + lift * s.normal(i);
}

RayTraceResult rayTracedAccessibility(const Surfels& s, const RayTraceSettings& st) {
    checkSettings(st);
    const EmbreeScene scene = buildScene(s);
    return trace(
        s, scene, scene.scene ? s.size() : 0,
        [&](std::size_t i, glm::vec3& origin, glm::vec3& nrm) {
            nrm = s.normal(i);
            origin = rayOrigin(s, i);
        },
        st);
}

RayTraceResult rayTracedAccessibilityAt(const Surfels& occluders, std::span<const glm::vec3> points,
                                        std::span<const glm::vec3> normals, const RayTraceSettings& st) {
    checkSettings(st);
    if (points.size() != normals.size()) throw Error("ao: one normal per receiver point");
    const EmbreeScene scene = buildScene(occluders);
    RayTraceResult r = trace(
        occluders, scene, points.size(),
        [&](std::size_t i, glm::vec3& origin, glm::vec3& nrm) {
            nrm = glm::normalize(normals[i]);
            origin = points[i] + 1e-5f * nrm;
        },
        st);
    if (!scene.scene) {
        r.accessibility.assign(points.size(), 1.0f);
        r.rays.assign(points.size(), 0);
        r.binned.assign(points.size() * static_cast<std::size_t>(st.bins), 0.0f);
        r.binnedBlocked = r.binned;
        if (st.recordHits) r.hitStart.assign(points.size() + 1, 0);
    }
    return r;
}

std::vector<glm::vec3> bounceFromHits(const Surfels& s, const RayTraceResult& traced,
                                      std::span<const glm::vec3> radiosity) {
    if (radiosity.size() != s.size()) throw Error("ao: one radiosity per surfel");
    const std::size_t n = traced.rays.size();
    if (traced.hitStart.size() != n + 1) throw Error("ao: the rays' hits were not recorded");
    std::vector<glm::vec3> out(n, glm::vec3(0.0f));
    for (std::size_t i = 0; i < n; ++i) {
        if (traced.rays[i] == 0) continue;
        glm::vec3 sum(0.0f);
        for (std::size_t h = traced.hitStart[i]; h < traced.hitStart[i + 1]; ++h)
            sum += hitRadiosity(s, traced.hits[h], radiosity);
        out[i] = sum / static_cast<float>(traced.rays[i]);
    }
    return out;
}

std::vector<glm::vec3> rayTracedBounceAt(const Surfels& s, std::span<const glm::vec3> radiosity,
                                         std::span<const glm::vec3> points,
                                         std::span<const glm::vec3> normals, int rays, std::uint32_t seed) {
    if (radiosity.size() != s.size()) throw Error("ao: one radiosity per surfel");
    if (normals.size() != points.size()) throw Error("ao: one normal per receiver point");
    if (rays < 1) throw Error("ao: ray count must be positive");
    // The occlusion's rays (each receiver its own shift of the sequence), their front-face hits kept.
    RayTraceSettings st;
    st.rays = rays;
    st.seed = seed;
    st.recordHits = true;
    const EmbreeScene e = buildScene(s);
    if (!e.scene) return std::vector<glm::vec3>(points.size(), glm::vec3(0.0f));
    const RayTraceResult traced = trace(
        s, e, points.size(),
        [&](std::size_t i, glm::vec3& origin, glm::vec3& nrm) { origin = points[i], nrm = normals[i]; }, st);
    return bounceFromHits(s, traced, radiosity);
}

std::vector<glm::vec3> rayTracedBounce(const Surfels& s, std::span<const glm::vec3> radiosity, int rays,
                                       std::uint32_t seed) {
    if (radiosity.size() != s.size()) throw Error("ao: one radiosity per surfel");
    std::vector<glm::vec3> points(s.size()), normals(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) normals[i] = s.normal(i), points[i] = rayOrigin(s, i);
    return rayTracedBounceAt(s, radiosity, points, normals, rays, seed);
}

std::vector<float> rayTracedVisibility(const Surfels& s, std::span<const glm::vec3> points,
                                       std::span<const glm::vec3> dirs) {
    if (points.size() != dirs.size()) throw Error("ao: one direction per ray origin");
    std::vector<float> out(points.size(), 1.0f);
    const EmbreeScene e = buildScene(s);
    if (!e.scene) return out;
    parallelFor(
        static_cast<std::int64_t>(points.size()),
        [&](std::int64_t k) {
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            const auto i = static_cast<std::size_t>(k);
            if (occluded(e, ctx, points[i], dirs[i], std::numeric_limits<float>::infinity())) out[i] = 0.0f;
        },
        64);
    return out;
}

std::vector<float> rayTracedHiddenShare(const Surfels& s, std::span<const glm::vec3> points,
                                        std::span<const glm::vec3> normals,
                                        std::span<const glm::vec3> directions, const glm::vec4* bound) {
    if (points.size() != normals.size()) throw Error("ao: one normal per receiver");
    std::vector<float> out(points.size(), 0.0f);
    const EmbreeScene e = buildScene(s);
    if (!e.scene || directions.empty()) return out;
    const auto passes = [&](glm::vec3 o, glm::vec3 d) {  // (a ray that misses the bound meets nothing)
        if (!bound) return true;
        const glm::vec3 toCentre = glm::vec3(*bound) - o;
        const float along = std::max(0.0f, glm::dot(toCentre, d));
        return glm::dot(toCentre, toCentre) - along * along <= bound->w * bound->w;
    };
    parallelFor(
        static_cast<std::int64_t>(points.size()),
        [&](std::int64_t k) {
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            const auto i = static_cast<std::size_t>(k);
            double hidden = 0.0;
            for (const glm::vec3& d : directions) {
                const float c = glm::dot(normals[i], d);
                if (c > 0.0f && passes(points[i], d) &&
                    occluded(e, ctx, points[i], d, std::numeric_limits<float>::infinity()))
                    hidden += c;
            }
            out[i] = static_cast<float>(hidden / static_cast<double>(directions.size()));
        },
        16);
    return out;
}

}  // namespace arlight::ao
