// The banded labelled EDT (distance_field.h describes the algorithm): per
// band of rows the seeding, then carries between bands, then per band the
// column pass and the row pass, with the kernels of detail/edt.h. Parallel
// over bands with TBB; every band's work is independent of the thread that
// runs it, so the parallel result equals the serial one bit for bit.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <memory>
#include <vector>

#include "distance/detail/edt.h"

namespace surf2d::distance::detail {

namespace {

// Offset (int32s: 208 bytes) between the starts of the band arrays (see init_scratch).
constexpr std::size_t kStagger = 52;

// body(begin, end) over [0, n): serially, or in parallel chunks of `grain`
// (each chunk its own task: the bands' work varies with the drawing, and
// with few, large chunks one thread would wait for the other).
template <class Body>
void for_range(bool parallel, int n, int grain, const Body& body) {
  if (parallel) {
    tbb::parallel_for(tbb::blocked_range<int>(0, n, grain),
                      [&](const tbb::blocked_range<int>& r) { body(r.begin(), r.end()); }, tbb::simple_partitioner());
  } else {
    body(0, n);
  }
}

// Rows per band: about 32k pixels per band so that the band's scratch stays in
// L2 (1 to 64 rows, at most the height).
int band_shift(int W) {
  int k = 0;
  while (k < 6 && (2 << k) * std::max(W, 1) <= 32768) ++k;
  return k;  // 2^k rows: the largest power of two <= clamp(32768 / W, 1, 64)
}
int band_rows(int W, int H) { return std::min(H, 1 << band_shift(W)); }

// An uninitialised array (no first-touch pass; pages are faulted in by the threads that write them).
std::unique_ptr<std::int32_t[]> raw_array(std::size_t n) { return std::unique_ptr<std::int32_t[]>(new std::int32_t[n]); }

// Per-thread scratch, reused band after band. The "sparse" buffers (seed
// distances / labels) are restored to their initial state after each band.
struct Scratch {
  // Seeding.
  std::vector<float> sd;          // band: best squared seed distance so far (init: just above r^2)
  std::vector<std::int32_t> sl;   // band: its segment (init -1)
  std::unique_ptr<std::int32_t[]> touched;  // band: per row the first-touched columns (rows of W + 16)
  std::vector<std::int32_t> touched_count;  // per band row
  // Column and row passes.
  std::unique_ptr<std::int32_t[]> dy;  // band: |row distance| to the column's nearest seed
  std::unique_ptr<std::int32_t[]> cl;  // band: label of that seed
  std::vector<std::int32_t> run_row, run_lab;    // per column: the nearest seed at or above the current row
  std::vector<std::int32_t> run_row2, run_lab2;  // per column: the nearest seed at or below it
  // Per seed of the band: the next seed below in its column (row, label).
  std::vector<std::int32_t> next_row, next_lab;
  EnvelopeScratch env;  // row_envelope's parabolas and marks
  // Windowed row pass (see row_window): padded column keys, per-pixel best keys, fallback labels.
  std::vector<std::int32_t> keys_pad, best, fallback;  // keys_pad, best: kRowGroup rows of key_stride / W + 16
};

// The scratch of one for_range chunk. Each thread keeps its scratch between
// calls (up to kCachedScratch band pixels) so that repeated transforms do not
// allocate and page-fault it in again; it is re-initialised unless the last
// chunk that used it finished cleanly with the same sizes and seed radius.
// A thread runs one chunk at a time (chunks never wait on other TBB work).
constexpr std::size_t kCachedScratch = std::size_t(1) << 20;

void init_scratch(Scratch& s, std::size_t bw, int W, float r2_init) {
  s.sd.assign(bw, r2_init);
  s.sl.assign(bw, -1);
  s.touched = raw_array(bw + 16 * (bw / std::size_t(W)));
  s.touched_count.assign(bw / std::size_t(W), 0);
  // The sweeps stream the seed raster, dy, cl and the run arrays at the same
  // index: start each at a different offset within a 4 KB page, or every
  // load would falsely wait on the store to the same page offset (4K aliasing).
  s.dy = raw_array(bw + kStagger);
  s.cl = raw_array(bw + 2 * kStagger + 32);  // (+32: row_window_avx512 may load up to 31 entries past a row)
  std::fill(s.cl.get() + 2 * kStagger + bw, s.cl.get() + 2 * kStagger + bw + 32, -1);
  s.run_row.resize(W + 3 * kStagger);
  s.run_lab.resize(W + 4 * kStagger);
  s.run_row2.resize(W + 5 * kStagger);
  s.run_lab2.resize(W + 6 * kStagger);
  s.env.stack.resize(W + 2);
  s.env.mark.assign(W + 2, 0);
  s.env.mark_base = 0;
  s.keys_pad.assign(kRowGroup * (std::size_t(W) + 2 * kWin + 32), kKeyFar);
  s.best.resize(kRowGroup * (std::size_t(W) + 16));
  s.fallback.resize(std::size_t(W) + 16);
}

class ScratchLease {
 public:
  ScratchLease(std::size_t bw, int W, float r2_init) {
    Cache& c = cache();
    if (bw <= kCachedScratch && !c.busy) {
      cached_ = true;
      c.busy = true;
      if (!c.clean || c.bw != bw || c.W != W || c.r2_init != r2_init) {
        c.clean = false;
        init_scratch(c.s, bw, W, r2_init);
        c.bw = bw;
        c.W = W;
        c.r2_init = r2_init;
      }
      c.clean = false;  // until the chunk completes
    } else {
      init_scratch(own_, bw, W, r2_init);
    }
  }
  ~ScratchLease() {
    if (!cached_) return;
    Cache& c = cache();
    c.busy = false;
    c.clean = std::uncaught_exceptions() == 0;
  }
  ScratchLease(const ScratchLease&) = delete;
  ScratchLease& operator=(const ScratchLease&) = delete;
  Scratch& get() { return cached_ ? cache().s : own_; }

