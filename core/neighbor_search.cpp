// Neighbour search for Simulation: a cell grid with a Verlet skin. Pairs closer than
// R_i + R_j + skin (+ the attraction range, when attraction is on) are listed once (row i holds j > i); wall features closer than R + skin
// are listed per particle. Contact history is carried over from the previous lists.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>

#include "core/omp_region.hpp"
#include "core/simulation.hpp"

namespace runout::core {

namespace {

struct Grid {
  double x0 = 0.0, y0 = 0.0, h = 1.0;
  std::int64_t nx = 1, ny = 1;
  // Compact numbering (a sparse box; rebuild()): each line numbers only its cells from its
  // lowest occupied one (lo[l], across the line) to its highest; first[l] is the number of
  // its first cell (lines + 1 entries). Null: every cell of the box is numbered.
  const std::int64_t* lo = nullptr;
  const std::uint32_t* first = nullptr;
  // Cells are numbered along the shorter side first (column-major when the grid is wider
  // than tall), so that particles sorted by cell have their neighbours in the next column
  // only ~ny cells away: better cache locality for long, thin slopes and slabs. A line is
  // a column then (a row otherwise); a cell's place across it is its row (column).
  [[nodiscard]] bool column_major() const { return nx > ny; }
  [[nodiscard]] bool compact() const { return first != nullptr; }
  [[nodiscard]] std::int64_t lines() const { return column_major() ? nx : ny; }
  [[nodiscard]] std::int64_t across() const { return column_major() ? ny : nx; }
  [[nodiscard]] std::int64_t cx(double x) const {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>((x - x0) / h), 0, nx - 1);
  }
  [[nodiscard]] std::int64_t cy(double y) const {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>((y - y0) / h), 0, ny - 1);
  }
  [[nodiscard]] std::int64_t index(std::int64_t cx_, std::int64_t cy_) const {  // every cell numbered
    return column_major() ? cx_ * ny + cy_ : cy_ * nx + cx_;
  }
  [[nodiscard]] std::int64_t line_of(double x, double y) const { return column_major() ? cx(x) : cy(y); }
  [[nodiscard]] std::int64_t place_of(double x, double y) const { return column_major() ? cy(y) : cx(x); }
  // Cells in line l: from number first[l] (compact) or l * across().
  [[nodiscard]] std::int64_t line_first(std::int64_t l) const { return compact() ? first[l] : l * across(); }
  [[nodiscard]] std::int64_t line_lo(std::int64_t l) const { return compact() ? lo[l] : 0; }
  [[nodiscard]] std::int64_t line_cells(std::int64_t l) const {
    return compact() ? std::int64_t{first[l + 1]} - first[l] : across();
  }
  // The number of the cell at place m of line l; -1 when it is outside the line's span.
  [[nodiscard]] std::int64_t number(std::int64_t l, std::int64_t m) const {
    const std::int64_t k = m - line_lo(l);
    return k >= 0 && k < line_cells(l) ? line_first(l) + k : -1;
  }
  [[nodiscard]] std::int64_t cell_count() const { return compact() ? first[lines()] : nx * ny; }
};

// A grid over [xmin, xmax] x [ymin, ymax] with cells of at least h and at most max_cells
// (0: cells of h).
Grid make_grid(double xmin, double xmax, double ymin, double ymax, double h, std::size_t max_cells) {
  Grid g;
  g.x0 = xmin;
  g.y0 = ymin;
  const double wx = std::max(xmax - xmin, 0.0), wy = std::max(ymax - ymin, 0.0);
  g.h = h;
  // Widen the cells when the box is sparse, so the grid never exhausts memory.
  while (max_cells > 0 && (wx / g.h + 1.0) * (wy / g.h + 1.0) > static_cast<double>(max_cells)) g.h *= 2.0;
  g.nx = static_cast<std::int64_t>(wx / g.h) + 1;
  g.ny = static_cast<std::int64_t>(wy / g.h) + 1;
  return g;
}

// Resizes v to n, reusing its capacity: only elements beyond its current size are
// initialised. When the capacity is short, it reallocates with 2 % headroom (the pair count
// drifts a little between builds), not with the doubling that resize() applies.
template <class T>
void resize_reusing(std::vector<T>& v, std::size_t n) {
  if (v.capacity() < n) {
    std::vector<T>().swap(v);
    v.reserve(n + n / 50);
  }
  v.resize(n);
}

}  // namespace

