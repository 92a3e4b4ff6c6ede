// bench_bvh: our BVH against Embree 3 on the same triangles and the same rays, in the same run.
// Scenes built in code: (a) a UV sphere of 1001 x 500 segments inside a 12-triangle box room,
// (b) a Cornell box of 36 flat triangles with two UV spheres of 225 x 112 segments. Rays: primary
// (512 x 512 pinhole), incoherent (area-weighted origins, cosine directions about the normal that
// faces free space), shadow (surface points to random points on a ceiling light, finite tmax).
// Both libraries trace the identical ray arrays; only the tracing loop is timed (best of a few
// repetitions, since the machine is shared). Embree: RTC_BUILD_QUALITY_MEDIUM, rtcIntersect1 and
// rtcOccluded1. Usage: bench_bvh [--json FILE] [--repeat N] [--layout wide8|wide4|binary] [--build-only]
// [--embree-robust] [--embree-config STRING] (--build-only: only the builds, to profile them with
// perf record; --embree-robust: Embree with RTC_SCENE_FLAG_ROBUST, its watertight triangle test and
// conservative box tests, the closest match to what our BVH guarantees, to show what that costs;
// --embree-config: Embree's device configuration, e.g. "isa=sse4.2" for its SSE kernels and BVH4,
// to compare at the same vector width as our Wide4 layout, or "verbose=1" to see the BVH it builds).
#include "common/bvh/bvh.hpp"
#include "common/rng.hpp"

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#ifdef RIS_HAVE_EMBREE
#include <embree3/rtcore.h>
#endif

using namespace ris;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct BenchScene {
  std::string name;
  std::vector<Triangle> tris;
  Triangle light[2];  // the ceiling light, two triangles
  Vec3 eye, look_at;
};

// A UV sphere: `seg` segments around, `rings` from pole to pole, wound to face outward.
void add_uv_sphere(std::vector<Triangle>& out, Vec3 c, float r, int seg, int rings) {
  auto point = [&](int i, int j) {
    float theta = kPi * float(j) / rings, phi = 2.0f * kPi * float(i % seg) / seg;
    return c + r * Vec3(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
  };
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < seg; ++i) {
      Vec3 a = point(i, j), b = point(i + 1, j), d = point(i, j + 1), e = point(i + 1, j + 1);
      if (j > 0) out.push_back({a, b, e});
      if (j < rings - 1) out.push_back({a, e, d});
    }
}

// An axis-aligned box as 12 triangles, facing outward (inward when `inward`).
void add_box(std::vector<Triangle>& out, Vec3 lo, Vec3 hi, bool inward) {
  auto corner = [&](int k) { return Vec3(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z); };
  const int faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& f : faces) {
    Vec3 a = corner(f[0]), b = corner(f[1]), c = corner(f[2]), d = corner(f[3]);
    if (!inward) std::swap(b, d);  // the corner order above winds every face to face into the box
    out.push_back({a, b, c});
    out.push_back({a, c, d});
  }
}

BenchScene sphere_in_room() {
  BenchScene s;
  s.name = "sphere_in_room";
  add_uv_sphere(s.tris, Vec3(0), 1.0f, 1001, 500);
  add_box(s.tris, Vec3(-2), Vec3(2), true);
  s.light[0] = {Vec3(-0.5f, 1.999f, -0.5f), Vec3(0.5f, 1.999f, -0.5f), Vec3(0.5f, 1.999f, 0.5f)};
  s.light[1] = {Vec3(-0.5f, 1.999f, -0.5f), Vec3(0.5f, 1.999f, 0.5f), Vec3(-0.5f, 1.999f, 0.5f)};
  s.eye = Vec3(0.3f, 0.4f, -1.95f);
  s.look_at = Vec3(0);
  return s;
}

