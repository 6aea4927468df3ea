#include "profiles/packing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

namespace runout::profiles {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

constexpr double kPi = std::numbers::pi;

// The polygon's edges with inward unit normals, binned to a uniform grid.
class Boundary {
 public:
  Boundary(const std::vector<double>& px, const std::vector<double>& py) : px_(px), py_(py) {
    const std::size_t n = px.size();
    double a2 = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t l = (k + 1) % n;
      a2 += px[k] * py[l] - px[l] * py[k];
    }
    area_ = 0.5 * std::abs(a2);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t l = (k + 1) % n;
      perimeter_ += std::hypot(px[l] - px[k], py[l] - py[k]);
    }
    const double sgn = a2 > 0.0 ? 1.0 : -1.0;  // counter-clockwise: interior on the left
    nx_.resize(n);
    ny_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t l = (k + 1) % n;
      const double dx = px[l] - px[k], dy = py[l] - py[k];
      const double len = std::hypot(dx, dy);
      if (!(len > 0.0))
        throw ProfileError("packing: polygon vertices " + std::to_string(k) + " and " +
                           std::to_string(l) + " coincide");
      nx_[k] = -sgn * dy / len;
      ny_[k] = sgn * dx / len;
    }
  }

  [[nodiscard]] double area() const { return area_; }
  [[nodiscard]] double perimeter() const { return perimeter_; }
  [[nodiscard]] std::size_t size() const { return px_.size(); }

  // Bins the edges to the cells of the grid whose points can lie within `reach` of them.
  void bin(double x0, double y0, double h, int nx, int ny, double reach) {
    x0_ = x0;
    y0_ = y0;
    h_ = h;
    gnx_ = nx;
    gny_ = ny;
    reach_ = reach;
    std::vector<std::vector<std::uint32_t>> lists(static_cast<std::size_t>(nx) * ny);
    const double pad = reach + h * std::numbers::sqrt2 / 2.0;
    for (std::size_t k = 0; k < size(); ++k) {
      const std::size_t l = (k + 1) % size();
      const int cx0 = cell(std::min(px_[k], px_[l]) - pad, x0, nx);
      const int cx1 = cell(std::max(px_[k], px_[l]) + pad, x0, nx);
      const int cy0 = cell(std::min(py_[k], py_[l]) - pad, y0, ny);
      const int cy1 = cell(std::max(py_[k], py_[l]) + pad, y0, ny);
      for (int cy = cy0; cy <= cy1; ++cy)
        for (int cx = cx0; cx <= cx1; ++cx) {
          const double qx = x0 + (cx + 0.5) * h, qy = y0 + (cy + 0.5) * h;
          double c_x, c_y;
          if (edge_distance(k, qx, qy, c_x, c_y) <= pad)
            lists[static_cast<std::size_t>(cy) * nx + cx].push_back(static_cast<std::uint32_t>(k));
        }
    }
    start_.assign(lists.size() + 1, 0);
    items_.clear();
    for (std::size_t c = 0; c < lists.size(); ++c) {
      items_.insert(items_.end(), lists[c].begin(), lists[c].end());
      start_[c + 1] = static_cast<std::uint32_t>(items_.size());
    }
  }

  [[nodiscard]] bool cell_has_edges(std::size_t c) const { return start_[c + 1] > start_[c]; }

  // Exact point-in-polygon (crossing number).
  [[nodiscard]] bool inside(double x, double y) const {
    bool in = false;
    const std::size_t n = size();
    for (std::size_t k = 0, l = n - 1; k < n; l = k++) {
      if ((py_[k] > y) != (py_[l] > y)) {
        const double xc = px_[l] + (y - py_[l]) * (px_[k] - px_[l]) / (py_[k] - py_[l]);
        if (x < xc) in = !in;
      }
    }
    return in;
  }

  // Signed distance to the boundary (> 0 inside) and the push direction that increases
  // it, from the edges binned to (x, y)'s cell. Returns false when no binned edge is
  // within `reach_`: the point is then taken to be inside, away from the boundary.
  bool signed_distance(double x, double y, double& dist, double& ux, double& uy) const {
    const std::size_t c = static_cast<std::size_t>(cell(y, y0_, gny_)) * gnx_ + cell(x, x0_, gnx_);
    double best = std::numeric_limits<double>::infinity();
    double bx = 0.0, by = 0.0;
    std::size_t bk = 0;
    for (std::uint32_t q = start_[c]; q < start_[c + 1]; ++q) {
      double cx, cy;
      const double d = edge_distance(items_[q], x, y, cx, cy);
      if (d < best) {
        best = d;
        bx = cx;
        by = cy;
        bk = items_[q];
      }
    }
    if (!(best <= reach_)) return false;
    // Normal at the closest feature: the edge's, or at a vertex the sum of both edges'
    // normals (the pseudo-normal, which gives the correct inside/outside sign).
    const std::size_t n = size(), l = (bk + 1) % n, prev = (bk + n - 1) % n;
    double nx = nx_[bk], ny = ny_[bk];
    if (bx == px_[bk] && by == py_[bk]) {
      nx += nx_[prev];
      ny += ny_[prev];
    } else if (bx == px_[l] && by == py_[l]) {
      nx += nx_[l];
      ny += ny_[l];
    }
    const double rx = x - bx, ry = y - by;
    const bool in = rx * nx + ry * ny >= 0.0;
    if (best > 1e-12 * h_) {
      ux = (in ? rx : -rx) / best;
      uy = (in ? ry : -ry) / best;
    } else {
      const double nn = std::hypot(nx, ny);
      ux = nx / nn;
      uy = ny / nn;
    }
    dist = in ? best : -best;
    return true;
  }

 private:
  int cell(double v, double v0, int n) const {
    const int c = static_cast<int>(std::floor((v - v0) / h_));
    return std::clamp(c, 0, n - 1);
  }
  double edge_distance(std::size_t k, double x, double y, double& cx, double& cy) const {
    const std::size_t l = (k + 1) % size();
    const double dx = px_[l] - px_[k], dy = py_[l] - py_[k];
    double t = ((x - px_[k]) * dx + (y - py_[k]) * dy) / (dx * dx + dy * dy);
    if (t <= 0.0) {
      cx = px_[k];
      cy = py_[k];
    } else if (t >= 1.0) {
      cx = px_[l];
      cy = py_[l];
    } else {
      cx = px_[k] + t * dx;
      cy = py_[k] + t * dy;
    }
    return std::hypot(x - cx, y - cy);
  }

  const std::vector<double>& px_;
  const std::vector<double>& py_;
  std::vector<double> nx_, ny_;
  double area_ = 0.0, perimeter_ = 0.0;
  double x0_ = 0.0, y0_ = 0.0, h_ = 1.0, reach_ = 0.0;
  int gnx_ = 1, gny_ = 1;
  std::vector<std::uint32_t> start_, items_;
};