void Simulation::build_wall_grid(double pxmin, double pxmax, double pymin, double pymax) {
  // Kept while the walls stand still and the particle centres stay in the box it serves:
  // a particle finds its candidates in any grid that covers it, and the exact distance
  // test then picks the same features, so the lists do not depend on when it was made.
  if (wg_current_ && pxmin >= wg_serve_[0] && pxmax <= wg_serve_[1] && pymin >= wg_serve_[2] &&
      pymax <= wg_serve_[3])
    return;
  wg_current_ = false;
  wg_start_.assign(1, 0);
  wg_seg_.clear();
  wg_nx_ = wg_ny_ = 0;
  const std::size_t nv = w_.vertex_count();
  if (nv == 0 || p_.size() == 0) return;
  // The box served: the particles' with a margin of 16 skins. The box grows by at most
  // about half a skin per build (the rebuild criterion), so the grid lasts ~30 builds.
  const double margin = 16.0 * skin_;
  wg_serve_ = {pxmin - margin, pxmax + margin, pymin - margin, pymax + margin};
  wg_current_ = true;
  const double reach = r_max_ + skin_;  // a segment is a candidate within this distance
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin;
  double xmax = -xmin, ymax = -xmin;
  for (std::size_t k = 0; k < nv; ++k) {
    xmin = std::min(xmin, w_.vx[k]);
    xmax = std::max(xmax, w_.vx[k]);
    ymin = std::min(ymin, w_.vy[k]);
    ymax = std::max(ymax, w_.vy[k]);
  }
  // Only the region served needs candidates: clip the grid to it.
  xmin = std::max(xmin, wg_serve_[0] - reach);
  xmax = std::min(xmax, wg_serve_[1] + reach);
  ymin = std::max(ymin, wg_serve_[2] - reach);
  ymax = std::min(ymax, wg_serve_[3] + reach);
  if (xmin > xmax || ymin > ymax) return;  // no wall near the box served
  const Grid g = make_grid(xmin - reach, xmax + reach, ymin - reach, ymax + reach,
                           2.0 * reach, std::max<std::size_t>(p_.size(), 1 << 12));
  wg_x0_ = g.x0;
  wg_y0_ = g.y0;
  wg_h_ = g.h;
  wg_nx_ = static_cast<int>(g.nx);
  wg_ny_ = static_cast<int>(g.ny);
  // Register each segment, in pieces no longer than a cell, in every cell its reach touches.
  // Pieces beyond the grid are skipped, not clamped into its border cells: a long wall
  // (a runout floor, the benchmark's incline) would otherwise put hundreds of duplicate
  // entries there to sort.
  const double gx1 = g.x0 + static_cast<double>(g.nx) * g.h, gy1 = g.y0 + static_cast<double>(g.ny) * g.h;
  std::vector<std::pair<std::int64_t, std::int32_t>> entries;
  for (std::int32_t k = 0; k + 1 < static_cast<std::int32_t>(nv); ++k) {
    if (!w_.has_segment(k)) continue;
    const double ax = w_.vx[k], ay = w_.vy[k], bx = w_.vx[k + 1], by = w_.vy[k + 1];
    const double len = std::hypot(bx - ax, by - ay);
    const int pieces = std::max(1, static_cast<int>(std::ceil(len / g.h)));
    for (int s = 0; s < pieces; ++s) {
      const double t0 = static_cast<double>(s) / pieces, t1 = static_cast<double>(s + 1) / pieces;
      const double px0 = ax + t0 * (bx - ax), py0 = ay + t0 * (by - ay);
      const double px1 = ax + t1 * (bx - ax), py1 = ay + t1 * (by - ay);
      if (std::max(px0, px1) + reach < g.x0 || std::min(px0, px1) - reach > gx1 ||
          std::max(py0, py1) + reach < g.y0 || std::min(py0, py1) - reach > gy1)
        continue;
      const auto cx0 = g.cx(std::min(px0, px1) - reach), cx1 = g.cx(std::max(px0, px1) + reach);
      const auto cy0 = g.cy(std::min(py0, py1) - reach), cy1 = g.cy(std::max(py0, py1) + reach);
      for (auto cy = cy0; cy <= cy1; ++cy)
        for (auto cx = cx0; cx <= cx1; ++cx) entries.emplace_back(cy * g.nx + cx, k);
    }
  }
  std::sort(entries.begin(), entries.end());
  entries.erase(std::unique(entries.begin(), entries.end()), entries.end());
  const std::size_t ncell = static_cast<std::size_t>(g.nx * g.ny);
  wg_start_.assign(ncell + 1, 0);
  for (const auto& e : entries) ++wg_start_[e.first + 1];
  std::partial_sum(wg_start_.begin(), wg_start_.end(), wg_start_.begin());
  wg_seg_.resize(entries.size());
  for (std::size_t k = 0; k < entries.size(); ++k) wg_seg_[k] = entries[k].second;
}