BenchScene cornell_spheres() {
  BenchScene s;
  s.name = "cornell_spheres";
  // Room (floor, ceiling, back, left, right: 10 triangles), two blocks (24), the light (2).
  std::vector<Triangle> room;
  add_box(room, Vec3(-1, 0, -1), Vec3(1, 2, 1), true);
  for (size_t i = 0; i < room.size(); ++i)
    if (i / 2 != 4) s.tris.push_back(room[i]);  // drop the front face (z = -1): the camera looks in
  add_box(s.tris, Vec3(-0.7f, 0, -0.2f), Vec3(-0.1f, 1.2f, 0.5f), false);
  add_box(s.tris, Vec3(0.1f, 0, -0.6f), Vec3(0.7f, 0.6f, 0.0f), false);
  s.light[0] = {Vec3(-0.25f, 1.99f, -0.25f), Vec3(0.25f, 1.99f, 0.25f), Vec3(0.25f, 1.99f, -0.25f)};
  s.light[1] = {Vec3(-0.25f, 1.99f, -0.25f), Vec3(-0.25f, 1.99f, 0.25f), Vec3(0.25f, 1.99f, 0.25f)};
  s.tris.push_back(s.light[0]);
  s.tris.push_back(s.light[1]);
  add_uv_sphere(s.tris, Vec3(-0.4f, 1.5f, 0.1f), 0.3f, 225, 112);
  add_uv_sphere(s.tris, Vec3(0.4f, 0.9f, -0.3f), 0.3f, 225, 112);
  s.eye = Vec3(0, 1, -3.5f);
  s.look_at = Vec3(0, 1, 0);
  return s;
}

struct RaySet {
  std::string name, kind;  // rays: primary | incoherent | shadow; kind: closest | any
  std::vector<Ray> rays;
};

std::vector<Ray> primary_rays(const BenchScene& s, int res) {
  Vec3 f = glm::normalize(s.look_at - s.eye), r = glm::normalize(glm::cross(Vec3(0, 1, 0), f)), u = glm::cross(f, r);
  std::vector<Ray> rays;
  for (int y = 0; y < res; ++y)
    for (int x = 0; x < res; ++x) {
      float px = (x + 0.5f) / res - 0.5f, py = 0.5f - (y + 0.5f) / res;
      rays.push_back(Ray{s.eye, glm::normalize(f + px * r + py * u)});
    }
  return rays;
}

// Area-weighted points on the triangles, as hits (with their error bounds) to spawn rays from.
std::vector<Hit> surface_points(const BenchScene& s, int n, Pcg32& rng) {
  std::vector<double> cdf(s.tris.size());
  double total = 0.0;
  for (size_t i = 0; i < s.tris.size(); ++i) cdf[i] = total += s.tris[i].area();
  std::vector<Hit> hits;
  while (int(hits.size()) < n) {
    double x = rng.next_double() * total;
    size_t i = std::lower_bound(cdf.begin(), cdf.end(), x) - cdf.begin();
    const Triangle& t = s.tris[std::min(i, s.tris.size() - 1)];
    if (!(t.area() > 0.0f)) continue;
    float su = std::sqrt(rng.next_float()), b1 = rng.next_float() * su, b0 = 1.0f - su;
    Hit h;
    h.p = triangle_point(t, TriangleHit{0.0f, b0, b1, 1.0f - b0 - b1}, h.p_error);
    h.ng = t.normal();  // the scenes wind every triangle to face free space
    h.prim = 0;
    hits.push_back(h);
  }
  return hits;
}

std::vector<Ray> incoherent_rays(const std::vector<Hit>& points, Pcg32& rng) {
  std::vector<Ray> rays;
  for (const Hit& h : points) {
    float r = std::sqrt(rng.next_float()), phi = 2.0f * kPi * rng.next_float();
    Vec3 local(r * std::cos(phi), r * std::sin(phi), safe_sqrt(1.0f - r * r));
    rays.push_back(spawn_ray(h, Frame(h.ng).to_world(local)));
  }
  return rays;
}