// Uniform cell grid over the disks, rebuilt each sweep (counting sort).
struct Grid {
  double x0 = 0.0, y0 = 0.0, h = 1.0;
  int nx = 1, ny = 1;
  std::vector<std::uint32_t> start, items;
  // Scratch of build(), kept from build to build: allocated anew at every sweep, these
  // arrays (one entry per cell of the slope's bounding box, one per disk) cost a Malin run
  // ~8 % in memcpy and fresh pages (bench/RESULTS.md, 2026-12-25).
  std::vector<std::uint32_t> cellof, fill;

  [[nodiscard]] int cx(double x) const {
    return std::clamp(static_cast<int>(std::floor((x - x0) / h)), 0, nx - 1);
  }
  [[nodiscard]] int cy(double y) const {
    return std::clamp(static_cast<int>(std::floor((y - y0) / h)), 0, ny - 1);
  }
  void build(const std::vector<double>& x, const std::vector<double>& y,
             const std::vector<char>& alive) {
    const std::size_t nc = static_cast<std::size_t>(nx) * ny;
    start.assign(nc + 1, 0);
    cellof.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (!alive[i]) continue;
      cellof[i] = static_cast<std::uint32_t>(cy(y[i]) * nx + cx(x[i]));
      ++start[cellof[i] + 1];
    }
    for (std::size_t c = 0; c < nc; ++c) start[c + 1] += start[c];
    items.resize(start[nc]);
    fill.assign(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < x.size(); ++i)
      if (alive[i]) items[fill[cellof[i]]++] = static_cast<std::uint32_t>(i);
  }
};