 private:
  struct Cache {
    Scratch s;
    std::size_t bw = 0;
    int W = 0;
    float r2_init = 0;
    bool clean = false, busy = false;
  };
  static Cache& cache() {
    thread_local Cache c;
    return c;
  }
  bool cached_ = false;
  Scratch own_;
};

// After a band's seeding: its seeds row by row (columns, labels, row starts
// rs), and the seeding scratch restored for the next band.
__attribute__((noinline)) void collect_seeds(const std::int32_t* __restrict lists, std::size_t stride,
                                             const std::int32_t* __restrict cnt, int R, int W, float r2_init,
                                             float* __restrict sd, std::int32_t* __restrict sl,
                                             std::vector<std::int32_t>& cols, std::vector<std::int32_t>& labs,
                                             std::vector<std::int32_t>& rs) {
  std::int32_t n = 0;
  for (int t = 0; t < R; ++t) n += cnt[t];
  cols.resize(std::size_t(n));
  labs.resize(std::size_t(n));
  rs.resize(std::size_t(R) + 1);
  std::int32_t* __restrict c = cols.data();
  std::int32_t* __restrict l = labs.data();
  std::int32_t m = 0;
  for (int t = 0; t < R; ++t) {
    rs[t] = m;
    const std::int32_t* list = lists + std::size_t(t) * stride;
    for (std::int32_t e = 0; e < cnt[t]; ++e, ++m) {
      const std::int32_t i = list[e];
      const std::size_t k = std::size_t(t) * W + i;
      c[m] = i;
      l[m] = sl[k];
      sd[k] = r2_init;
      sl[k] = -1;
    }
  }
  rs[R] = m;
}

}  // namespace

void transform_on(const Grid& grid, const std::vector<Segment>& segments, const EdtOptions& options, OutWindow& out,
                  std::vector<float>& dist, std::vector<std::int32_t>& lab) {
  const int W = grid.width, H = grid.height;
  const bool par = options.parallel;
  // The output arrays (unless reused) are allocated and their pages faulted in
  // by other threads while this one seeds.
  const std::size_t N = std::size_t(out.width) * std::size_t(out.height);
  auto alloc_dist = [&] {
    if (dist.size() != N) dist = big_vector<float>(N, 0.f);
  };
  auto alloc_lab = [&] {
    if (lab.size() != N) lab = big_vector<std::int32_t>(N, 0);
  };
  tbb::task_group alloc_tasks;
  struct WaitGuard {  // never leave with allocation tasks running
    tbb::task_group& g;
    bool done = false;
    ~WaitGuard() {
      if (!done) try { g.wait(); } catch (...) {}
    }
  } alloc_guard{alloc_tasks};
  if (par) {
    alloc_tasks.run(alloc_dist);
    alloc_tasks.run(alloc_lab);
  }
  const int ow = out.width;

  // Segments in pixel coordinates (also as arrays, for the distance pass),
  // their seeding boxes and the bands they touch (parallel over segments).
  const std::size_t ns = segments.size();
  const int B = band_rows(W, H), bshift = band_shift(W);  // band of row j: j >> bshift (B < 2^bshift only when there is one band)
  const float r = float(options.seed_radius), r2 = r * r;
  const float r2_init = std::nextafter(r2, kInf);  // "no seed yet": any d2 <= r2 beats it
  const int nbands = (H + B - 1) / B;
  const double inv = 1.0 / grid.pixel;
  std::vector<std::int32_t> band_lo(ns), band_hi(ns);  // band_lo > band_hi: outside the grid
  SegmentSoA soa;
  for (auto* v : {&soa.ax, &soa.ay, &soa.dx, &soa.dy, &soa.il2}) v->resize(ns);
  for_range(par, int(ns), 4096, [&](int s0, int s1) {
    for (int s = s0; s < s1; ++s) {
      const double ax = (segments[s].a.x - grid.origin.x) * inv - 0.5, ay = (segments[s].a.y - grid.origin.y) * inv - 0.5;
      const double bx = (segments[s].b.x - grid.origin.x) * inv - 0.5, by = (segments[s].b.y - grid.origin.y) * inv - 0.5;
      const double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
      const PixelSegment q{float(ax), float(ay), float(dx), float(dy), l2 > 0 ? float(1.0 / l2) : 0.f};
      soa.ax[s] = q.ax;
      soa.ay[s] = q.ay;
      soa.dx[s] = q.dx;
      soa.dy[s] = q.dy;
      soa.il2[s] = q.inv_len2;
      const SeedBox sb = seed_box(q, r);
      const bool outside = sb.yhi < 0 || sb.ylo > H - 1 || sb.xhi < 0 || sb.xlo > W - 1;
      band_lo[s] = outside ? 1 : std::max(0, ifloor(sb.ylo) >> bshift);  // (floor division: no idiv per segment)
      band_hi[s] = outside ? 0 : std::min(nbands - 1, iceil(sb.yhi) >> bshift);
    }
  });
  // Segments bucketed by band, in index order (a counting sort).
  std::vector<std::int32_t> bucket_start(std::size_t(nbands) + 1, 0);
  for (std::size_t s = 0; s < ns; ++s)
    for (int b = band_lo[s]; b <= band_hi[s]; ++b) ++bucket_start[std::size_t(b) + 1];
  for (int b = 0; b < nbands; ++b) bucket_start[std::size_t(b) + 1] += bucket_start[b];
  // (static_cast, not std::size_t(...): that would declare a function taking an array.)
  std::vector<std::int32_t> bucket(static_cast<std::size_t>(bucket_start[nbands]));
  {
    std::vector<std::int32_t> fill(bucket_start.begin(), bucket_start.end() - 1);
    for (std::size_t s = 0; s < ns; ++s)
      for (int b = band_lo[s]; b <= band_hi[s]; ++b) bucket[std::size_t(fill[b]++)] = std::int32_t(s);
  }

  const std::size_t bw = std::size_t(B) * W;

  // 1. Seeding, parallel over bands: per band the list of seeds (local index
  // r * W + i, label), and per column its top-most and bottom-most seed.
  std::vector<std::vector<std::int32_t>> seed_col(nbands), seed_lab(nbands), seed_rows(nbands);
  // (Uninitialised: every entry is written before it is read, by the thread that uses it.)
  const std::size_t nbw = std::size_t(nbands) * W;
  const auto top_row = raw_array(nbw), top_lab = raw_array(nbw), bot_row = raw_array(nbw), bot_lab = raw_array(nbw);
  const EdtKernels kernels = edt_kernels();
  const SeedSegmentFn seed_segment = kernels.seed_segment;
  for_range(par, nbands, 1, [&](int bb0, int bb1) {
    ScratchLease lease(bw, W, r2_init);
    Scratch& sc = lease.get();
    float* sd = sc.sd.data();
    std::int32_t* sl = sc.sl.data();
    std::int32_t* tr_ = sc.touched.get();
    for (int b = bb0; b < bb1; ++b) {
      const int jb0 = b * B, jb1 = std::min(H, jb0 + B);
      // Per column the top-most and bottom-most seed (rows; seeding keeps them
      // up to date), then their labels, once the band's labels are final.
      std::int32_t *tr = top_row.get() + std::size_t(b) * W, *tl = top_lab.get() + std::size_t(b) * W;
      std::int32_t *br = bot_row.get() + std::size_t(b) * W, *bl = bot_lab.get() + std::size_t(b) * W;
      std::fill(tr, tr + W, std::numeric_limits<std::int32_t>::max());
      std::fill(br, br + W, -1);
      std::int32_t* cnt = sc.touched_count.data();
      std::fill(cnt, cnt + (jb1 - jb0), 0);
      const std::size_t stride = std::size_t(W) + 16;
      for (std::int32_t n = bucket_start[b]; n < bucket_start[std::size_t(b) + 1]; ++n) {
        const std::int32_t s = bucket[std::size_t(n)];
        const PixelSegment q = soa.segment(s);
        seed_segment(q, seed_box(q, r), s, jb0, jb1, W, r, sd, sl, tr_, stride, cnt, tr, br);
      }
      for (int i = 0; i < W; ++i) {
        const bool has = br[i] >= 0;
        tl[i] = has ? sl[std::size_t(tr[i] - jb0) * W + i] : -1;
        bl[i] = has ? sl[std::size_t(br[i] - jb0) * W + i] : -1;
        tr[i] = has ? tr[i] : -1;
      }
      // The seeds row by row with their labels; the scratch reset.
      collect_seeds(tr_, stride, cnt, jb1 - jb0, W, r2_init, sd, sl, seed_col[b], seed_lab[b], seed_rows[b]);
    }
  });

  // 2. Carries: per band and column, the nearest seed above the band (row, label)
  // and below it. O(nbands * W).
  const auto above_row = raw_array(nbw), above_lab = raw_array(nbw), below_row = raw_array(nbw),
             below_lab = raw_array(nbw);
  for_range(par, W, 256, [&](int x0, int x1) {
    const int m = x1 - x0;
    std::vector<std::int32_t> run_row(m, -kFar), run_lab(m, -1);
    for (int b = 0; b < nbands; ++b) {
      const std::size_t o = std::size_t(b) * W + x0;
      carry_step(bot_row.get() + o, bot_lab.get() + o, above_row.get() + o, above_lab.get() + o, run_row.data(),
                 run_lab.data(), m);
    }
    std::fill(run_row.begin(), run_row.end(), kFar);
    std::fill(run_lab.begin(), run_lab.end(), -1);
    for (int b = nbands - 1; b >= 0; --b) {
      const std::size_t o = std::size_t(b) * W + x0;
      carry_step(top_row.get() + o, top_lab.get() + o, below_row.get() + o, below_lab.get() + o, run_row.data(),
                 run_lab.data(), m);
    }
  });

  // 3. Per band (parallel): vertical nearest seed per column (down and up
  // sweeps across all columns at once, started from the carries), then per row
  // the lower envelope of parabolas along x with the exact distances.
  const float pix = float(grid.pixel);
  const RowDistancesFn row_dist = kernels.row_distances;
  const RowWindowFn row_window = kernels.row_window;
  const RowWindowGroupFn row_window_group = kernels.row_window_group;
  if (par) {
    alloc_guard.done = true;
    alloc_tasks.wait();
  } else {
    alloc_dist();
    alloc_lab();
  }
  out.dist = dist.data();
  out.lab = lab.data();
  const int ob0 = out.y0 / B, ob1 = (out.y0 + out.height - 1) / B + 1;  // bands touching the window
  for_range(par, ob1 - ob0, 1, [&](int bb0, int bb1) {
    ScratchLease lease(bw, W, r2_init);
    Scratch& sc = lease.get();
    std::int32_t* dyb = sc.dy.get() + kStagger;
    std::int32_t* clb = sc.cl.get() + 2 * kStagger;
    std::int32_t* rr = sc.run_row.data() + 3 * kStagger;
    std::int32_t* rl = sc.run_lab.data() + 4 * kStagger;
    for (int b = ob0 + bb0; b < ob0 + bb1; ++b) {
      const int jb0 = b * B, jb1 = std::min(H, jb0 + B);
      // Column pass. The band's seeds come by row; one backward pass over
      // them gives each seed the next seed below it in its column and each
      // column its first seed in the band (or the carry from below); then row
      // by row: the nearest seed at or above (the state rr, rl, started from
      // the carry from above) and at or below (rr2, rl2), updated only at the
      // row's seeds, give every column's |dy| and label. No per-pixel
      // intermediate: O(W) per row plus O(1) per seed.
      const int R = jb1 - jb0;
      const std::int32_t *rs = seed_rows[b].data(), *scol = seed_col[b].data(), *slb = seed_lab[b].data();
      const std::size_t ns_b = seed_col[b].size();
      if (sc.next_row.size() < ns_b) {
        sc.next_row.resize(ns_b);
        sc.next_lab.resize(ns_b);
      }
      std::int32_t *nr = sc.next_row.data(), *nl = sc.next_lab.data();
      std::int32_t *rr2 = sc.run_row2.data() + 5 * kStagger, *rl2 = sc.run_lab2.data() + 6 * kStagger;
      std::copy_n(below_row.get() + std::size_t(b) * W, W, rr2);
      std::copy_n(below_lab.get() + std::size_t(b) * W, W, rl2);
      for (int t = R - 1; t >= 0; --t)
        for (std::int32_t n = rs[t]; n < rs[t + 1]; ++n) {
          const std::int32_t q = scol[n];
          nr[n] = rr2[q];
          nl[n] = rl2[q];
          rr2[q] = jb0 + t;
          rl2[q] = slb[n];
        }
      std::copy_n(above_row.get() + std::size_t(b) * W, W, rr);
      std::copy_n(above_lab.get() + std::size_t(b) * W, W, rl);
      for (int t = 0; t < R; ++t) {
        const std::int32_t j = jb0 + t;
        for (std::int32_t n = rs[t]; n < rs[t + 1]; ++n) {
          rr[scol[n]] = j;
          rl[scol[n]] = slb[n];
        }
        column_row(rr, rl, rr2, rl2, W, j, dyb + std::size_t(t) * W, clb + std::size_t(t) * W);
        for (std::int32_t n = rs[t]; n < rs[t + 1]; ++n) {
          rr2[scol[n]] = nr[n];
          rl2[scol[n]] = nl[n];
        }
      }
      // Rows: the windowed pass, the envelope for the pixels it leaves
      // unresolved. After a row where most pixels were unresolved (a large
      // empty area) the following rows of the band go straight to the
      // envelope, except every 8th, which probes the window again. (The
      // choice depends only on the data and the band layout, and both passes
      // give the exact nearest seed with the same tie rule, so every run and
      // every vector path agree bit for bit. Without AVX2 every row takes the
      // envelope.)
      const std::size_t kstride = std::size_t(W) + 2 * kWin + 32, bstride = std::size_t(W) + 16;
      bool envelope_only = false;
      const int j0 = std::max(jb0, out.y0), j1 = std::min(jb1, out.y0 + out.height);
      // Row j's label and distance arrays, and its fallback: the envelope for
      // the pixels the window left unresolved (best keys in bk).
      auto lab_row = [&](int j) { return out.lab + std::size_t(j - out.y0) * ow; };
      auto finish_row = [&](int j, bool has_seed) {
        std::int32_t* lr = lab_row(j);
        float* dr = out.dist + std::size_t(j - out.y0) * ow;
        if (has_seed) {
          row_dist(soa, lr, out.x0, ow, float(j), pix, dr);
        } else {
          std::fill(lr, lr + ow, -1);
          std::fill(dr, dr + ow, kInf);
        }
      };
      auto patch_row = [&](int j, const std::int32_t* bk) {
        const std::size_t o = std::size_t(j - jb0) * W;
        std::int32_t* fb = sc.fallback.data();
        const bool has_seed = row_envelope(dyb + o, clb + o, W, out.x0, out.x0 + ow, sc.env, fb);
        std::int32_t* lr = lab_row(j);
        for (int i = 0; i < ow; ++i)
          if (bk[i] >= kUnresolved) lr[i] = fb[i];
        return has_seed;
      };
      for (int j = j0; j < j1;) {
        if (row_window_group && !envelope_only && j + kRowGroup <= j1) {
          const std::int32_t* ka[kRowGroup];
          const std::int32_t* kc[kRowGroup];
          std::int32_t* kb[kRowGroup];
          std::int32_t* kl[kRowGroup];
          int unresolved[kRowGroup];
          for (int r = 0; r < kRowGroup; ++r) {
            const std::size_t o = std::size_t(j + r - jb0) * W;
            std::int32_t* a = sc.keys_pad.data() + r * kstride + kWin + 16;
            row_keys(dyb + o, W, a);
            ka[r] = a;
            kc[r] = clb + o;
            kb[r] = sc.best.data() + r * bstride;
            kl[r] = lab_row(j + r);
          }
          row_window_group(ka, kc, out.x0, ow, kb, kl, unresolved);
          for (int r = 0; r < kRowGroup; ++r) finish_row(j + r, unresolved[r] > 0 ? patch_row(j + r, kb[r]) : true);
          envelope_only = 2 * unresolved[kRowGroup - 1] > ow;
          j += kRowGroup;
          continue;
        }
        const std::size_t o = std::size_t(j - jb0) * W;
        const std::int32_t *dyr = dyb + o, *clr = clb + o;
        bool has_seed = true;
        if (!row_window || (envelope_only && (j - jb0) % 8 != 0)) {
          has_seed = row_envelope(dyr, clr, W, out.x0, out.x0 + ow, sc.env, lab_row(j));
        } else {
          std::int32_t* a = sc.keys_pad.data() + kWin + 16;
          row_keys(dyr, W, a);
          const int unresolved = row_window(a, clr, out.x0, ow, sc.best.data(), lab_row(j));
          if (unresolved > 0) has_seed = patch_row(j, sc.best.data());
          envelope_only = 2 * unresolved > ow;
        }
        finish_row(j, has_seed);
        ++j;
      }
    }
  });
}

}  // namespace surf2d::distance::detail