std::vector<Ray> shadow_rays(const BenchScene& s, const std::vector<Hit>& points, Pcg32& rng) {
  std::vector<Ray> rays;
  for (const Hit& h : points) {
    const Triangle& t = s.light[rng.next_bounded(2)];
    float su = std::sqrt(rng.next_float()), b1 = rng.next_float() * su, b0 = 1.0f - su;
    rays.push_back(spawn_ray_to(h, b0 * t.p0 + b1 * t.p1 + (1.0f - b0 - b1) * t.p2));
  }
  return rays;
}

double thread_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// CPU time of the whole process (all threads, Embree's TBB workers included).
double process_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct Timing {
  double wall = kInfinity;  // the figure reported: wall-clock time of the tracing loop
  double cpu = kInfinity;   // CPU time summed over the threads (robust when the machine is busy)
};

// Runs body(first, last) over [0, n) on `threads` threads; keeps the best wall and CPU times.
// The rays are handed out in chunks by an atomic counter (a static half each would leave one thread
// idle whenever its half is cheaper, or its core busier, than the other's). The threads are started
// and wait at a gate before the clock starts, so thread creation is not timed; each writes its CPU
// time into its own cache line (no false sharing).
template <typename Body>
void timed_parallel(size_t n, int threads, Timing& best, Body&& body) {
  constexpr size_t kChunk = 1024;
  struct alignas(64) PerThread {
    double cpu = 0.0;
  };
  std::vector<PerThread> cpu(threads);
  std::atomic<size_t> next{0};
  std::atomic<int> ready{0};
  std::atomic<bool> go{false};
  auto work = [&](int k) {
    ready.fetch_add(1);
    while (!go.load(std::memory_order_acquire)) std::this_thread::yield();
    const double c0 = thread_cpu_seconds();
    for (size_t first; (first = next.fetch_add(kChunk, std::memory_order_relaxed)) < n;)
      body(first, std::min(n, first + kChunk));
    cpu[k].cpu = thread_cpu_seconds() - c0;
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(work, k);
  while (ready.load() < threads - 1) std::this_thread::yield();
  const auto t0 = Clock::now();
  go.store(true, std::memory_order_release);
  work(0);
  for (auto& th : pool) th.join();
  double wall = seconds_since(t0), total = 0.0;
  for (const PerThread& c : cpu) total += c.cpu;
  best.wall = std::min(best.wall, wall);
  best.cpu = std::min(best.cpu, total);
}

#ifdef RIS_HAVE_EMBREE
struct Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  double build_seconds = 0.0;

  Embree(const std::vector<Triangle>& tris, bool robust, const std::string& config) {
    device = rtcNewDevice(config.empty() ? nullptr : config.c_str());
    if (!device) {
      std::fprintf(stderr, "bench_bvh: Embree device creation failed (error %d)\n", int(rtcGetDeviceError(nullptr)));
      std::exit(1);
    }
    auto t0 = Clock::now();
    scene = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
    if (robust) rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * tris.size()));
    auto* idx = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), tris.size()));
    for (size_t i = 0; i < tris.size(); ++i) {
      std::memcpy(v + 9 * i, &tris[i], 9 * sizeof(float));
      for (int k = 0; k < 3; ++k) idx[3 * i + k] = unsigned(3 * i + k);
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene);
    build_seconds = seconds_since(t0);
  }
  ~Embree() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  static RTCRay to_rtc(const Ray& r) {
    RTCRay q;
    q.org_x = r.origin.x, q.org_y = r.origin.y, q.org_z = r.origin.z;
    q.dir_x = r.dir.x, q.dir_y = r.dir.y, q.dir_z = r.dir.z;
    q.tnear = 0.0f, q.tfar = r.tmax, q.time = r.time;
    q.mask = 0xffffffffu, q.id = 0, q.flags = 0;
    return q;
  }
  // t of the closest hit (inf for none), or 0 / 1 for occluded.
  void trace(const std::vector<Ray>& rays, bool any, size_t first, size_t last, std::vector<float>& out) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (size_t i = first; i < last; ++i) {
      if (any) {
        RTCRay q = to_rtc(rays[i]);
        rtcOccluded1(scene, &ctx, &q);
        out[i] = q.tfar < 0.0f ? 1.0f : 0.0f;
      } else {
        RTCRayHit rh;
        rh.ray = to_rtc(rays[i]);
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &ctx, &rh);
        out[i] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? kInfinity : rh.ray.tfar;
      }
    }
  }
};
#endif