class Packer {
 public:
  Packer(const std::vector<double>& px, const std::vector<double>& py, const PackingOptions& o)
      : opt_(o), boundary_(px, py) {
    double xmin = px[0], xmax = px[0], ymin = py[0], ymax = py[0];
    for (std::size_t k = 0; k < px.size(); ++k) {
      xmin = std::min(xmin, px[k]);
      xmax = std::max(xmax, px[k]);
      ymin = std::min(ymin, py[k]);
      ymax = std::max(ymax, py[k]);
    }
    // Cell side 2 r_max: every touching pair lies in neighbouring cells.
    grid_.h = 2.0 * o.r_max_m;
    grid_.x0 = xmin - 2.0 * grid_.h;
    grid_.y0 = ymin - 2.0 * grid_.h;
    grid_.nx = static_cast<int>(std::ceil((xmax - xmin) / grid_.h)) + 4;
    grid_.ny = static_cast<int>(std::ceil((ymax - ymin) / grid_.h)) + 4;
    if (static_cast<double>(grid_.nx) * grid_.ny > 2e8)
      throw ProfileError("packing: polygon bounding box is " + num(xmax - xmin) + " x " +
                         num(ymax - ymin) + " m, too large for disks of radius " + num(o.r_max_m) +
                         " m");
    boundary_.bin(grid_.x0, grid_.y0, grid_.h, grid_.nx, grid_.ny, o.r_max_m);
  }