void Simulation::rebuild() {
  const std::size_t n = p_.size();
  // The team's shares of the list being replaced, in disks (build_first()).
  build_split_.clear();
  if (chunk_blocks_ > 0 && team_first_.size() >= 2 && team_first_nc_ == chunk_count())
    for (const std::int64_t c : team_first_) build_split_.push_back(range_start(c));
  ++stats_.rebuilds;
  if (s_.time_steps) clock_.build_start_s.push_back(omp_get_wtime());

  // 1. Bin particles into cells of size >= 2 r_max + skin: every listed pair lies in
  //    neighbouring cells. 2. Optionally re-order the particles in cell order for cache
  //    locality; old_index maps a current index to the one the previous lists used. Both
  //    in one parallel region, each thread over its part of the disks, with the serial parts
  //    run by the last thread to arrive at a TeamBarrier (~0.3 us, against ~1.3 us for an
  //    OpenMP barrier and ~2.9 us for a region on the 2-vCPU VM; bench/RESULTS.md).
  const std::int64_t ni = static_cast<std::int64_t>(n);
  const bool reorder = s_.reorder_every > 0 &&
                       (stats_.rebuilds - 1) % static_cast<std::uint64_t>(s_.reorder_every) == 0;
  // Scratch arrays are members, kept from build to build: no allocation, no page faults.
  std::vector<std::uint32_t>& cell_of = cell_of_;
  std::vector<std::uint32_t>& cell_start = cell_start_;
  std::vector<std::uint32_t>& sorted = sorted_;  // particle indices in cell order
  std::vector<std::uint32_t>& old_index = old_index_;
  resize_reusing(cell_of, n);
  resize_reusing(sorted, n);
  resize_reusing(old_index, n);
  // Scratch of the re-ordering: the spare, and the previous owners (pairs_.i), idle until
  // step 3, which reuses them. The 16-bit one is not initialised: zeroed here on one
  // thread, the other threads' parts would then be fetched from its core to be written.
  std::unique_ptr<std::uint16_t[]> scratch16;
  if (reorder) {
    Particles::size_reorder_scratch(n, spare_f64_, pairs_.i);
    scratch16 = std::make_unique_for_overwrite<std::uint16_t[]>(n);
  }
  const int nreq = ni >= s_.parallel_min ? omp_get_max_threads() : 1;
  // Each thread's part of that scratch: where it last wrote, so that the lines are in its
  // core's cache, not another's. The spare is the history of the list before pairs_ and
  // pairs_.i its owners, written by the threads pair by pair in the list's order; the
  // disks' rows are in about the same order, so thread t's part starts at the first pair of
  // its first row, the two doubles one after the other, when every part fits before the
  // next; else at its first disk (the doubles n apart). Where the scratch lies changes no
  // value.
  std::vector<std::size_t> scratch_at(static_cast<std::size_t>(nreq), 0);  // per thread
  bool scratch_by_pair = reorder && pairs_.row_start.size() == n + 1 && nreq > 1;
  if (scratch_by_pair) {
    const std::size_t cap = std::min(spare_f64_.size(), pairs_.i.size());
    for (int u = 0; u < nreq; ++u) {
      const std::size_t k0 = build_first(u, nreq, n), k1 = build_first(u + 1, nreq, n);
      const std::size_t end = u + 1 < nreq ? std::min<std::size_t>(pairs_.row_start[k1], cap) : cap;
      scratch_at[static_cast<std::size_t>(u)] = pairs_.row_start[k0];
      scratch_by_pair = scratch_by_pair && pairs_.row_start[k0] + 2 * (k1 - k0) <= end;
    }
  }
  std::vector<double> boxes(8 * static_cast<std::size_t>(nreq));  // per thread: x0, x1, y0, y1, 64 B apart
  double xmin = 0.0, ymin = 0.0, xmax = 0.0, ymax = 0.0;
  Grid g;
  bool compact = false;  // a sparse box: each line's occupied span numbered (below)
  // Cells of at least the largest cut-off: every listed pair lies in neighbouring cells.
  const double cut_max = 2.0 * r_max_ + skin_ + range_;
  const std::size_t max_cells = std::max<std::size_t>(2 * n, 64);           // every cell numbered
  const std::size_t max_lines = std::max<std::size_t>(n, 64);               // compact
  const std::size_t max_compact_cells = std::max<std::size_t>(4 * n, 1024);  // compact
  in_team(nreq, [&](const int t, const int nt) {
    const std::size_t i0 = build_first(t, nt, n), i1 = build_first(t + 1, nt, n);
    {
      // Each thread reading what it drifted (min and max are exact in any order).
      const double* __restrict px = p_.x.data();
      const double* __restrict py = p_.y.data();
      double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
      for (std::size_t i = i0; i < i1; ++i) {
        x0 = std::min(x0, px[i]);
        x1 = std::max(x1, px[i]);
        y0 = std::min(y0, py[i]);
        y1 = std::max(y1, py[i]);
      }
      double* b = boxes.data() + 8 * static_cast<std::size_t>(t);
      b[0] = x0;
      b[1] = x1;
      b[2] = y0;
      b[3] = y1;
    }
    build_sync_.arrive_and_wait(nt, [&] {
      xmin = ymin = std::numeric_limits<double>::infinity();
      xmax = ymax = -xmin;
      for (int u = 0; u < nt; ++u) {
        const double* b = boxes.data() + 8 * static_cast<std::size_t>(u);
        xmin = std::min(xmin, b[0]);
        xmax = std::max(xmax, b[1]);
        ymin = std::min(ymin, b[2]);
        ymax = std::max(ymax, b[3]);
      }
      if (n == 0) xmin = xmax = ymin = ymax = 0.0;
      g = make_grid(xmin, xmax, ymin, ymax, cut_max, max_cells);
      // A box too sparse for cells of the cut-off (a long slope that drops, disks spread
      // along a runout): the cells keep the cut-off's side, as many lines as fit (at most
      // max(n, 64)), and only each line's occupied span is numbered (below). Widened cells
      // instead were 8 cut-offs wide on a Malin transect, and most candidates were beyond
      // reach. Dense boxes keep every cell (the benchmark's scenes: the same lists, the
      // same bits).
      compact = g.h > cut_max;
      if (compact) {
        g = make_grid(xmin, xmax, ymin, ymax, cut_max, 0);
        while (std::max(g.nx, g.ny) > static_cast<std::int64_t>(max_lines))
          g = make_grid(xmin, xmax, ymin, ymax, 2.0 * g.h, 0);
        grid_span_.resize(2 * static_cast<std::size_t>(nt) * static_cast<std::size_t>(g.lines()));
      } else {
        cell_start.assign(static_cast<std::size_t>(g.nx * g.ny) + 1, 0);
      }
    });
    if (compact) {
      // Part u's lowest and highest occupied cell of each line over disks [a, b), into
      // grid_span_ (lines lows, then lines highs, per part).
      auto find_spans = [&](std::size_t u, std::size_t a, std::size_t b) {
        const std::size_t nl = static_cast<std::size_t>(g.lines());
        std::int64_t* lo = grid_span_.data() + 2 * u * nl;
        std::int64_t* hi = lo + nl;
        std::fill(lo, lo + nl, std::numeric_limits<std::int64_t>::max());
        std::fill(hi, hi + nl, std::numeric_limits<std::int64_t>::min());
        for (std::size_t i = a; i < b; ++i) {
          const std::size_t l = static_cast<std::size_t>(g.line_of(p_.x[i], p_.y[i]));
          const std::int64_t m = g.place_of(p_.x[i], p_.y[i]);
          lo[l] = std::min(lo[l], m);
          hi[l] = std::max(hi[l], m);
        }
      };
      // Each thread's spans; merged on one thread.
      find_spans(static_cast<std::size_t>(t), i0, i1);
      build_sync_.arrive_and_wait(nt, [&] {
        // The spans, and their cells' numbers; too many cells: wider cells, the spans
        // found again over every disk (a box with a few far outliers in many lines).
        auto number_spans = [&](std::size_t parts) {
          const std::size_t L = static_cast<std::size_t>(g.lines());
          grid_lo_.assign(L, 0);
          grid_first_.assign(L + 1, 0);
          for (std::size_t l = 0; l < L; ++l) {
            std::int64_t a = std::numeric_limits<std::int64_t>::max(), b = std::numeric_limits<std::int64_t>::min();
            for (std::size_t u = 0; u < parts; ++u) {
              a = std::min(a, grid_span_[2 * u * L + l]);
              b = std::max(b, grid_span_[2 * u * L + L + l]);
            }
            const std::int64_t cells = b >= a ? b - a + 1 : 0;
            grid_lo_[l] = b >= a ? a : 0;
            grid_first_[l + 1] = static_cast<std::uint32_t>(
                std::min<std::int64_t>(grid_first_[l] + cells, std::numeric_limits<std::uint32_t>::max()));
          }
          return static_cast<std::size_t>(grid_first_[L]);
        };
        std::size_t cells = number_spans(static_cast<std::size_t>(nt));
        while (cells > max_compact_cells) {
          g = make_grid(xmin, xmax, ymin, ymax, 2.0 * g.h, 0);
          grid_span_.resize(2 * static_cast<std::size_t>(g.lines()));
          find_spans(0, 0, n);
          cells = number_spans(1);
        }
        g.lo = grid_lo_.data();
        g.first = grid_first_.data();
        cell_start.assign(cells + 1, 0);
      });
    }
    auto bin = [&] {
      if (!compact) {
        for (std::size_t i = i0; i < i1; ++i)
          cell_of[i] = static_cast<std::uint32_t>(g.index(g.cx(p_.x[i]), g.cy(p_.y[i])));
        return;
      }
      for (std::size_t i = i0; i < i1; ++i) {
        const double x = p_.x[i], y = p_.y[i];
        cell_of[i] = static_cast<std::uint32_t>(g.number(g.line_of(x, y), g.place_of(x, y)));
      }
    };
    bin();
    if (!reorder)
      for (std::size_t i = i0; i < i1; ++i) old_index[i] = static_cast<std::uint32_t>(i);
    build_sync_.arrive_and_wait(nt, [&] {
      // Counting sort: cell_start[c] advances to the end of cell c as it fills, then the
      // starts are shifted back in place. (On one thread: split between two, with counts
      // per thread, it took 0.37 ms per build against 0.10 ms, 20k disks.)
      const std::size_t ncell = cell_start.size() - 1;
      for (std::size_t i = 0; i < n; ++i) ++cell_start[cell_of[i] + 1];
      std::partial_sum(cell_start.begin(), cell_start.end(), cell_start.begin());
      for (std::size_t i = 0; i < n; ++i) sorted[cell_start[cell_of[i]]++] = static_cast<std::uint32_t>(i);
      for (std::size_t c = ncell; c > 0; --c) cell_start[c] = cell_start[c - 1];
      cell_start[0] = 0;
    });
    if (reorder) {
      // After a drift without sleeping (forces_zeroed_), the forces are zero.
      const bool by_pair = scratch_by_pair && nt == nreq;
      const std::size_t at = by_pair ? scratch_at[static_cast<std::size_t>(t)] : i0;
      double* t0 = spare_f64_.data() + at;
      double* t1 = by_pair ? t0 + (i1 - i0) : spare_f64_.data() + n + i0;
      std::uint32_t* t32 = pairs_.i.data() + at;
      p_.reorder_part(sorted, t0, t1, t32, scratch16.get() + i0, forces_zeroed_, i0, i1,
                      [&] { build_sync_.arrive_and_wait(nt, [] {}); });
      bin();  // the disks this thread has just copied back
    }
  });
  stats_.cell_size_m = g.h;
  stats_.grid_cells = static_cast<std::uint64_t>(g.cell_count());
  stats_.grid_compact = compact;
  if (reorder) {
    old_index.swap(sorted);
    std::vector<std::uint32_t>().swap(sorted);  // now the identity: not kept (peak memory)
  }

  // Sleep states follow the re-ordering.
  if (reorder && asleep_.size() == n) {
    std::vector<std::uint8_t> a(n);
    std::vector<std::uint32_t> c(n);
    for (std::size_t k = 0; k < n; ++k) {
      a[k] = asleep_[old_index[k]];
      c[k] = calm_[old_index[k]];
    }
    asleep_.swap(a);
    calm_.swap(c);
  }

  // Bonds follow the re-ordering.
  if (reorder && !bonds_.i.empty()) {
    std::vector<std::uint32_t> new_index(n);
    for (std::size_t k = 0; k < n; ++k) new_index[old_index[k]] = static_cast<std::uint32_t>(k);
    for (auto& v : bonds_.i) v = new_index[v];
    for (auto& v : bonds_.j) v = new_index[v];
    build_bond_index();
  }

  // Anchored disks follow it too, and are checked to be still fixed and at rest.
  if (!anchored_id_.empty()) map_anchored();
  const std::uint8_t* __restrict anc = anchored_.empty() ? nullptr : anchored_.data();

  // 3. The previous list (pairs_) carries the history over. The old and the new list
  //    coexist during a build, which sets the kernel's peak memory: so the new list's
  //    per-pair arrays are made one at a time, each from the spare 8-byte array of the
  //    previous build (spare_f64_) or an old array already read (no allocation, no page
  //    faults once sizes settle). The previous owners (i) are not needed (rows give them):
  //    their array takes the new partners.
  const bool had_lists = pairs_.row_start.size() == n + 1;
  PairList old;
  std::swap(old, pairs_);
  PairList next;
  next.j.swap(old.i);  // its size is kept: scanning in place (step 4) zeroes no more of it
  next.row_start.swap(spare_rows_);
  for (auto* v : {&old.out_fx, &old.out_fy, &old.out_mi, &old.out_mj}) v->clear();
  next.out_fx.swap(old.out_fx);  // sleeping on: the force buffers keep their capacity
  next.out_fy.swap(old.out_fy);
  next.out_mi.swap(old.out_mi);
  next.out_mj.swap(old.out_mj);
  // 4. New half list: each thread scans a contiguous range of rows once, into its part of
  //    the list (below), and the parts are moved together. Rows are sorted by j, so the
  //    list does not depend on the thread count.
  // A first build (no previous list to size the threads' parts from) runs on one thread,
  // so that no other thread grows a vector of its own (by doubling, then freed: a hole in
  // its heap that stays resident).
  const int nthreads = ni >= s_.parallel_min && had_lists ? omp_get_max_threads() : 1;
  // The attraction range (0 without attraction) extends the cut-off: a pair unlisted at a
  // build is then still beyond the range until the next build (half-skin criterion).
  const double skin = skin_;
  const double range = range_;
  // When the particles are stored in cell order, j > i means a cell with an index no smaller
  // than i's: only half of the 3x3 stencil needs scanning, and visiting the cells in index
  // order gives the partners in ascending order (no sort).
  const bool half_stencil = reorder;
  // In cell order, those cells are the own cell and the next along its line (one range of
  // indices: from i + 1 to the end of the next cell) and the three neighbours on the next
  // line (one range). Candidates are tested without branches: every one is written, and
  // the count advances only past those within the cut-off.
  const std::int64_t line = g.column_major() ? g.ny : g.nx;  // cells per line
  const std::int64_t lines = g.column_major() ? g.nx : g.ny;
  // Where a thread's partners go: in place, a part of the new list from the thread's
  // offset with room for cap of them; else (or once that is full) a vector, whose size is
  // the room (the count is the caller's).
  struct Sink {
    std::uint32_t* region = nullptr;
    std::size_t cap = 0;
    bool in_region = false;
    std::vector<std::uint32_t>* spill = nullptr;
    // Room for need partners, the first k of them written.
    std::uint32_t* room(std::size_t need, std::size_t k) {
      if (in_region) {
        if (need <= cap) return region;
        in_region = false;
        spill->assign(region, region + k);
      }
      std::vector<std::uint32_t>& out = *spill;
      if (out.size() < need) out.resize(need <= out.capacity() ? out.capacity() : std::max(need, 2 * out.size()));
      return out.data();
    }
  };
  // Appends row i's partners to out from index k; returns the new count.
  auto scan_row = [&](std::size_t i, Sink& out, std::size_t k) -> std::size_t {
    const double* __restrict px = p_.x.data();
    const double* __restrict py = p_.y.data();
    const double* __restrict pr = p_.radius.data();
    const std::uint32_t* __restrict cs = cell_start.data();
    const double xi = px[i], yi = py[i], ri = pr[i];
    const std::int64_t own = cell_of[i];
    if (half_stencil) {
      const std::uint32_t a0 = static_cast<std::uint32_t>(i) + 1;
      std::uint32_t a1 = 0, b0 = 0, b1 = 0;
      if (!compact) {
        const std::int64_t m = own % line, l = own / line;
        a1 = cs[own + (m + 1 < line ? 2 : 1)];
        if (l + 1 < lines) {
          b0 = cs[own + line - (m > 0 ? 1 : 0)];
          b1 = cs[own + line + (m + 1 < line ? 2 : 1)];
        }
      } else {  // the same cells, where the lines' spans have them
        const std::int64_t l = g.line_of(xi, yi), f = g.first[l];
        a1 = cs[own + (own + 1 < std::int64_t{g.first[l + 1]} ? 2 : 1)];
        if (l + 1 < lines) {
          const std::int64_t m = own - f + g.lo[l], lo2 = g.lo[l + 1], f2 = g.first[l + 1];
          const std::int64_t m0 = std::max(m - 1, lo2), m1 = std::min(m + 1, lo2 + (g.first[l + 2] - f2) - 1);
          if (m0 <= m1) {
            b0 = cs[f2 + m0 - lo2];
            b1 = cs[f2 + m1 - lo2 + 1];
          }
        }
      }
      std::uint32_t* __restrict o = out.room(k + (a1 - a0) + (b1 - b0), k);
      if (anc != nullptr && anc[i]) {  // an anchored disk lists no anchored partner (anchor())
        for (std::uint32_t j = a0; j < a1; ++j) {
          const double dx = px[j] - xi, dy = py[j] - yi, cut = ri + pr[j] + skin + range;
          o[k] = j;
          k += dx * dx + dy * dy < cut * cut && !anc[j] ? 1 : 0;
        }
        for (std::uint32_t j = b0; j < b1; ++j) {
          const double dx = px[j] - xi, dy = py[j] - yi, cut = ri + pr[j] + skin + range;
          o[k] = j;
          k += dx * dx + dy * dy < cut * cut && !anc[j] ? 1 : 0;
        }
        return k;
      }
      for (std::uint32_t j = a0; j < a1; ++j) {
        const double dx = px[j] - xi, dy = py[j] - yi, cut = ri + pr[j] + skin + range;
        o[k] = j;
        k += dx * dx + dy * dy < cut * cut ? 1 : 0;
      }
      for (std::uint32_t j = b0; j < b1; ++j) {
        const double dx = px[j] - xi, dy = py[j] - yi, cut = ri + pr[j] + skin + range;
        o[k] = j;
        k += dx * dx + dy * dy < cut * cut ? 1 : 0;
      }
      return k;
    }
    // Not in cell order: the 3x3 cells through `sorted`, then the row is sorted.
    const std::size_t first = k;
    const std::int64_t li = g.line_of(xi, yi), mi = g.place_of(xi, yi);
    const std::int64_t l0 = std::max<std::int64_t>(li - 1, 0), l1 = std::min(li + 1, lines - 1);
    const std::int64_t m0 = std::max<std::int64_t>(mi - 1, 0), m1 = std::min(mi + 1, line - 1);
    const std::uint32_t* __restrict idx = sorted.data();
    const bool ai = anc != nullptr && anc[i];
    std::uint32_t* row = out.room(k, k);
    for (std::int64_t l = l0; l <= l1; ++l)
      for (std::int64_t m = m0; m <= m1; ++m) {
        const std::int64_t cn = g.number(l, m);
        if (cn < 0) continue;  // outside the line's span: no disk there
        const std::size_t c = static_cast<std::size_t>(cn);
        std::uint32_t* __restrict o = out.room(k + (cs[c + 1] - cs[c]), k);
        row = o;
        for (std::uint32_t s = cs[c]; s < cs[c + 1]; ++s) {
          const std::uint32_t j = idx[s];
          const double dx = px[j] - xi, dy = py[j] - yi, cut = ri + pr[j] + skin + range;
          o[k] = j;
          k += j > i && dx * dx + dy * dy < cut * cut && !(ai && anc[j]) ? 1 : 0;
        }
      }
    std::sort(row + first, row + k);
    return k;
  };
  scan_.resize(static_cast<std::size_t>(nthreads));
  resize_reusing(next.row_start, n + 1);
  next.row_start[0] = 0;
  // With a previous list to size the parts from, every thread scans in place: into the new
  // list's partners from its offset (scan_off_), with room for as many as its rows had in
  // the previous list and the array's spare capacity shared out in proportion; then the
  // parts move down into place. A thread that runs out of room goes on in a vector of its
  // own (scan_), and the parts are then joined through a new array. Without one (a first
  // build, on one thread), thread 0 scans into the list, grown by doubling.
  // 5. In the same region, each thread carries the history of its rows' pairs over, one
  //    array at a time (into the spare, which the old one then becomes), and writes their
  //    owners. The pair (i, j) in current indices is (lo, hi) in the previous list's, in
  //    row lo, whose partners are in ascending order; the history is zero if it is not
  //    there. Each history array looks its pairs up itself, so no array of those indices
  //    is kept (4 bytes a pair).
  const bool in_place = had_lists;
  bool spilled = false;  // in place: some part outgrew its room
  std::size_t np = 0;
  scan_spilled_.assign(static_cast<std::size_t>(nthreads), 0);
  in_team(nthreads, [&](const int t, const int nt) {
    auto first_row = [&](int u) { return build_first(u, nt, n); };
    const std::size_t i0 = first_row(t), i1 = first_row(t + 1);  // this thread's rows
    if (in_place) {
      build_sync_.arrive_and_wait(nt, [&] {
        // The room of next.j (the previous owners' array) is shared out in proportion to
        // the previous counts; it is grown only when short of 1 % and 64 a thread to spare.
        const std::size_t had_all = old.size();
        const std::size_t least = had_all + had_all / 100 + 64 * static_cast<std::size_t>(nt);
        if (next.j.capacity() < least) {
          std::vector<std::uint32_t>().swap(next.j);
          next.j.reserve(had_all + had_all / 50 + 64 * static_cast<std::size_t>(nt));
        }
        const std::size_t room_all = next.j.capacity();
        next.j.resize(room_all);  // it kept its size: only a part beyond that is zeroed
        const std::size_t extra = room_all - had_all;
        scan_off_.assign(static_cast<std::size_t>(nt) + 1, 0);
        for (int u = 0; u < nt; ++u) {
          const std::size_t upto = old.row_start[first_row(u + 1)];  // the previous count of rows before
          scan_off_[u + 1] = u + 1 == nt ? room_all
                                         : upto + (had_all > 0 ? extra * upto / had_all : extra * (u + 1) / nt);
        }
      });
    }
    Sink out;
    if (in_place) {
      out.region = next.j.data() + scan_off_[t];
      out.cap = scan_off_[t + 1] - scan_off_[t];
      out.in_region = true;
      out.spill = &scan_[t];
    } else {  // one thread
      out.spill = &next.j;
      out.spill->clear();
    }
    // The count and the row starts go through locals: the vectors' own fields (next.j's
    // beside next.row_start's, scan_'s entries side by side) share cache lines across the
    // threads, and writing a size per row made the cores pass those lines back and forth
    // (the scan took as long on 2 threads as on 1).
    std::uint32_t* __restrict rs = next.row_start.data();
    std::size_t len = 0;
    for (std::size_t i = i0; i < i1; ++i) {
      const std::size_t before = len;
      len = scan_row(i, out, len);
      rs[i + 1] = static_cast<std::uint32_t>(len - before);
    }
    if (!out.in_region) out.spill->resize(len);
    if (in_place && !out.in_region) scan_spilled_[t] = 1;
    build_sync_.arrive_and_wait(nt, [&] {
      std::partial_sum(next.row_start.begin(), next.row_start.end(), next.row_start.begin());
      np = next.row_start[n];
      if (!in_place) {
        if (next.j.capacity() < np) next.j.reserve(np + np / 50);  // keeps the rows
        next.j.resize(np);
        // A first build grew the rows by doubling: give the excess back.
        if (next.j.capacity() > np + np / 20) next.j.shrink_to_fit();
      } else {
        for (int u = 0; u < nt; ++u) spilled = spilled || scan_spilled_[u] != 0;
        if (spilled) {
          ++stats_.list_parts_outgrown;
          std::vector<std::uint32_t> joined;
          joined.reserve(np + np / 50);
          for (int u = 0; u < nt; ++u) {
            const std::uint32_t* src = scan_spilled_[u] ? scan_[u].data() : next.j.data() + scan_off_[u];
            joined.insert(joined.end(), src, src + (next.row_start[first_row(u + 1)] - next.row_start[first_row(u)]));
          }
          next.j.swap(joined);
          for (auto& v : scan_) std::vector<std::uint32_t>().swap(v);  // not kept
        }
      }
      next.hist_t.swap(spare_f64_);
      resize_reusing(next.hist_t, np);
      parts_moved_.reset(nt);
    });
    if (in_place && !spilled) {
      // Each part moves down to its start, no later than its offset, in thread order: it
      // may cover the room of the parts before it, which have moved, but not the parts
      // after it (its end is the next part's start, no later than their offsets).
      if (t > 0) {
        parts_moved_.wait(t - 1);
        const std::size_t r0 = first_row(t), r1 = first_row(t + 1);
        std::memmove(next.j.data() + next.row_start[r0], next.j.data() + scan_off_[t],
                     (next.row_start[r1] - next.row_start[r0]) * sizeof(std::uint32_t));
      }
      parts_moved_.post(t);
    }
    // The history of rows [i0, i1): their partners are this thread's part, in place.
    auto carry = [&](std::vector<double>& dst, const std::vector<double>& src) {
      double* __restrict d = dst.data();
      const std::uint32_t* __restrict jn = next.j.data();
      const std::uint32_t* __restrict rows = next.row_start.data();
      const std::size_t a0 = i0, a1 = i1;
      if (!had_lists) {
        std::fill(d + rows[a0], d + rows[a1], 0.0);
        return;
      }
      const double* __restrict sv = src.data();
      const std::uint32_t* __restrict oi = old_index.data();
      const std::uint32_t* __restrict ors = old.row_start.data();
      const std::uint32_t* __restrict oj = old.j.data();
      for (std::size_t i = a0; i < a1; ++i) {
        const std::uint32_t oa = oi[i];
        for (std::uint32_t q = rows[i], q1 = rows[i + 1]; q < q1; ++q) {
          const std::uint32_t ob = oi[jn[q]];
          const std::uint32_t lo = std::min(oa, ob), hi = std::max(oa, ob);
          double v = 0.0;
          for (std::uint32_t u = ors[lo]; u < ors[lo + 1]; ++u) {
            if (oj[u] < hi) continue;
            if (oj[u] == hi) v = sv[u];
            break;
          }
          d[q] = v;
        }
      }
    };
    carry(next.hist_t, old.hist_t);
    if (rolling_) {
      build_sync_.arrive_and_wait(nt, [&] {
        spare_f64_.swap(old.hist_t);  // read
        next.hist_r.swap(spare_f64_);
        resize_reusing(next.hist_r, np);
      });
      carry(next.hist_r, old.hist_r);
    }
    build_sync_.arrive_and_wait(nt, [&] {
      spare_f64_.swap(rolling_ ? old.hist_r : old.hist_t);  // read
      spare_rows_.swap(old.row_start);
      next.i.swap(old.j);  // read: it takes the new owners
      resize_reusing(next.i, np);
      next.j.resize(np);  // in place: the parts' room is beyond np now (its capacity is kept)
    });
    std::uint32_t* __restrict owner = next.i.data();
    for (std::size_t i = i0; i < i1; ++i)
      for (std::uint32_t q = rs[i]; q < rs[i + 1]; ++q) owner[q] = static_cast<std::uint32_t>(i);
  });
  pairs_ = std::move(next);
  choose_pair_chunks();

  // 5. Wall candidates, with history carried over by feature; rows filled per thread in
  //    contiguous ranges and joined in order, as for the pairs.
  build_wall_grid(xmin, xmax, ymin, ymax);
  //    The new list goes into the one before last (wc_spare_), thread 0's rows straight
  //    into it and each other thread's into its own part (wall_parts_): all keep their
  //    capacity from build to build. Made afresh at each build, joined on one thread, they
  //    took ~1.4 ms of a build of 80k disks.
  WallList& wnext = wc_spare_;
  wnext.start.assign(n + 1, 0);
  wnext.clear_candidates();
  const bool had_walls = wc_.start.size() == n + 1;
  if (wg_nx_ > 0) {
    const Grid wg{wg_x0_, wg_y0_, wg_h_, wg_nx_, wg_ny_};
    wall_parts_.resize(static_cast<std::size_t>(nthreads));
    // The loop reads through locals, not through the members, which a push below may change
    // as far as the compiler knows, so it loaded them again at every disk. At 5k disks on 2
    // threads, vCPUs far apart, it then took 50-54k and 43-47k TSC cycles a build on the two
    // threads (54-59k on one), against 28-32k with locals (bench/RESULTS.md, 2026-12-23
    // night). Likely those loads met the lines of the new list's vector fields, which thread
    // 0 writes as it pushes; without counters, not verified.
    const double* __restrict px = p_.x.data();
    const double* __restrict py = p_.y.data();
    const double* __restrict pr = p_.radius.data();
    const std::uint32_t* __restrict gs = wg_start_.data();
    const std::int32_t* __restrict gseg = wg_seg_.data();
    const double* __restrict wvx = w_.vx.data();
    const double* __restrict wvy = w_.vy.data();
    const std::uint32_t* __restrict oldi = old_index.data();
    const std::uint32_t* __restrict ws = had_walls ? wc_.start.data() : nullptr;
    const std::int32_t* __restrict wf = wc_.feature.data();
    const double* __restrict wht = wc_.hist_t.data();
    const double* __restrict whr = wc_.hist_r.data();
    const std::uint8_t* __restrict wtc = wc_.touching.data();
    std::uint32_t* __restrict st = wnext.start.data();
    const bool rolling = rolling_;
    // An anchored disk feels no wall while the walls stand still (particle_range() skips
    // fixed disks then): it gets no candidates. set_wall_velocity() asks for a build when
    // they start to move.
    const std::uint8_t* __restrict no_walls = walls_move() ? nullptr : anc;
    in_team(nthreads, [&](const int t, const int nt) {
      const std::size_t i0 = build_first(t, nt, n), i1 = build_first(t + 1, nt, n);
      WallList& out = t == 0 ? wnext : wall_parts_[t];
      if (t > 0) out.clear_candidates();
      std::vector<std::int32_t> feats;
      for (std::size_t i = i0; i < i1; ++i) {
        if (no_walls != nullptr && no_walls[i]) {
          st[i + 1] = 0;
          continue;
        }
        const double xi = px[i], yi = py[i];
        const double reach = pr[i] + skin, reach2 = reach * reach;
        feats.clear();
        const double fx = (xi - wg.x0) / wg.h, fy = (yi - wg.y0) / wg.h;
        if (fx >= 0.0 && fy >= 0.0 && fx < static_cast<double>(wg.nx) && fy < static_cast<double>(wg.ny)) {
          const std::size_t c = static_cast<std::size_t>(wg.cy(yi) * wg.nx + wg.cx(xi));
          for (std::uint32_t s = gs[c]; s < gs[c + 1]; ++s) {
            const std::int32_t k = gseg[s];
            const double ax = wvx[k], ay = wvy[k];
            const double ex = wvx[k + 1] - ax, ey = wvy[k + 1] - ay;
            const double t01 = std::clamp(((xi - ax) * ex + (yi - ay) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
            const double dx = ax + t01 * ex - xi, dy = ay + t01 * ey - yi;
            if (dx * dx + dy * dy >= reach2) continue;
            // An end vertex only when it is itself within reach: the distance to it changes
            // by at most the disk's displacement plus the walls' shift before the next build
            // (< skin, rebuild_due()), so a vertex farther than r + skin cannot be touched.
            // On a long segment a disk then tests one feature where it tested three.
            if ((ax - xi) * (ax - xi) + (ay - yi) * (ay - yi) < reach2) feats.push_back(vertex_feature(k));
            feats.push_back(segment_feature(k));
            const double bx = wvx[k + 1] - xi, by = wvy[k + 1] - yi;
            if (bx * bx + by * by < reach2) feats.push_back(vertex_feature(k + 1));
          }
        }
        std::sort(feats.begin(), feats.end());
        feats.erase(std::unique(feats.begin(), feats.end()), feats.end());
        st[i + 1] = static_cast<std::uint32_t>(feats.size());
        const std::uint32_t o = oldi[i];
        for (const std::int32_t f : feats) {
          double ht = 0.0, hr = 0.0;
          std::uint8_t touching = 0;
          if (ws != nullptr)
            for (std::uint32_t q = ws[o]; q < ws[o + 1]; ++q)
              if (wf[q] == f) {
                ht = wht[q];
                if (rolling) hr = whr[q];
                touching = wtc[q];
                break;
              }
          out.feature.push_back(f);
          out.hist_t.push_back(ht);
          if (rolling) out.hist_r.push_back(hr);
          out.touching.push_back(touching);
        }
      }
      build_sync_.arrive_and_wait(nt, [&] {
        std::partial_sum(wnext.start.begin(), wnext.start.end(), wnext.start.begin());
        const std::size_t nw = wnext.start[n];
        wnext.feature.resize(nw);
        wnext.hist_t.resize(nw);
        if (rolling_) wnext.hist_r.resize(nw);
        wnext.touching.resize(nw);
      });
      // The other threads' rows into place, after thread 0's.
      if (t > 0) {
        const std::size_t o = wnext.start[i0];
        std::copy(out.feature.begin(), out.feature.end(), wnext.feature.begin() + o);
        std::copy(out.hist_t.begin(), out.hist_t.end(), wnext.hist_t.begin() + o);
        std::copy(out.hist_r.begin(), out.hist_r.end(), wnext.hist_r.begin() + o);
        std::copy(out.touching.begin(), out.touching.end(), wnext.touching.begin() + o);
      }
    });
  }
  std::swap(wc_, wc_spare_);  // the old list becomes the spare

  max_disp_ = 0.0;
  wall_shift_ = 0.0;
  needs_rebuild_ = false;
  skip_valid_ = false;  // new lists, zeroed force buffers: the next step computes everything
  const std::size_t nb = std::max((n + kBlock - 1) / kBlock, (np + kBlock - 1) / kBlock);
  for (auto* v : {&blk_dashpot_, &blk_friction_, &blk_rolling_})
    v->resize(std::max(v->size(), nb), 0.0);
  if (s_.time_steps) clock_.build_end_s.push_back(omp_get_wtime());
}

// Chunks of pairs (pair_pass()) run in parallel when no particle is in two chunks of the
// same parity: then chunk c shares particles with chunks c - 1 and c + 1 only. The
// particles of a chunk are in [i of its first pair, the largest j of its pairs] (rows are
// in i order, j > i). The chunk is the fewest blocks (1, 2, 4 .. kMaxChunkBlocks) for which
// that holds, for balance between the threads; it depends on the list alone, not on the
// thread count.
void Simulation::choose_pair_chunks() {
  const std::size_t np = pairs_.size();
  const std::size_t nblk = (np + kBlock - 1) / kBlock;
  std::vector<std::uint32_t> blk_jmax(nblk, 0);
  const std::int64_t nbi = static_cast<std::int64_t>(nblk);
  const std::uint32_t* jj = pairs_.j.data();
  // On the threads only from 8 x parallel_min pairs: the loop took ~3 µs a build at 5k
  // disks (11.6k pairs) on one thread, about what a region costs on the 2-vCPU VM.
  for_each_index(nbi, static_cast<std::int64_t>(np) >= 8 * s_.parallel_min, [&](std::int64_t b) {
    std::uint32_t m = 0;
    const std::size_t q1 = std::min(np, static_cast<std::size_t>(b + 1) * kBlock);
    for (std::size_t q = static_cast<std::size_t>(b) * kBlock; q < q1; ++q) m = std::max(m, jj[q]);
    blk_jmax[b] = m;
  });
  chunk_blocks_ = 0;  // none found: one thread
  for (std::int64_t cb = 1; cb <= kMaxChunkBlocks && chunk_blocks_ == 0; cb *= 2) {
    const std::size_t nchunk = (nblk + cb - 1) / cb;
    bool ok = true;
    for (std::size_t c = 0; ok && c + 2 < nchunk; ++c) {
      std::uint32_t m = 0;
      for (std::size_t b = c * cb; b < (c + 1) * cb; ++b) m = std::max(m, blk_jmax[b]);
      ok = m < pairs_.i[(c + 2) * cb * kBlock];
    }
    if (ok) chunk_blocks_ = cb;
  }
  stats_.pair_chunk_blocks = chunk_blocks_;
}

void Simulation::ensure_pair_outputs() {
  // Per-pair force buffers, kept between steps with sleeping on (pair_pass()).
  const std::size_t np = pairs_.size();
  if (pairs_.out_fx.size() == np) return;
  for (auto* v : {&pairs_.out_fx, &pairs_.out_fy, &pairs_.out_mi, &pairs_.out_mj}) v->assign(np, 0.0);
  skip_valid_ = false;  // zeroed buffers: compute every block
}

}  // namespace runout::core