void trace_ours(const Bvh& bvh, const std::vector<Ray>& rays, bool any, size_t first, size_t last, std::vector<float>& out) {
  for (size_t i = first; i < last; ++i) {
    if (any) {
      out[i] = bvh.occluded(rays[i]) ? 1.0f : 0.0f;
    } else {
      Hit h;
      out[i] = bvh.intersect(rays[i], h) ? h.t : kInfinity;
    }
  }
}

struct QueryResult {
  std::string rays, kind;
  int threads;
  double mrays, embree_mrays;
  double cpu_mrays, embree_cpu_mrays;  // per CPU-second (table only)
  size_t disagree;
};

struct SceneResult {
  std::string name;
  size_t triangles;
  double build_seconds, embree_build_seconds, bytes_per_triangle;
  double lanes_per_triangle;  // leaves in groups of four: 1 + the padding of each last group
  double build_cpu = kInfinity, embree_build_cpu = kInfinity;  // table only
  double sah_cost = 0.0;                                       // table only
  size_t nodes = 0, binary_nodes = 0;
  int depth = 0;
  std::vector<QueryResult> queries;
};

}  // namespace

int main(int argc, char** argv) {
  std::string json_path;
  int repeat = 3;
  // The triangle tree's layout: by default the fastest this processor runs (binary: the reference loop).
  BvhLayout layout = fastest_bvh_layout();
  std::map<std::string, BvhLayout> layout_names;
  for (BvhLayout l : {BvhLayout::Binary, BvhLayout::Wide4, BvhLayout::Wide8}) layout_names[bvh_layout_name(l)] = l;
  bool build_only = false;
  bool embree_robust = false;
  std::string embree_config;  // rtcNewDevice's configuration string, e.g. "isa=sse4.2"
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--json" && i + 1 < argc) {
      json_path = argv[++i];
    } else if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--layout" && i + 1 < argc && layout_names.count(argv[i + 1])) {
      layout = layout_names.at(argv[++i]);
    } else if (a == "--build-only") {
      build_only = true;
    } else if (a == "--embree-robust") {
      embree_robust = true;
    } else if (a == "--embree-config" && i + 1 < argc) {
      embree_config = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: bench_bvh [--json FILE] [--repeat N] [--layout wide8|wide4|binary] [--build-only] "
                   "[--embree-robust] [--embree-config STRING]\n");
      return 2;
    }
  }
#ifdef RIS_HAVE_EMBREE
  const bool have_embree = true;
  if (embree_robust) std::printf("Embree with RTC_SCENE_FLAG_ROBUST (watertight, conservative)\n");
  if (!embree_config.empty()) std::printf("Embree device configuration \"%s\"\n", embree_config.c_str());
#else
  const bool have_embree = false;
  std::printf("Embree 3 was not found at configure time: only our BVH is measured.\n");
  (void)embree_robust;
  (void)embree_config;