  Packing run() {
    Packing out;
    out.polygon_area_m2 = boundary_.area();
    out.target_porosity = opt_.target_porosity;
    std::mt19937_64 rng(opt_.seed);
    draw_radii(rng);
    out.drawn = r_.size();
    seed_positions(rng);

    // Radius expansion: solid fraction from the initial value to the target.
    const double phi_target = 1.0 - opt_.target_porosity;
    const double s0 = std::sqrt(std::min(1.0, opt_.initial_solid_fraction / phi_target));
    gx_.assign(r_.size(), 0.0);
    gy_.assign(r_.size(), 0.0);
    vx_.assign(r_.size(), 0.0);
    vy_.assign(r_.size(), 0.0);
    for (int k = 1; k <= opt_.growth_steps; ++k) {
      scale_ = s0 + (1.0 - s0) * k / opt_.growth_steps;
      for (int s = 0; s < opt_.sweeps_per_step; ++s) sweep();
    }
    scale_ = 1.0;
    for (int s = 0; s < opt_.max_final_sweeps; ++s) {
      const double w = momentum_sweep();
      if (w <= 0.5 * opt_.max_overlap_ratio) break;
    }

    // Relieve the disks still above the overlap limit: make the larger disk of each such
    // pair smaller by the excess, never below r_min (while fewer than max_shrunk_fraction
    // of the disks were shrunk); otherwise remove the worst, a quarter of them per round.
    // Relax in between.
    for (int round = 0; round < opt_.max_removal_rounds; ++round) {
      if (measure_overlap() <= opt_.max_overlap_ratio) break;
      std::size_t violators = 0;
      for (std::size_t i = 0; i < r_.size(); ++i)
        violators += alive_[i] && worst_[i] > opt_.max_overlap_ratio ? 1 : 0;
      const auto budget =
          static_cast<std::size_t>(opt_.max_shrunk_fraction * static_cast<double>(r_.size()));
      const std::size_t shrunk = shrunk_ < budget ? shrink_worst(budget - shrunk_) : 0;
      shrunk_ += shrunk;
      if (shrunk == 0) removed_ += remove_worst(std::max<std::size_t>(1, violators / 4));
      for (int s = 0; s < opt_.sweeps_per_round; ++s)
        if (momentum_sweep() <= 0.5 * opt_.max_overlap_ratio) break;
    }
    // Whatever is still above the limit goes, without further relaxation.
    while (measure_overlap() > opt_.max_overlap_ratio) removed_ += remove_worst(r_.size());
    removed_ += remove_outside();

    double solid = 0.0;
    for (std::size_t i = 0; i < r_.size(); ++i) {
      if (!alive_[i]) continue;
      out.x.push_back(x_[i]);
      out.y.push_back(y_[i]);
      out.r.push_back(r_[i]);
      solid += kPi * r_[i] * r_[i];
    }
    out.porosity = 1.0 - solid / boundary_.area();
    for (std::size_t i = 0; i < r_.size(); ++i)
      if (alive_[i])
        out.max_shrink_ratio = std::max(out.max_shrink_ratio, 1.0 - r_[i] / r_drawn_[i]);
    out.max_overlap_ratio = measure_overlap();
    out.max_boundary_excess_m = boundary_excess();
    out.removed = removed_;
    out.shrunk = shrunk_;
    out.dropped = dropped_;
    out.sweeps = sweeps_;
    out.within_tolerance =
        std::abs(out.porosity - opt_.target_porosity) <= opt_.porosity_tolerance &&
        out.max_overlap_ratio <= opt_.max_overlap_ratio;
    if (!out.within_tolerance) {
      out.note =
          "porosity " + num(out.porosity) + " vs target " + num(opt_.target_porosity) + " +- " +
          num(opt_.porosity_tolerance) + " after leaving out " + std::to_string(dropped_) +
          " disks the seeding lattice had no room for, removing " + std::to_string(removed_) +
          " and shrinking " + std::to_string(shrunk_) + " of " + std::to_string(out.drawn) +
          " disks whose overlap stayed above " + num(opt_.max_overlap_ratio) +
          " of the smaller radius (largest overlap now " + num(out.max_overlap_ratio) + ")";
      const double thin = 2.0 * boundary_.area() / boundary_.perimeter();
      if (thin < 10.0 * opt_.r_max_m)
        out.note += "; the polygon is only about " + num(thin / (opt_.r_min_m + opt_.r_max_m)) +
                    " mean diameters thick (2 area / perimeter = " + num(thin) +
                    " m), and disks pack loosely against its boundary";
    }
    return out;
  }

 private:
  void draw_radii(std::mt19937_64& rng) {
    const double target_solid = (1.0 - opt_.target_porosity) * boundary_.area();
    double solid = 0.0;
    const double span = opt_.r_max_m - opt_.r_min_m;
    for (;;) {
      const double r = opt_.r_min_m + span * unit_interval(rng());
      const double a = kPi * r * r;
      if (solid + 0.5 * a > target_solid) break;  // the next disk would overshoot by more
      solid += a;                                 // than it would leave short
      r_.push_back(r);
    }
    if (r_.empty())
      throw ProfileError("packing: polygon area " + num(boundary_.area()) +
                         " m^2 is too small for one disk of radius >= " + num(opt_.r_min_m) + " m");
    x_.resize(r_.size());
    y_.resize(r_.size());
    alive_.assign(r_.size(), 1);
    r_drawn_ = r_;
  }

