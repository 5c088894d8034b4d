// make_control_meshes (offset.h): the steps in order, the assembly of the
// strips into control meshes (slope curves, junction chains), and the final
// check-and-shrink loop. The steps live by layer in columns.cpp (shared),
// solution1.cpp and solution2.cpp (see detail/mesher.h).
#include "offset/offset.h"

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include <tbb/parallel_invoke.h>

#include "core/parallel.h"
#include "core/progress.h"
#include "offset/detail/mesher.h"

namespace surf2d::offset {
namespace detail {

std::vector<ControlMesh> Mesher::build(std::vector<std::vector<int>>* mesh_cols, std::vector<bool>* mesh_closed,
                                      std::vector<ControlMesh>* previous, const std::vector<char>* moved,
                                      std::vector<char>* rebuilt) {
  const int m = d_.profile == Profile::Shading ? 4 : 3;
  mesh_cols->clear();
  if (mesh_closed) mesh_closed->clear();
  auto column = [&](int id) {
    const Col& c = cols_[id];
    return Column{c.q, c.outer, c.a, c.h, c.src};
  };
  auto name_of = [&](const Strip& s) {
    std::string base = d_.curves[s.curve].name.empty() ? "curve" + std::to_string(s.curve) : d_.curves[s.curve].name;
    return base + (s.slope ? "_slope" : s.side == 0 ? "_left" : "_right");
  };
  // First which columns make each mesh (in order), then the meshes, which are
  // independent, in parallel.
  struct Job {
    std::vector<int> ids;  ///< the mesh's columns (a slope curve: both strips)
    size_t first = 0;      ///< a slope curve: ids[0, first) the first strip, the rest the second
    bool closed = false, closed2 = false, slope = false;
    std::string name;
    int curve = 0, side = 0;
  };
  std::vector<Job> jobs;
  std::vector<bool> done(strips_.size(), false);
  // slope curves: both strips in one mesh
  for (size_t k = 0; k < strips_.size(); ++k) {
    if (done[k] || !strips_[k].slope) continue;
    for (size_t k2 = k + 1; k2 < strips_.size(); ++k2) {
      if (!strips_[k2].slope || strips_[k2].curve != strips_[k].curve) continue;
      Job job;
      job.ids = strips_[k].cols;
      job.first = job.ids.size();
      job.ids.insert(job.ids.end(), strips_[k2].cols.begin(), strips_[k2].cols.end());
      job.closed = strips_[k].closed;
      job.closed2 = strips_[k2].closed;
      job.slope = true;
      job.name = name_of(strips_[k]);
      job.curve = strips_[k].curve;
      job.side = 2;
      jobs.push_back(std::move(job));
      done[k] = done[k2] = true;
    }
  }
  // chains of boundary strips linked at junctions
  for (size_t k = 0; k < strips_.size(); ++k) {
    if (done[k]) continue;
    // find the chain start (or detect a cycle)
    int start = static_cast<int>(k);
    bool cycle = false;
    for (int guard = 0; strips_[start].prev >= 0; ++guard) {
      start = strips_[start].prev;
      if (start == static_cast<int>(k) || guard > static_cast<int>(strips_.size())) { cycle = true; break; }
    }
    std::vector<int> ids;
    std::string name;
    int cur = start;
    do {
      done[cur] = true;
      for (int id : strips_[cur].cols) {
        // the junction column appears at the end of one strip and the start of the next
        if (!ids.empty() && cols_[ids.back()].q == cols_[id].q && cols_[ids.back()].dir == cols_[id].dir) continue;
        ids.push_back(id);
      }
      if (!name.empty()) name += "+";
      name += name_of(strips_[cur]);
      cur = strips_[cur].next;
    } while (cur >= 0 && cur != start && !done[cur]);
    bool closed = strips_[start].closed || cycle;
    if (cycle && ids.size() > 1 && cols_[ids.front()].q == cols_[ids.back()].q &&
        cols_[ids.front()].dir == cols_[ids.back()].dir)
      ids.pop_back();
    Job job;
    job.ids = std::move(ids);
    job.first = job.ids.size();
    job.closed = closed;
    job.name = std::move(name);
    job.curve = strips_[start].curve;
    job.side = strips_[start].side;
    jobs.push_back(std::move(job));
  }
  std::vector<ControlMesh> meshes(jobs.size());
  // (The jobs are the same at every call: the strips and the columns' Q and
  // N do not change after make_columns(). A mesh none of whose columns
  // moved since `previous` was built is that mesh again, bit for bit.)
  const bool reuse = previous && moved && previous->size() == jobs.size() && moved->size() == cols_.size();
  if (rebuilt) rebuilt->assign(jobs.size(), 1);
  for_each_index(o_.threads, jobs.size(), size_t{4}, [&](size_t k) {
    const Job& job = jobs[k];
    if (reuse && std::none_of(job.ids.begin(), job.ids.end(), [&](int id) { return (*moved)[id] != 0; })) {
      meshes[k] = std::move((*previous)[k]);
      if (rebuilt) (*rebuilt)[k] = 0;
      return;
    }
    std::vector<Column> a, b;
    for (size_t i = 0; i < job.ids.size(); ++i) (i < job.first ? a : b).push_back(column(job.ids[i]));
    ControlMesh cm = assemble(a, job.closed, true, m);
    if (job.slope) append_strip(cm, b, job.closed2, true);
    cm.name = job.name;
    cm.curve = job.curve;
    cm.side = job.side;
    meshes[k] = std::move(cm);
  });
  for (Job& job : jobs) {
    mesh_cols->push_back(std::move(job.ids));
    if (mesh_closed) mesh_closed->push_back(job.closed);
  }
  return meshes;
}

OffsetResult Mesher::run() {
  if (o_.solution != Solution::Rays && o_.solution != Solution::Particles)
    throw ArgumentError("make_control_meshes: options.solution must be Solution::Rays (1) or Solution::Particles (2), "
                        "got " + std::to_string(static_cast<int>(o_.solution)));
  if (!(o_.max_angle > 0))
    throw ArgumentError("make_control_meshes: options.max_angle must be > 0 degrees, got " +
                        std::to_string(o_.max_angle));
  if (!o_.validated) validate_drawing(d_);
  // Progress (core/progress.h), one stage per step: the `surf2d offset`
  // command shows them after a second of work.
  {
    ProgressStage stage("preparing " + std::to_string(d_.curves.size()) + " curve(s)", 1);
    setup();
    make_columns();
    stage.add(1);
  }
  {
    ProgressStage stage("tracing " + std::to_string(cols_.size()) + " columns", static_cast<long long>(cols_.size()));
    // Every column's trace reads only the distance structures and writes
    // only its column: Solution 2's run in parallel (the same bits for any
    // thread count); the warnings follow in column order. (Solution 1's
    // tagged rays walk CGAL's graph, which stays on one thread.)
    const int threads = o_.solution == Solution::Particles ? o_.threads : 1;
    std::vector<std::string> failed(cols_.size());
    for_each_index(threads, cols_.size(), std::size_t{8}, [&](std::size_t i) {
      trace(cols_[i], &failed[i]);
      stage.add(1);
    });
    for (std::string& w : failed)
      if (!w.empty()) warnings_.push_back(std::move(w));
  }
  // strips merged at a junction share one junction column (build() keeps the
  // first of the two identical ones; later steps must move both together)
  for (const Strip& s : strips_) {
    if (s.next < 0 || s.cols.empty() || strips_[s.next].cols.empty()) continue;
    int& first = strips_[s.next].cols.front();
    const Col &a = cols_[s.cols.back()], &b = cols_[first];
    if (a.q == b.q && a.dir == b.dir) first = s.cols.back();
  }
  {
    ProgressStage stage(o_.solution == Solution::Rays ? "settling crossing rays (Solution 1)"
                                                      : "merging particles (Solution 2)",
                        1);
    high_curvature();
    if (o_.solution == Solution::Rays) settle_rays();
    else merge_particles();
    stage.add(1);
  }
  std::vector<std::vector<int>> mesh_cols;
  std::vector<bool> mesh_closed;
  std::vector<ControlMesh> meshes = build(&mesh_cols, &mesh_closed);
  CheckOptions co;
  co.threads = o_.threads;
  const bool fix = o_.fix_folds || (o_.solution == Solution::Rays && o_.safety_net);
  // the check, then at most fix_iterations rounds of shrinking and checking
  const int check_rounds = fix ? 1 + o_.fix_iterations : 1;
  ProgressStage checking("checking " + std::to_string(meshes.size()) + " control mesh(es) for folds", check_rounds);
  // (the rounds after the first test again only the pairs with a face that moved)
  CheckCache cache;
  CheckReport report;
  std::vector<char> reassembled(meshes.size(), 0);
  if (!o_.on_assembled) {
    report = check_control_meshes(meshes, co, &cache);
  } else if (capped_threads(o_.threads) != 1 && tbb::this_task_arena::max_concurrency() > 1) {
    // (both only read the meshes)
    tbb::parallel_invoke([&] { report = check_control_meshes(meshes, co, &cache); }, [&] { o_.on_assembled(meshes); });
  } else {
    o_.on_assembled(meshes);
    report = check_control_meshes(meshes, co, &cache);
  }
  checking.add(1);
  int checked = 1;
  int shrunk = 0;
  for (int iter = 0; iter < o_.fix_iterations && !report.ok() && fix; ++iter) {
    std::set<int> bad;
    for (const Problem& p : report.problems) {
      for (auto [mi, fi] : {std::pair{p.mesh_a, p.face_a}, std::pair{p.mesh_b, p.face_b}}) {
        if (mi < 0 || fi < 0) continue;
        const auto& ids = mesh_cols[mi];
        const int c0 = meshes[mi].face_column[fi];
        const int nn = static_cast<int>(ids.size());
        bad.insert(ids[c0 % nn]);
        bad.insert(ids[(c0 + 1) % nn]);
      }
    }
    std::vector<char> moved(cols_.size(), 0);
    for (int id : bad) {
      Col& c = cols_[id];
      moved[id] = 1;
      const double len = norm(c.outer - c.q);
      if (len == 0) continue;
      ++shrunk;
      if (o_.solution == Solution::Rays) c.outer = c.q + 0.7 * (c.outer - c.q);
      else shrink_particle(c, len);
    }
    std::vector<char> rebuilt;
    meshes = build(&mesh_cols, &mesh_closed, &meshes, &moved, &rebuilt);
    for (size_t k = 0; k < rebuilt.size() && k < reassembled.size(); ++k) reassembled[k] |= rebuilt[k];
    report = check_control_meshes(meshes, co, &cache);
    checking.add(1);
    ++checked;
  }
  checking.add(check_rounds - checked);  // (no more rounds needed: the stage is done)
  if (shrunk > 0)
    warnings_.push_back("shrank the extents of " + std::to_string(shrunk) +
                        " column(s) where meshes folded or overlapped (the fix of §4.2.4)");
  if (!report.ok()) {
    std::vector<std::string> names;
    for (const ControlMesh& cm : meshes) names.push_back(cm.name);
    std::string text = report.describe(names);
    warnings_.push_back(std::to_string(report.problems.size()) + " fold/overlap problem(s) remain" +
                        (fix ? "" : " (the fold fix is off, OffsetOptions::fix_folds = false: turn it on to shrink the extents there)") +
                        ":\n" + text);
  }

  OffsetResult r;
  r.meshes = std::move(meshes);
  for (size_t k = 0; k < mesh_cols.size(); ++k) {
    MeshLayout layout;
    layout.closed = mesh_closed[k];
    for (int id : mesh_cols[k]) {
      const Col& c = cols_[id];
      layout.columns.push_back({c.curve, c.point, c.side, c.tagged, c.extra, c.q, c.outer, c.h, c.a});
    }
    r.layouts.push_back(std::move(layout));
  }
  r.check = report;
  r.domain = domain_;
  r.warnings = warnings_;
  r.safety_net_columns = shrunk;
  reassembled.resize(r.meshes.size(), 1);
  r.reassembled = std::move(reassembled);
  for (const Strip& s : strips_)
    for (int id : s.cols) r.debug.rays.push_back({cols_[id].q, cols_[id].outer, cols_[id].tagged});
  const double nl = scale_ * 0.02;
  for (size_t c = 0; c < d_.curves.size(); ++c)
    for (size_t i = 0; i < frames_[c].size(); ++i)
      r.debug.normals.push_back({d_.curves[c].curve.points[i], d_.curves[c].curve.points[i] + nl * frames_[c][i].normal});
  if (vd_ && !o_.raster && o_.debug_medial_axis) r.debug.medial_axis = vd_->medial_axis();
  return r;
}

}  // namespace detail

OffsetResult make_control_meshes(const Drawing& drawing, const OffsetOptions& options) {
  check_threads(options.threads, "make_control_meshes: OffsetOptions::threads");
  return with_threads(options.threads, [&] {
    detail::Mesher m(drawing, options);
    return m.run();
  });
}

}  // namespace surf2d::offset