#endif
  const int max_threads = 2;
  std::vector<SceneResult> results;
  BvhLayout bvh_layout = layout;  // as built (wide8 falls back to wide4 without AVX)
  for (BenchScene (*make)() : {sphere_in_room, cornell_spheres}) {
    BenchScene scene = make();
    SceneResult res;
    res.name = scene.name;
    res.triangles = scene.tris.size();
    SceneGeometry geo;
    geo.triangles = scene.tris;
    Bvh bvh;
    res.build_seconds = kInfinity;
    for (int k = 0; k < repeat; ++k) {
      auto t0 = Clock::now();
      double c0 = process_cpu_seconds();
      bvh = Bvh(geo, max_threads, layout);
      res.build_seconds = std::min(res.build_seconds, seconds_since(t0));
      res.build_cpu = std::min(res.build_cpu, process_cpu_seconds() - c0);
    }
    // Everything the triangle part holds: nodes, groups of four (36 bytes a lane, padding included)
    // and the original id of every lane.
    bvh_layout = bvh.layout();
    res.bytes_per_triangle = double(bvh.triangle_bytes()) / bvh.triangle_count();
    res.lanes_per_triangle = double(bvh.triangle_slots()) / bvh.triangle_count();
    res.nodes = bvh.node_count();
    {
      // The quality of the binary tree (the same tree the layouts store): its SAH cost.
      std::vector<Aabb> boxes(scene.tris.size());
      for (size_t i = 0; i < boxes.size(); ++i) boxes[i] = scene.tris[i].bounds();
      const BvhTree tree = build_bvh_tree(boxes, max_threads, 4);
      res.sah_cost = bvh_sah_cost(tree.nodes, 4);
      res.binary_nodes = tree.nodes.size();
      res.depth = tree.depth;
    }
    res.embree_build_seconds = 0.0;
#ifdef RIS_HAVE_EMBREE
    std::unique_ptr<Embree> embree;
    res.embree_build_seconds = kInfinity;
    for (int k = 0; k < repeat; ++k) {
      double c0 = process_cpu_seconds();
      embree = std::make_unique<Embree>(scene.tris, embree_robust, embree_config);
      res.embree_build_cpu = std::min(res.embree_build_cpu, process_cpu_seconds() - c0);
      res.embree_build_seconds = std::min(res.embree_build_seconds, embree->build_seconds);
    }
#endif
    std::vector<RaySet> sets;
    if (!build_only) {
      Pcg32 rng(hash_u64(res.triangles), 1);
      const std::vector<Hit> points = surface_points(scene, 512 * 512, rng);
      sets = {{"primary", "closest", primary_rays(scene, 512)},
              {"incoherent", "closest", incoherent_rays(points, rng)},
              {"shadow", "any", shadow_rays(scene, points, rng)}};
    }
    for (const RaySet& set : sets) {
      bool any = set.kind == "any";
      size_t n = set.rays.size();
      std::vector<float> ours(n), theirs(n, 0.0f);
      // The repetitions go round all thread counts and both libraries in turn, so that a drift
      // of the machine's speed (a shared VM's vCPUs) touches every figure alike; best of each.
      std::vector<Timing> t_ours(max_threads + 1), t_embree(max_threads + 1);
      for (int k = 0; k < repeat; ++k) {
        for (int threads = 1; threads <= max_threads; ++threads) {
          timed_parallel(n, threads, t_ours[threads],
                         [&](size_t a, size_t b) { trace_ours(bvh, set.rays, any, a, b, ours); });
#ifdef RIS_HAVE_EMBREE
          timed_parallel(n, threads, t_embree[threads],
                         [&](size_t a, size_t b) { embree->trace(set.rays, any, a, b, theirs); });
#endif
        }
      }
      for (int threads = 1; threads <= max_threads; ++threads) {
        QueryResult q{set.name, set.kind, threads, 0.0, 0.0, 0.0, 0.0, 0};
        const Timing &tq_ours = t_ours[threads], &tq_embree = t_embree[threads];
        q.mrays = n / tq_ours.wall * 1e-6;
        q.cpu_mrays = n / tq_ours.cpu * 1e-6;
        q.embree_mrays = have_embree ? n / tq_embree.wall * 1e-6 : 0.0;
        q.embree_cpu_mrays = have_embree ? n / tq_embree.cpu * 1e-6 : 0.0;
        // Sanity: the two libraries should agree on nearly every ray (ties at edges aside).
        for (size_t i = 0; have_embree && i < n; ++i) {
          float a = ours[i], b = theirs[i];
          bool same = (std::isinf(a) && std::isinf(b)) || std::abs(a - b) <= 1e-4f * std::max(1.0f, std::abs(b));
          q.disagree += !same;
        }
        res.queries.push_back(q);
      }
    }
    results.push_back(res);
  }

  // The table.
  for (const SceneResult& r : results) {
    std::printf(
        "\n%s: %zu triangles, %.1f bytes/triangle (leaves in groups of 4: %.3f lanes each)\n",
        r.name.c_str(), r.triangles, r.bytes_per_triangle, r.lanes_per_triangle);
    std::printf("  build %.3f s (Embree %.3f s, ratio %.2f); CPU %.3f s (Embree %.3f s, ratio %.2f)\n", r.build_seconds,
                r.embree_build_seconds, have_embree ? r.build_seconds / r.embree_build_seconds : 0.0, r.build_cpu,
                r.embree_build_cpu, have_embree ? r.build_cpu / r.embree_build_cpu : 0.0);
    std::printf("  binary tree: SAH cost %.3f, %zu nodes, depth %d; %zu nodes as laid out (%s)\n", r.sah_cost,
                r.binary_nodes, r.depth, r.nodes, bvh_layout_name(bvh_layout));
    std::printf("  %-11s %-8s %7s %10s %10s %7s | %10s %10s %7s | %8s\n", "rays", "kind", "threads", "Mrays/s", "Embree",
                "ratio", "per CPU-s", "Embree", "ratio", "disagree");
    for (const QueryResult& q : r.queries)
      std::printf("  %-11s %-8s %7d %10.2f %10.2f %7.2f | %10.2f %10.2f %7.2f | %8zu\n", q.rays.c_str(), q.kind.c_str(),
                  q.threads, q.mrays, q.embree_mrays, have_embree ? q.mrays / q.embree_mrays : 0.0, q.cpu_mrays,
                  q.embree_cpu_mrays, have_embree ? q.cpu_mrays / q.embree_cpu_mrays : 0.0, q.disagree);
    for (const QueryResult& q : r.queries)
      if (q.threads == 2)
        for (const QueryResult& p : r.queries)
          if (p.threads == 1 && p.rays == q.rays)
            // The wall-clock ratio needs two free cores; the per-CPU-second ratio says how much
            // each thread loses to the other (shared caches, memory), whatever else runs.
            std::printf(
                "  2-thread scaling, %s: %.2fx wall (Embree %.2fx); per CPU-second %.3f of 1 thread (%.2fx on "
                "two free cores)\n",
                q.rays.c_str(), q.mrays / p.mrays, have_embree ? q.embree_mrays / p.embree_mrays : 0.0,
                q.cpu_mrays / p.cpu_mrays, 2.0 * q.cpu_mrays / p.cpu_mrays);
  }

  if (!json_path.empty()) {
    std::ofstream out(json_path + ".tmp");
    out << "{\"embree\": " << (have_embree ? "true" : "false") << ", \"scenes\": [";
    for (size_t s = 0; s < results.size(); ++s) {
      const SceneResult& r = results[s];
      out << (s ? ", " : "") << "{\"name\": \"" << r.name << "\", \"triangles\": " << r.triangles
          << ", \"build_seconds\": " << r.build_seconds << ", \"embree_build_seconds\": " << r.embree_build_seconds
          << ", \"bytes_per_triangle\": " << r.bytes_per_triangle << ", \"queries\": [";
      for (size_t k = 0; k < r.queries.size(); ++k) {
        const QueryResult& q = r.queries[k];
        out << (k ? ", " : "") << "{\"rays\": \"" << q.rays << "\", \"kind\": \"" << q.kind << "\", \"threads\": " << q.threads
            << ", \"mrays\": " << q.mrays << ", \"embree_mrays\": " << q.embree_mrays << "}";
      }
      out << "]}";
    }
    out << "]}\n";
    out.close();
    if (!out || std::rename((json_path + ".tmp").c_str(), json_path.c_str()) != 0) {
      std::fprintf(stderr, "bench_bvh: cannot write %s\n", json_path.c_str());
      return 1;
    }
  }
  return 0;
}