  // Seeds the centres on a jittered triangular lattice whose spacing gives one site per
  // disk: an even start density, so the relaxation has no clusters to spread out.
  void seed_positions(std::mt19937_64& rng) {
    std::size_t n = r_.size();
    double xmin = grid_.x0 + 2.0 * grid_.h, ymin = grid_.y0 + 2.0 * grid_.h;
    double xmax = grid_.x0 + (grid_.nx - 2) * grid_.h, ymax = grid_.y0 + (grid_.ny - 2) * grid_.h;
    double a = std::sqrt(2.0 * boundary_.area() / (std::sqrt(3.0) * static_cast<double>(n)));
    std::vector<double> sx, sy;
    // The lattice may tighten to 0.9 x its natural spacing to fit every disk (a polygon's
    // margins hold fewer sites than its area suggests); past that the polygon is too
    // thin for the target, and the surplus disks are not placed.
    const double a_min = 0.9 * a;
    for (int attempt = 0; attempt < 40; ++attempt) {
      sx.clear();
      sy.clear();
      const double dy = a * std::sqrt(3.0) / 2.0;
      for (int j = 0; ymin + (j + 0.5) * dy < ymax; ++j) {
        const double y = ymin + (j + 0.5) * dy;
        for (int i = 0; xmin + (i + 0.5 + 0.5 * (j % 2)) * a < xmax; ++i) {
          const double x = xmin + (i + 0.5 + 0.5 * (j % 2)) * a;
          const std::size_t c = static_cast<std::size_t>(grid_.cy(y)) * grid_.nx + grid_.cx(x);
          double d, ux, uy;
          const bool near =
              boundary_.cell_has_edges(c) && boundary_.signed_distance(x, y, d, ux, uy);
          if (near ? d > 0.25 * a : boundary_.inside(x, y)) {
            sx.push_back(x);
            sy.push_back(y);
          }
        }
      }
      if (sx.size() >= n || a <= a_min) break;
      a = std::max(a_min,
                   a * 0.995 * std::sqrt(static_cast<double>(sx.size()) / static_cast<double>(n)));
    }
    if (sx.empty())
      throw ProfileError("packing: no lattice site inside the polygon at spacing " + num(a) +
                         " m; the polygon is too thin for the disks");
    if (sx.size() < n) {  // no room at 0.9 x the natural spacing: drop the last-drawn disks
      dropped_ = n - sx.size();
      n = sx.size();
      r_.resize(n);
      x_.resize(n);
      y_.resize(n);
      alive_.resize(n);
    }
    // Keep n sites chosen at random (partial Fisher-Yates), in lattice order.
    std::vector<std::uint32_t> idx(sx.size());
    for (std::size_t k = 0; k < idx.size(); ++k) idx[k] = static_cast<std::uint32_t>(k);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t m =
          k + std::min(idx.size() - k - 1,
                       static_cast<std::size_t>(unit_interval(rng()) *
                                                static_cast<double>(idx.size() - k)));
      std::swap(idx[k], idx[m]);
    }
    std::sort(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(n));
    for (std::size_t i = 0; i < n; ++i) {
      x_[i] = sx[idx[i]] + 0.1 * a * (unit_interval(rng()) - 0.5);
      y_[i] = sy[idx[i]] + 0.1 * a * (unit_interval(rng()) - 0.5);
    }
  }

  // One Gauss-Seidel sweep: separate overlapping pairs (each moves in inverse proportion
  // to its area), then push disks inside the boundary. Returns the largest overlap /
  // smaller radius met before correction.
  double sweep() {
    ++sweeps_;
    grid_.build(x_, y_, alive_);
    double worst = 0.0;
    const double cap = 0.5 * opt_.r_min_m * scale_;  // largest correction per pair [m]
    static constexpr int kStencil[5][2] = {{0, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    for (int cy = 0; cy < grid_.ny; ++cy)
      for (int cx = 0; cx < grid_.nx; ++cx) {
        const std::size_t c = static_cast<std::size_t>(cy) * grid_.nx + cx;
        for (std::uint32_t a = grid_.start[c]; a < grid_.start[c + 1]; ++a) {
          const std::uint32_t i = grid_.items[a];
          for (const auto& st : kStencil) {
            const int ncx = cx + st[0], ncy = cy + st[1];
            if (ncx < 0 || ncx >= grid_.nx || ncy >= grid_.ny) continue;
            const std::size_t nc = static_cast<std::size_t>(ncy) * grid_.nx + ncx;
            const std::uint32_t b0 = nc == c ? a + 1 : grid_.start[nc];
            for (std::uint32_t b = b0; b < grid_.start[nc + 1]; ++b)
              worst = std::max(worst, separate(i, grid_.items[b], cap));
          }
        }
      }
    for (std::size_t i = 0; i < r_.size(); ++i)
      if (alive_[i]) contain(i);
    return worst;
  }

  // One accelerated sweep (gradient descent with momentum on the overlap energy
  // sum(overlap^2)/2, restarted when the motion turns uphill, as FIRE does): Jacobi
  // corrections of a quarter of each overlap, added to a decaying per-disk step.
  // Returns the largest overlap / smaller radius met.
  double momentum_sweep() {
    ++sweeps_;
    grid_.build(x_, y_, alive_);
    std::fill(gx_.begin(), gx_.end(), 0.0);
    std::fill(gy_.begin(), gy_.end(), 0.0);
    double worst = 0.0;
    for_each_pair([&](std::uint32_t i, std::uint32_t j) {
      const double dx = x_[j] - x_[i], dy = y_[j] - y_[i];
      const double ri = scale_ * r_[i], rj = scale_ * r_[j];
      const double d2 = dx * dx + dy * dy, rs = ri + rj;
      if (d2 >= rs * rs) return;
      const double d = std::sqrt(d2);
      const double ov = rs - d;
      const double ux = d > 1e-12 * rs ? dx / d : 1.0, uy = d > 1e-12 * rs ? dy / d : 0.0;
      const double wi = rj * rj / (ri * ri + rj * rj);
      constexpr double kStep = 0.25;  // Jacobi step: stable with up to ~6 contacts per disk
      gx_[i] -= kStep * ov * wi * ux;
      gy_[i] -= kStep * ov * wi * uy;
      gx_[j] += kStep * ov * (1.0 - wi) * ux;
      gy_[j] += kStep * ov * (1.0 - wi) * uy;
      worst = std::max(worst, ov / std::min(ri, rj));
    });
    double power = 0.0;
    for (std::size_t i = 0; i < r_.size(); ++i) power += vx_[i] * gx_[i] + vy_[i] * gy_[i];
    const double beta = power < 0.0 ? 0.0 : 0.9;  // momentum; reset on an uphill step
    const double cap = 0.25 * opt_.r_min_m;       // largest step per sweep [m]
    for (std::size_t i = 0; i < r_.size(); ++i) {
      if (!alive_[i]) continue;
      vx_[i] = beta * vx_[i] + gx_[i];
      vy_[i] = beta * vy_[i] + gy_[i];
      const double v = std::hypot(vx_[i], vy_[i]);
      if (v > cap) {
        vx_[i] *= cap / v;
        vy_[i] *= cap / v;
      }
      x_[i] += vx_[i];
      y_[i] += vy_[i];
      const double ox = x_[i], oy = y_[i];
      contain(i);
      if (ox != x_[i] || oy != y_[i]) vx_[i] = vy_[i] = 0.0;  // stopped by the boundary
    }
    return worst;
  }

  double separate(std::uint32_t i, std::uint32_t j, double cap) {
    const double ri = scale_ * r_[i], rj = scale_ * r_[j];
    const double dx = x_[j] - x_[i], dy = y_[j] - y_[i];
    const double d2 = dx * dx + dy * dy, rs = ri + rj;
    if (d2 >= rs * rs) return 0.0;
    const double d = std::sqrt(d2);
    const double ov = rs - d;
    double ux, uy;
    if (d > 1e-12 * rs) {
      ux = dx / d;
      uy = dy / d;
    } else {  // coincident centres: separate along x, deterministically
      ux = 1.0;
      uy = 0.0;
    }
    const double move = std::min(ov, cap);
    const double wi = rj * rj / (ri * ri + rj * rj);  // share of disk i: inverse area weight
    x_[i] -= move * wi * ux;
    y_[i] -= move * wi * uy;
    x_[j] += move * (1.0 - wi) * ux;
    y_[j] += move * (1.0 - wi) * uy;
    return ov / std::min(ri, rj);
  }

  void contain(std::size_t i) {
    const double r = scale_ * r_[i];
    for (int it = 0; it < 3; ++it) {
      double d, ux, uy;
      if (!boundary_.signed_distance(x_[i], y_[i], d, ux, uy) || d >= r) return;
      x_[i] += (r - d) * ux;
      y_[i] += (r - d) * uy;
    }
  }

  // Largest overlap / smaller radius over all pairs at full size; fills worst_ per disk.
  double measure_overlap() {
    grid_.build(x_, y_, alive_);
    worst_.assign(r_.size(), 0.0);
    double worst = 0.0;
    for_each_pair([&](std::uint32_t i, std::uint32_t j) {
      const double dx = x_[j] - x_[i], dy = y_[j] - y_[i];
      const double ov = r_[i] + r_[j] - std::sqrt(dx * dx + dy * dy);
      if (ov <= 0.0) return;
      const double q = ov / std::min(r_[i], r_[j]);
      worst = std::max(worst, q);
      worst_[i] = std::max(worst_[i], q);
      worst_[j] = std::max(worst_[j], q);
    });
    return worst;
  }

  template <class F>
  void for_each_pair(F&& f) const {
    static constexpr int kStencil[5][2] = {{0, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    for (int cy = 0; cy < grid_.ny; ++cy)
      for (int cx = 0; cx < grid_.nx; ++cx) {
        const std::size_t c = static_cast<std::size_t>(cy) * grid_.nx + cx;
        for (std::uint32_t a = grid_.start[c]; a < grid_.start[c + 1]; ++a)
          for (const auto& st : kStencil) {
            const int ncx = cx + st[0], ncy = cy + st[1];
            if (ncx < 0 || ncx >= grid_.nx || ncy >= grid_.ny) continue;
            const std::size_t nc = static_cast<std::size_t>(ncy) * grid_.nx + ncx;
            const std::uint32_t b0 = nc == c ? a + 1 : grid_.start[nc];
            for (std::uint32_t b = b0; b < grid_.start[nc + 1]; ++b)
              f(grid_.items[a], grid_.items[b]);
          }
      }
  }

  // Shrinks the larger disk of each pair above the overlap limit so that the pair ends
  // at 80 % of the limit, not below r_min, shrinking at most `budget` distinct disks (a
  // disk shrunk before counts again). Returns the number of disks shrunk.
  std::size_t shrink_worst(std::size_t budget) {
    mark_.assign(r_.size(), 0);
    std::size_t n = 0;
    for_each_pair([&](std::uint32_t i, std::uint32_t j) {
      const double dx = x_[j] - x_[i], dy = y_[j] - y_[i];
      const double ov = r_[i] + r_[j] - std::sqrt(dx * dx + dy * dy);
      const double rmin = std::min(r_[i], r_[j]);
      if (ov <= opt_.max_overlap_ratio * rmin) return;
      const std::uint32_t big = r_[i] >= r_[j] ? i : j;
      const double cut = std::min(ov - 0.8 * opt_.max_overlap_ratio * rmin, r_[big] - opt_.r_min_m);
      if (cut <= 0.0 || (!mark_[big] && n >= budget)) return;
      r_[big] -= cut;
      if (!mark_[big]) ++n;
      mark_[big] = 1;
    });
    return n;
  }

  // Removes, worst first, one disk of each pair still above the overlap limit.
  std::size_t remove_worst(std::size_t at_most) {
    std::vector<std::uint32_t> order;
    for (std::size_t i = 0; i < r_.size(); ++i)
      if (alive_[i] && worst_[i] > opt_.max_overlap_ratio)
        order.push_back(static_cast<std::uint32_t>(i));
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return worst_[a] != worst_[b] ? worst_[a] > worst_[b] : a < b;
    });
    // A disk is removed unless a disk it overlaps was already removed in this round.
    std::vector<char> keep_fixed(r_.size(), 0);
    std::size_t n = 0;
    grid_.build(x_, y_, alive_);
    for (std::uint32_t i : order) {
      if (n >= at_most) break;
      if (keep_fixed[i]) continue;
      alive_[i] = 0;
      ++n;
      // Its overlapping neighbours are relieved: keep them this round.
      const int cx = grid_.cx(x_[i]), cy = grid_.cy(y_[i]);
      for (int ny = std::max(0, cy - 1); ny <= std::min(grid_.ny - 1, cy + 1); ++ny)
        for (int nx = std::max(0, cx - 1); nx <= std::min(grid_.nx - 1, cx + 1); ++nx) {
          const std::size_t c = static_cast<std::size_t>(ny) * grid_.nx + nx;
          for (std::uint32_t b = grid_.start[c]; b < grid_.start[c + 1]; ++b) {
            const std::uint32_t j = grid_.items[b];
            const double dx = x_[j] - x_[i], dy = y_[j] - y_[i];
            if (j != i && dx * dx + dy * dy < (r_[i] + r_[j]) * (r_[i] + r_[j])) keep_fixed[j] = 1;
          }
        }
    }
    return n;
  }

  // Removes disks whose centre left the polygon or that cross its boundary.
  std::size_t remove_outside() {
    std::size_t n = 0;
    for (std::size_t i = 0; i < r_.size(); ++i) {
      if (!alive_[i]) continue;
      double d, ux, uy;
      const bool near = boundary_.signed_distance(x_[i], y_[i], d, ux, uy);
      if (!boundary_.inside(x_[i], y_[i]) || (near && d < r_[i] * (1.0 - 1e-9))) {
        alive_[i] = 0;
        ++n;
      }
    }
    return n;
  }

  double boundary_excess() const {
    double worst = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < r_.size(); ++i) {
      if (!alive_[i]) continue;
      double d, ux, uy;
      if (boundary_.signed_distance(x_[i], y_[i], d, ux, uy)) worst = std::max(worst, r_[i] - d);
    }
    return std::isfinite(worst) ? worst : 0.0;
  }

  PackingOptions opt_;
  Boundary boundary_;
  Grid grid_;
  std::vector<double> x_, y_, r_, worst_;
  std::vector<double> r_drawn_;            // radii as drawn [m]
  std::vector<double> gx_, gy_, vx_, vy_;  // relaxation step and momentum [m]
  std::vector<char> alive_;
  std::vector<char> mark_;  // scratch flags per disk
  double scale_ = 1.0;
  std::size_t removed_ = 0, shrunk_ = 0, dropped_ = 0;
  int sweeps_ = 0;
};

}  // namespace

Packing pack_polygon(const std::vector<double>& px, const std::vector<double>& py,
                     const PackingOptions& opt) {
  if (px.size() != py.size() || px.size() < 3)
    throw ProfileError("packing: polygon needs at least 3 vertices and as many y as x");
  for (std::size_t k = 0; k < px.size(); ++k)
    if (!std::isfinite(px[k]) || !std::isfinite(py[k]))
      throw ProfileError("packing: polygon vertex " + std::to_string(k) + " is not finite");
  if (!(opt.r_min_m > 0.0 && opt.r_max_m >= opt.r_min_m && std::isfinite(opt.r_max_m)))
    throw ProfileError("packing: radii [" + num(opt.r_min_m) + ", " + num(opt.r_max_m) +
                       "] m are invalid; need 0 < r_min <= r_max");
  if (!(opt.target_porosity > 0.0 && opt.target_porosity < 1.0))
    throw ProfileError("packing: target porosity " + num(opt.target_porosity) +
                       " is invalid; need 0 < n < 1");
  if (!(opt.max_overlap_ratio >= 0.0 && opt.max_overlap_ratio < 1.0))
    throw ProfileError("packing: max_overlap_ratio " + num(opt.max_overlap_ratio) +
                       " is invalid; need 0 <= ratio < 1");
  if (opt.growth_steps < 1 || opt.sweeps_per_step < 1 || opt.max_final_sweeps < 0)
    throw ProfileError("packing: growth_steps and sweeps_per_step must be >= 1");
  Packer packer(px, py, opt);
  return packer.run();
}

}  // namespace runout::profiles
