// The multi-source geodesic propagation behind geodesic_field.hpp: M labels per cell, each the straight
// distance to a visible root (a source, an obstacle corner or a cell centre) plus that root's distance.
#include "group/coverage/geodesic_field.hpp"

#include "group/coverage/detail/huge_page_allocator.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <memory>
#include <functional>
#include <queue>
#include <stdexcept>
#include <string>

namespace ef::coverage {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::int32_t kSelf = -1;  // first_hop: the labelled node itself
constexpr std::uint32_t kNotQueued = 0xffffffffu;
// Slots beyond M kept while propagating. A source can be among a cell's M nearest while it is not
// among any neighbour's (the shortest path passes the neighbours off their centres), so a top-M-only
// propagation would never bring it there; one spare slot per node carries it one cell further.
constexpr int kSpareSlots = 1;
constexpr int kClear = -1, kWall = -2, kNotDownstream = -3;  // sight results besides a blocking cell
constexpr std::int32_t kUnknown = -10, kSees = -11, kHidden = -12;  // the prefill's sight of a source (or a hiding cell)

// A point in cell units: u = (x - lo_x) / hx, so cell (i, j) is [i, i+1] x [j, j+1]. Visibility is
// decided here, where every blocked cell is a unit square (an affine map keeps segments and squares).
struct Uv {
  double u = 0, v = 0;
};

struct Slot {
  double d = kInf;       // label distance
  double d_root = 0.0;   // the root's own distance from the source
  std::int32_t source = -1;
  std::int32_t root = -1;       // point id: source, vertex or cell centre
  std::int32_t first_hop = kSelf;
  bool dirty = false;           // changed since its node last propagated it
};

// (distance, source) order; an empty slot (d = inf) sorts last.
bool before(double d, std::int32_t source, const Slot& s) { return d < s.d || (d == s.d && source < s.source); }

class Propagation {
 public:
  // What depends on the grid alone: the blocked mask (copied: the grid may go), the convex corners,
  // the clearance map and the queue's ring. A workspace keeps it between calls on the same grid.
  explicit Propagation(const Grid& grid)
      : nx_(grid.cells()[0]), ny_(grid.cells()[1]), hx_(grid.cell_size(0)), hy_(grid.cell_size(1)),
        lo_x_(grid.lo()[0]), lo_y_(grid.lo()[1]), mask_(grid.blocked_mask().begin(), grid.blocked_mask().end()) {
    blocked_ = mask_.data();
    corner_of_vertex_.assign(static_cast<std::size_t>((nx_ + 1) * (ny_ + 1)), -1);
    for (int l = 1; l < ny_; ++l)
      for (int k = 1; k < nx_; ++k) {
        const int b = blocked(k - 1, l - 1) + blocked(k, l - 1) + blocked(k - 1, l) + blocked(k, l);
        if (b == 1) {  // a convex corner: the only vertices a shortest path bends at
          corner_of_vertex_[static_cast<std::size_t>(vertex(k, l))] = static_cast<std::int32_t>(corner_vertex_.size());
          corner_vertex_.push_back(vertex(k, l));
        }
      }
    compute_clearance();
    queued_.assign(static_cast<std::size_t>(cells()) + corner_vertex_.size(), kNotQueued);
    // Offers reach at most one cell diagonal past the offering node's bucket (docs/coverage.md).
    bucket_width_ = 0.25 * std::min(hx_, hy_);
    const double diagonal = std::sqrt(hx_ * hx_ + hy_ * hy_);
    ring_.resize(std::bit_ceil(static_cast<std::size_t>(std::ceil(diagonal / bucket_width_)) + 4));
  }

  std::size_t bytes() const {
    return mask_.capacity() + clearance_.capacity() + final_.capacity() + corner_of_vertex_.capacity() * 4 +
           corner_vertex_.capacity() * 4 + (cell_slots_.capacity() + corner_slots_.capacity()) * sizeof(Slot) +
           queued_.capacity() * 4;
  }

  // Whether this propagation was built for `grid` (same cells, extent and blocked cells).
  bool built_for(const Grid& grid) const {
    return grid.dims() == 2 && grid.cells()[0] == nx_ && grid.cells()[1] == ny_ && grid.cell_size(0) == hx_ &&
           grid.cell_size(1) == hy_ && grid.lo()[0] == lo_x_ && grid.lo()[1] == lo_y_ &&
           std::equal(mask_.begin(), mask_.end(), grid.blocked_mask().begin(), grid.blocked_mask().end());
  }

  // Chebyshev distance (in cells, capped) from each cell to the nearest blocked cell: two chamfer passes.
  // Line of sight uses it to jump across open space.
  void compute_clearance() {
    clearance_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), 255);
    auto at = [&](int i, int j) -> std::uint8_t& { return clearance_[static_cast<std::size_t>(cell(i, j))]; };
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        if (blocked(i, j)) { at(i, j) = 0; continue; }
        int c = at(i, j);
        if (i > 0) c = std::min(c, at(i - 1, j) + 1);
        if (j > 0) {
          c = std::min(c, at(i, j - 1) + 1);
          if (i > 0) c = std::min(c, at(i - 1, j - 1) + 1);
          if (i + 1 < nx_) c = std::min(c, at(i + 1, j - 1) + 1);
        }
        at(i, j) = static_cast<std::uint8_t>(c);
      }
    for (int j = ny_ - 1; j >= 0; --j)
      for (int i = nx_ - 1; i >= 0; --i) {
        int c = at(i, j);
        if (i + 1 < nx_) c = std::min(c, at(i + 1, j) + 1);
        if (j + 1 < ny_) {
          c = std::min(c, at(i, j + 1) + 1);
          if (i + 1 < nx_) c = std::min(c, at(i + 1, j + 1) + 1);
          if (i > 0) c = std::min(c, at(i - 1, j + 1) + 1);
        }
        at(i, j) = static_cast<std::uint8_t>(c);
      }
  }

  // The radius (cell units) of the smallest disc about the centre of cells [a0, a1) x [b0, b1) that
  // holds all their centres.
  static double centre_radius(int a0, int a1, int b0, int b1) {
    const double hu = 0.5 * (a1 - a0 - 1), hv = 0.5 * (b1 - b0 - 1);
    return std::sqrt(hu * hu + hv * hv);
  }

  // The pair rule of `sees` for a cell's sight of r: far enough from r, the cell (i, j) sees r when
  // the one or two cells that the ray from r crosses just before it do (`seen`, for cells nearer r);
  // a diagonal step also needs the vertex it passes not to be a pinch. False: not proven.
  template <class Seen>
  bool sight_from_parents(int i, int j, Uv r, Seen&& seen) const {
    const double du = i + 0.5 - r.u, dv = j + 0.5 - r.v, adu = std::abs(du), adv = std::abs(dv);
    if (adu <= 1.0 && adv <= 1.0) return false;
    const int sx = du > 0 ? 1 : (du < 0 ? -1 : 0), sy = dv > 0 ? 1 : (dv < 0 ? -1 : 0);
    if (adv >= adu) {
      if (sx == 0) return seen(i, j - sy);
      if (adu == adv) return seen(i - sx, j - sy) && !(blocked(i - sx, j) && blocked(i, j - sy));
      return seen(i - sx, j - sy) && seen(i, j - sy);
    }
    if (sy == 0) return seen(i - sx, j);
    return seen(i - sx, j) && seen(i - sx, j - sy);
  }

  // Whether s sees every point of the disc of radius R (cell units) about o, proven by the clearance
  // map alone (false: not proven). The hull of s and the disc lies within R (1 - t / L) of the segment
  // o -> s at the distance t from o (L = |s - o|), and every point within rho of a point p lies in a
  // cell at most floor(rho) + 1 from p's cell (Chebyshev). So walking from o (where obstacles are
  // likelier to be met), a step delta from p at t is safe when R (1 - t / L) + delta + 1 < clearance(p):
  // no blocked cell, hence no blocked square and no touching pair, lies in the hull, and every segment
  // from s into the disc is clear.
  bool hull_clear(Uv s, Uv o, double R) const {
    const double du = s.u - o.u, dv = s.v - o.v, L = std::sqrt(du * du + dv * dv);
    double t = 0.0;
    for (;;) {
      const double f = L > 0.0 ? t / L : 1.0;
      const int i = std::clamp(static_cast<int>(std::floor(o.u + du * f)), 0, nx_ - 1);
      const int j = std::clamp(static_cast<int>(std::floor(o.v + dv * f)), 0, ny_ - 1);
      const double step = clearance_[static_cast<std::size_t>(cell(i, j))] - 2.0 - R * (1.0 - f);
      if (step < 0.5) return false;  // (a floor on the step: no Zeno walk)
      if (t + step >= L) return true;
      t += step;
    }
  }

  // Whether the segment a -> b crosses the open interior of the blocked square of cell `c` (then b
  // does not see a), with a margin: a segment that only grazes it is left to the exact test.
  bool crosses_square(Uv a, Uv b, int c) const {
    const double lo_u = c % nx_, lo_v = c / nx_;
    double t0 = 0.0, t1 = 1.0;
    const auto clip = [&](double from, double delta, double lo) {
      if (delta == 0.0) return from > lo && from < lo + 1.0;
      double ta = (lo - from) / delta, tb = (lo + 1.0 - from) / delta;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      return true;
    };
    if (!clip(a.u, b.u - a.u, lo_u) || !clip(a.v, b.v - a.v, lo_v)) return false;
    return t1 - t0 > 1e-9;
  }

  // One propagation from `sources`, keeping per_cell labels per cell. The slot arrays are kept from
  // the last call when their size is the same: prefill rewrites every free cell's slots, blocked cells'
  // are never written, and the queue is empty after every run.
  void run(const std::vector<Vec3>& sources, int per_cell) {
    n_ = static_cast<int>(sources.size());
    per_cell_ = per_cell;
    vertex_base_ = n_;
    cell_base_ = n_ + (nx_ + 1) * (ny_ + 1);
    source_uv_.clear();
    for (const Vec3& p : sources) source_uv_.push_back({(p.x() - lo_x_) / hx_, (p.y() - lo_y_) / hy_});
    const int m = std::min(per_cell + kSpareSlots, n_);
    const std::size_t slots = static_cast<std::size_t>(cells()) * static_cast<std::size_t>(m);
    if (m != m_ || cell_slots_.size() != slots) cell_slots_.assign(slots, Slot{});
    m_ = m;
    corner_slots_.assign(corner_vertex_.size() * static_cast<std::size_t>(m_), Slot{});
    current_ = 0;
    pending_ = 0;
    prefill();
    for (int i = 0; i < n_; ++i) seed(i);
    std::uint32_t current = 0;
    while (pending_ > 0) {
      auto& bucket = ring_[current & (ring_.size() - 1)];
      current_ = current;
      for (std::size_t k = 0; k < bucket.size(); ++k) {
        if (k + kPrefetchAhead < bucket.size()) prefetch(bucket[k + kPrefetchAhead]);
        const std::int32_t node = bucket[k];
        --pending_;
        if (queued_[static_cast<std::size_t>(node)] != current) continue;  // stale entry
        queued_[static_cast<std::size_t>(node)] = kNotQueued;
        if (node < cells()) process_cell(node);
        else process_corner(node - cells());
      }
      bucket.clear();
      ++current;
      while (!far_.empty() && far_.top().first - current < ring_.size()) {
        ring_[far_.top().first & (ring_.size() - 1)].push_back(far_.top().second);
        far_.pop();
      }
    }
  }

  // Every cell's M + 1 Euclidean-nearest sources (ties by index), found tile by tile. The labels of
  // those the cell sees are exact: no path is shorter than the straight line, so a visible source's
  // geodesic distance is its Euclidean one, and every source geodesically nearer is Euclidean-nearer,
  // hence among them and visible too. A cell that sees all M + 1 is final (`final_`); in the others the
  // occluded ones are left to the propagation. Only the direct labels that can still tell a neighbour
  // something are queued: those by an obstacle (its corners need them) and those beside a cell that is
  // not final and lacks them. Labels deep in open space, most of them, are never processed.
  void prefill() {
    // Tile by tile: first every cell's M + 1 nearest among the tile's candidates, then sight, source by
    // source, proven for the whole tile at once where the open space allows (hull_clear), else cell
    // by cell moving away from the source so that the pair rule (sight_from_parents) can use the
    // cells nearer to it, else by the square that hid the source from the last cell, else by a walk.
    constexpr int kTile = 16;
    final_.assign(static_cast<std::size_t>(cells()), 0);
    std::vector<double> from_centre(static_cast<std::size_t>(n_));
    std::vector<double> kth(static_cast<std::size_t>(n_));
    std::vector<std::int32_t> candidates;
    std::vector<char> tile_sees;
    std::vector<std::pair<double, int>> ranked;  // per tile cell, its m_ nearest (distance, candidate)
    std::vector<std::int32_t> sight;  // per (tile cell, candidate): kUnknown, kSees, or hidden (kHidden or the hiding square)
    std::vector<int> rows, cols;
    for (int j0 = 0; j0 < ny_; j0 += kTile)
      for (int i0 = 0; i0 < nx_; i0 += kTile) {
        const int i1 = std::min(i0 + kTile, nx_), j1 = std::min(j0 + kTile, ny_), w = i1 - i0;
        const auto local = [&](int i, int j) { return static_cast<std::size_t>((j - j0) * w + (i - i0)); };
        // A source among the k nearest of a cell x of the tile lies within d_k(o) + 2 r of the tile's
        // centre o, r the largest |x - o|: d_k(x) <= d_k(o) + r and |o - s| <= |x - s| + r.
        const Uv o{0.5 * (i0 + i1), 0.5 * (j0 + j1)};
        const double r = metric(o, {i0 + 0.5, j0 + 0.5});
        for (int i = 0; i < n_; ++i) from_centre[static_cast<std::size_t>(i)] = metric(o, source_uv_[static_cast<std::size_t>(i)]);
        kth = from_centre;
        std::nth_element(kth.begin(), kth.begin() + (m_ - 1), kth.end());
        const double bound = (kth[static_cast<std::size_t>(m_ - 1)] + 2.0 * r) * (1.0 + 1e-12) + 1e-12;
        candidates.clear();
        for (int i = 0; i < n_; ++i)
          if (from_centre[static_cast<std::size_t>(i)] <= bound) candidates.push_back(i);
        const std::size_t nc = candidates.size();
        ranked.assign(static_cast<std::size_t>(w * (j1 - j0) * m_), {kInf, -1});
        sight.assign(static_cast<std::size_t>(w * (j1 - j0)) * nc, kUnknown);
        for (int j = j0; j < j1; ++j)
          for (int i = i0; i < i1; ++i) {
            if (blocked(i, j)) continue;
            const Uv c{i + 0.5, j + 0.5};
            // Ranked by squared distance (no square root per candidate), ties by index; then the
            // M + 1 taken, by (distance, index) as the slots are ordered.
            std::pair<double, int>* best = ranked.data() + local(i, j) * static_cast<std::size_t>(m_);
            for (std::size_t k = 0; k < nc; ++k) {  // index order: a tie keeps the lower index first
              const Uv q = source_uv_[static_cast<std::size_t>(candidates[k])];
              const double x = (q.u - c.u) * hx_, y = (q.v - c.v) * hy_, d2 = x * x + y * y;
              if (!(d2 < best[m_ - 1].first)) continue;
              int at = m_ - 1;
              while (at > 0 && d2 < best[static_cast<std::size_t>(at - 1)].first) {
                best[static_cast<std::size_t>(at)] = best[static_cast<std::size_t>(at - 1)];
                --at;
              }
              best[static_cast<std::size_t>(at)] = {d2, static_cast<int>(k)};
            }
            for (int a = 0; a < m_; ++a) best[a].first = std::sqrt(best[a].first);  // as metric() computes it
            for (int a = 1; a < m_; ++a)  // a rounding tie of the roots goes by index
              for (int b = a; b > 0 && best[static_cast<std::size_t>(b)].first == best[static_cast<std::size_t>(b - 1)].first &&
                              candidates[static_cast<std::size_t>(best[static_cast<std::size_t>(b)].second)] <
                                  candidates[static_cast<std::size_t>(best[static_cast<std::size_t>(b - 1)].second)];
                   --b)
                std::swap(best[static_cast<std::size_t>(b)], best[static_cast<std::size_t>(b - 1)]);
          }
        tile_sees.assign(nc, 0);
        for (std::size_t k = 0; k < nc; ++k) {
          const Uv q = source_uv_[static_cast<std::size_t>(candidates[k])];
          tile_sees[k] = hull_clear(q, o, centre_radius(i0, i1, j0, j1));
          if (tile_sees[k]) continue;
          // Rows and columns by their distance from the source: a cell's parents come before it.
          rows.clear();
          cols.clear();
          for (int j = j0; j < j1; ++j) rows.push_back(j);
          for (int i = i0; i < i1; ++i) cols.push_back(i);
          std::sort(rows.begin(), rows.end(), [&](int a, int b) { return std::abs(a + 0.5 - q.v) < std::abs(b + 0.5 - q.v); });
          std::sort(cols.begin(), cols.end(), [&](int a, int b) { return std::abs(a + 0.5 - q.u) < std::abs(b + 0.5 - q.u); });
          int hid = -1;  // the square that hid the source from the last hidden cell
          for (const int j : rows)
            for (const int i : cols) {
              if (blocked(i, j)) continue;
              const std::size_t at = local(i, j);
              bool listed = false;
              for (int a = 0; a < m_; ++a) listed |= ranked[at * static_cast<std::size_t>(m_) + static_cast<std::size_t>(a)].second == static_cast<int>(k);
              if (!listed) continue;
              const Uv c{i + 0.5, j + 0.5};
              std::int32_t result = sight_from_parents(i, j, q, [&](int x, int y) {
                return x >= i0 && x < i1 && y >= j0 && y < j1 && sight[local(x, y) * nc + k] == kSees;
              }) ? kSees : kUnknown;
              // Hidden: a shadow widens away from the source, so the square that hides a parent (the
              // cells beside this one towards the source), or the last cell, mostly hides this one.
              const int sx = c.u > q.u ? 1 : (c.u < q.u ? -1 : 0), sy = c.v > q.v ? 1 : (c.v < q.v ? -1 : 0);
              for (const auto& [x, y] : {std::pair{i - sx, j - sy}, std::pair{i, j - sy}, std::pair{i - sx, j}}) {
                if (result != kUnknown) break;
                if (x < i0 || x >= i1 || y < j0 || y >= j1 || (x == i && y == j)) continue;
                const std::int32_t h = sight[local(x, y) * nc + k];
                if (h >= 0 && crosses_square(q, c, h)) result = h;
              }
              if (result == kUnknown && hid >= 0 && crosses_square(q, c, hid)) result = hid;
              if (result == kUnknown) {
                const int b = blocker(q, c);
                result = b == kClear ? kSees : (b >= 0 ? b : kHidden);
                if (b >= 0) hid = b;
              }
              sight[at * nc + k] = result;
            }
        }
        for (int j = j0; j < j1; ++j)
          for (int i = i0; i < i1; ++i) {
            if (blocked(i, j)) {
              final_[static_cast<std::size_t>(cell(i, j))] = 1;  // never takes a label
              continue;
            }
            const std::size_t at = local(i, j);
            Slot* slots = slots_of_cell(cell(i, j));
            int filled = 0;
            for (int a = 0; a < m_; ++a) {
              const auto [d, k] = ranked[at * static_cast<std::size_t>(m_) + static_cast<std::size_t>(a)];
              const std::int32_t s = candidates[static_cast<std::size_t>(k)];
              if (tile_sees[static_cast<std::size_t>(k)] || sight[at * nc + static_cast<std::size_t>(k)] == kSees)
                slots[filled++] = Slot{d, 0.0, s, s, kSelf, false};
            }
            std::fill(slots + filled, slots + m_, Slot{});
            final_[static_cast<std::size_t>(cell(i, j))] = filled == m_;
          }
      }
    // Which direct labels to queue (blocked cells are final: above).
    for (int j = 0; j < ny_; ++j) {
      const int j_lo = std::max(j - 1, 0), j_hi = std::min(j + 1, ny_ - 1);
      for (int i = 0; i < nx_; ++i) {
        const int c = cell(i, j);
        if (blocked_[static_cast<std::size_t>(c)]) continue;
        const int i_lo = std::max(i - 1, 0), i_hi = std::min(i + 1, nx_ - 1);
        const bool near_obstacle = clearance_[static_cast<std::size_t>(c)] < 2;
        bool beside_open = false;  // a free neighbour that is not final
        for (int y = j_lo; y <= j_hi; ++y)
          for (int x = i_lo; x <= i_hi; ++x) beside_open |= final_[static_cast<std::size_t>(cell(x, y))] == 0;
        if (!near_obstacle && !beside_open) continue;
        Slot* slots = slots_of_cell(c);
        for (int k = 0; k < m_ && slots[k].source >= 0; ++k) {
          bool useful = near_obstacle;
          for (int y = j_lo; y <= j_hi && !useful; ++y)
            for (int x = i_lo; x <= i_hi && !useful; ++x)
              useful = !final_[static_cast<std::size_t>(cell(x, y))] && !holds(x, y, slots[k].source, slots[k].source);
          if (!useful) continue;
          slots[k].dirty = true;
          push(c, slots[k].d);
        }
      }
    }
  }

  void write(std::vector<GeodesicLabel>& out) const {
    const std::size_t cells = cell_slots_.size() / static_cast<std::size_t>(m_), keep = static_cast<std::size_t>(per_cell_);
    out.resize(cells * keep);  // every entry is written below: no zeroing first
    const std::size_t kept = std::min(keep, static_cast<std::size_t>(m_));
    for (std::size_t c = 0; c < cells; ++c) {
      GeodesicLabel* o = out.data() + c * keep;
      for (std::size_t k = 0; k < kept; ++k) {
        const Slot& s = cell_slots_[c * static_cast<std::size_t>(m_) + k];
        o[k] = s.source >= 0 ? GeodesicLabel{s.d, s.source, s.first_hop} : GeodesicLabel{};
      }
      std::fill(o + kept, o + keep, GeodesicLabel{});
    }
  }

 private:
  // A bucket's nodes lie on one wavefront per source, all over the grid, and the work is bound by
  // reading their slots and their neighbours': ask for a coming node's memory ahead of time.
  static constexpr std::size_t kPrefetchAhead = 8;
  void prefetch(std::int32_t node) const {
    __builtin_prefetch(&queued_[static_cast<std::size_t>(node)]);
    if (node >= cells()) return;
    const std::size_t m = static_cast<std::size_t>(m_), c = static_cast<std::size_t>(node);
    const std::size_t row = static_cast<std::size_t>(nx_);
    __builtin_prefetch(&clearance_[c]);
    __builtin_prefetch(blocked_ + c);
    const std::size_t n = static_cast<std::size_t>(cells());
    for (std::size_t at : {c, c + row, c - row})  // c - row wraps round on the first row: skipped below
      for (std::size_t x = at - 1; x != at + 2; ++x) {
        if (x >= n) continue;
        __builtin_prefetch(cell_slots_.data() + x * m);
        __builtin_prefetch(cell_slots_.data() + x * m + m - 1);
        __builtin_prefetch(&queued_[x]);
      }
  }
  int cells() const { return nx_ * ny_; }
  int cell(int i, int j) const { return i + nx_ * j; }
  int vertex(int k, int l) const { return k + (nx_ + 1) * l; }
  // Outside the grid counts as blocked: the domain boundary is a wall.
  bool blocked(int i, int j) const {
    return i < 0 || j < 0 || i >= nx_ || j >= ny_ || blocked_[static_cast<std::size_t>(cell(i, j))] != 0;
  }
  int hit(int i, int j) const { return i < 0 || j < 0 || i >= nx_ || j >= ny_ ? kWall : cell(i, j); }
  Uv point(std::int32_t id) const {
    if (id < vertex_base_) return source_uv_[static_cast<std::size_t>(id)];
    if (id < cell_base_) {
      const int v = id - vertex_base_;
      return {static_cast<double>(v % (nx_ + 1)), static_cast<double>(v / (nx_ + 1))};
    }
    const int c = id - cell_base_;
    return {c % nx_ + 0.5, c / nx_ + 0.5};
  }
  double metric(Uv a, Uv b) const {
    const double x = (a.u - b.u) * hx_, y = (a.v - b.v) * hy_;
    return std::sqrt(x * x + y * y);
  }
  Slot* slots_of_cell(int c) { return cell_slots_.data() + static_cast<std::size_t>(c) * static_cast<std::size_t>(m_); }
  Slot* slots_of_corner(int k) { return corner_slots_.data() + static_cast<std::size_t>(k) * static_cast<std::size_t>(m_); }

  // Whether the cell holds a label of `source` rooted at `root`: then the root is visible from it.
  bool holds(int i, int j, std::int32_t source, std::int32_t root) const {
    if (blocked(i, j)) return false;
    const Slot* s = cell_slots_.data() + static_cast<std::size_t>(cell(i, j)) * static_cast<std::size_t>(m_);
    for (int k = 0; k < m_; ++k)
      if (s[k].source == source) return s[k].root == root;
    return false;
  }

  // Exact line of sight in cell units: the segment meets no blocked interior, does not run between two
  // blocked squares, and does not pass a vertex where only a diagonal pair of its cells is free.
  bool clear(Uv a, Uv b) const { return blocker(a, b) == kClear; }
  // kClear, or a blocked cell the segment runs into (kWall where that is outside the grid).
  int blocker(Uv a, Uv b) const {
    double du = b.u - a.u, dv = b.v - a.v;
    if (du == 0.0 && dv == 0.0) return kClear;
    if (du == 0.0 || dv == 0.0) return blocker_axis(a, b);
    const int sx = du > 0 ? 1 : -1, sy = dv > 0 ? 1 : -1;
    for (;;) {
      // The cell entered right after a (a may lie on a grid line).
      int i = du > 0 ? static_cast<int>(std::floor(a.u)) : static_cast<int>(std::ceil(a.u)) - 1;
      int j = dv > 0 ? static_cast<int>(std::floor(a.v)) : static_cast<int>(std::ceil(a.v)) - 1;
      const double adu = std::abs(du), adv = std::abs(dv);
      bool jumped = false;
      while (!jumped) {
        if (blocked(i, j)) return hit(i, j);
        const int free_radius = clearance_[static_cast<std::size_t>(cell(i, j))] - 2;
        if (free_radius >= 1) {
          // Every cell within free_radius + 1 of this one is free, so no square and no touching pair is
          // met before the segment leaves the box of radius free_radius: continue from its exit.
          const double ex = (sx > 0 ? i + free_radius + 1 - a.u : a.u - (i - free_radius));
          const double ey = (sy > 0 ? j + free_radius + 1 - a.v : a.v - (j - free_radius));
          const double t = std::min(ex / adu, ey / adv);
          if (t >= 1.0) return kClear;
          a = {a.u + t * du, a.v + t * dv};
          if (ex / adu <= ey / adv) a.u = sx > 0 ? i + free_radius + 1 : i - free_radius;
          else a.v = sy > 0 ? j + free_radius + 1 : j - free_radius;
          du = b.u - a.u;
          dv = b.v - a.v;
          if (du * sx <= 0.0 || dv * sy <= 0.0) return blocker_axis_or_point(a, b);
          jumped = true;
          break;
        }
        // Distances along each axis to the next grid line; the parameters ex/adu and ey/adv are compared
        // by cross-multiplication, exact for corners and centres (small half-integers).
        const double ex = (sx > 0 ? i + 1 - a.u : a.u - i), ey = (sy > 0 ? j + 1 - a.v : a.v - j);
        const bool x_ends = ex >= adu, y_ends = ey >= adv;
        const double cx = ex * adv, cy = ey * adu;
        if (cx == cy) {
          if (x_ends) return kClear;
          if (blocked(i + sx, j) && blocked(i, j + sy)) return hit(i + sx, j);  // between two squares that touch at a corner
          i += sx;
          j += sy;
        } else if (cx < cy) {
          if (x_ends) return kClear;
          i += sx;
        } else {
          if (y_ends) return kClear;
          j += sy;
        }
      }
    }
  }
  // After a jump that rounding left (almost) parallel to an axis.
  int blocker_axis_or_point(Uv a, Uv b) const {
    if (a.u == b.u && a.v == b.v) return kClear;
    if (a.u == b.u || a.v == b.v) return blocker_axis(a, b);
    return blocker(a, b);
  }

  // A segment parallel to an axis: inside a row/column of cells, or along a grid line with a free
  // square on at least one side, and never switching sides at a vertex where only a diagonal pair is free.
  int blocker_axis(Uv a, Uv b) const {
    const bool vertical = a.u == b.u;
    const double fixed = vertical ? a.u : a.v;
    const double from = vertical ? a.v : a.u, to = vertical ? b.v : b.u;
    const int s = to > from ? 1 : -1;
    auto free_at = [&](int along, int across) { return vertical ? !blocked(across, along) : !blocked(along, across); };
    auto hit_at = [&](int along, int across) { return vertical ? hit(across, along) : hit(along, across); };
    int k = s > 0 ? static_cast<int>(std::floor(from)) : static_cast<int>(std::ceil(from)) - 1;
    const bool on_line = fixed == std::floor(fixed);
    const int across = static_cast<int>(std::floor(fixed));
    bool prev_lo = false, prev_hi = false;
    for (bool first = true;; first = false) {
      const bool lo = on_line ? free_at(k, across - 1) : false, hi = free_at(k, across);
      if (!lo && !hi) return hit_at(k, across);
      if (!first && on_line) {
        const bool diagonal_only = (prev_lo && hi && !prev_hi && !lo) || (prev_hi && lo && !prev_lo && !hi);
        if (diagonal_only) return hit_at(k, lo ? across : across - 1);
      }
      prev_lo = lo;
      prev_hi = hi;
      const double end = s > 0 ? k + 1 : k;
      if ((s > 0 && end >= to) || (s < 0 && end <= to)) return kClear;
      k += s;
    }
  }

  // Labels a source gives the cells around it (where no neighbour pair lies between), by exact sight.
  void seed(int source) {
    const Uv p = source_uv_[static_cast<std::size_t>(source)];
    const int i0 = static_cast<int>(std::floor(p.u - 1.5)), j0 = static_cast<int>(std::floor(p.v - 1.5));
    for (int j = j0; j <= j0 + 3; ++j)
      for (int i = i0; i <= i0 + 3; ++i) {
        if (blocked(i, j)) continue;
        const Uv c{i + 0.5, j + 0.5};
        if (std::abs(c.u - p.u) > 1.0 || std::abs(c.v - p.v) > 1.0 || !clear(p, c)) continue;
        offer_cell(cell(i, j), {metric(p, c), 0.0, source, source, kSelf, true});
      }
  }

  // Inserts a candidate into a node's M slots (one per source, sorted); true when it was taken.
  bool offer(Slot* s, const Slot& cand) {
    int k = 0;
    while (k < m_ && s[k].source != cand.source) ++k;
    if (k == m_) k = m_ - 1;
    if (!before(cand.d, cand.source, s[k])) return false;
    while (k > 0 && before(cand.d, cand.source, s[k - 1])) {
      s[k] = s[k - 1];
      --k;
    }
    s[k] = cand;
    s[k].dirty = true;
    return true;
  }
  bool would_take(const Slot* s, std::int32_t source, double d) const {
    for (int k = 0; k < m_; ++k)
      if (s[k].source == source) return before(d, source, s[k]);
    return before(d, source, s[m_ - 1]);
  }
  void offer_cell(int c, const Slot& cand) {
    if (offer(slots_of_cell(c), cand)) push(c, cand.d);
  }
  void offer_corner(int k, const Slot& cand) {
    if (offer(slots_of_corner(k), cand)) push(cells() + k, cand.d);
  }
  // A node is processed for its slots in the current bucket or an earlier one (late arrivals).
  std::uint32_t bucket_of(double d) const { return std::max(current_, static_cast<std::uint32_t>(d / bucket_width_)); }
  void push(int node, double d) {
    const std::uint32_t b = bucket_of(d);
    std::uint32_t& q = queued_[static_cast<std::size_t>(node)];
    if (q <= b) return;
    q = b;
    ++pending_;
    if (b - current_ < ring_.size()) ring_[b & (ring_.size() - 1)].push_back(node);
    else far_.push({b, node});  // a shadow seed far along its ray
  }
  void requeue_rest(int node, const Slot* s) {
    double d = kInf;
    for (int k = 0; k < m_; ++k)
      if (s[k].dirty) d = std::min(d, s[k].d);
    if (d < kInf) push(node, d);
  }

  // Whether root r is visible from the centre of P = Q + (ex, ey): kClear, a blocking cell or kWall, or
  // kNotDownstream when Q is not one of the two neighbours of P that the ray r -> P crosses between
  // (Q then leaves P to them). Near r the exact test decides; farther out, when both of those
  // neighbours see r, no square fits in the thin triangle they span with r, so the whole triangle is
  // free (docs/coverage.md). When the other one lacks the label (its M slots hold nearer sources, or a
  // root nearer for it), the exact test decides.
  int sees(int qi, int qj, int ex, int ey, Uv r, std::int32_t source, std::int32_t root) const {
    const int pi = qi + ex, pj = qj + ey;
    const Uv c{pi + 0.5, pj + 0.5};
    const double du = c.u - r.u, dv = c.v - r.v, adu = std::abs(du), adv = std::abs(dv);
    if (adu <= 1.0 && adv <= 1.0) return blocker(r, c);
    const int sx = du > 0 ? 1 : (du < 0 ? -1 : 0), sy = dv > 0 ? 1 : (dv < 0 ? -1 : 0);
    const bool q_is_a = ex == sx && ey == sy && sx != 0 && sy != 0;
    bool proven = false;
    if (adv >= adu) {  // the ray crosses the row j - sy between B = (i, j - sy) and A = (i - sx, j - sy)
      const bool q_is_b = ex == 0 && ey == sy;
      if (!q_is_a && !q_is_b) return kNotDownstream;
      if (sx == 0) return kClear;
      if (adu == adv) proven = q_is_a || holds(pi - sx, pj - sy, source, root);
      else proven = q_is_a ? holds(pi, pj - sy, source, root) : holds(pi - sx, pj - sy, source, root);
    } else {  // the column i - sx, between B = (i - sx, j) and A
      const bool q_is_b = ex == sx && ey == 0;
      if (!q_is_a && !q_is_b) return kNotDownstream;
      if (sy == 0) return kClear;
      proven = q_is_a ? holds(pi - sx, pj, source, root) : holds(pi - sx, pj - sy, source, root);
    }
    return proven ? kClear : blocker(r, c);
  }

  // Where the sight from a root to `target` is blocked by cell `b`, the path most likely bends at one of
  // b's corners (a shadow thinner than a cell, which the neighbours' roots miss): offer those corners'
  // labels of `source` as roots, where they see the target.
  template <class Offer>
  void offer_blocker_corners(int b, std::int32_t source, Uv target, std::int32_t skip_root, const Slot* target_slots, Offer&& offer_to) {
    const int bi = b % nx_, bj = b / nx_;
    for (int l = bj; l <= bj + 1; ++l)
      for (int k = bi; k <= bi + 1; ++k) {
        const std::int32_t corner = corner_of_vertex_[static_cast<std::size_t>(vertex(k, l))];
        const std::int32_t id = vertex_base_ + vertex(k, l);
        if (corner < 0 || id == skip_root) continue;
        const Slot* cs = slots_of_corner(corner);
        int at = 0;
        while (at < m_ && cs[at].source != source) ++at;
        if (at == m_) continue;
        const Uv w{static_cast<double>(k), static_cast<double>(l)};
        const double d = cs[at].d + metric(w, target);
        if (!would_take(target_slots, source, d) || !clear(w, target)) continue;
        offer_to(Slot{d, cs[at].d, source, id, cs[at].first_hop == kSelf ? id : cs[at].first_hop, true});
      }
  }

  void process_cell(int c) {
    const int qi = c % nx_, qj = c / nx_;
    const Uv q{qi + 0.5, qj + 0.5};
    Slot* slots = slots_of_cell(c);
    // Three cells or more from every obstacle, Q's neighbours are labelled by the pair rule and exact
    // sight alone; the fallback through Q's centre, to neighbours that Q is not between, is for nearer.
    const bool near_obstacle = clearance_[static_cast<std::size_t>(c)] < 2;
    const bool open_space = clearance_[static_cast<std::size_t>(c)] >= 3;
    for (int k = 0; k < m_; ++k) {
      if (!slots[k].dirty || bucket_of(slots[k].d) != current_) continue;
      slots[k].dirty = false;
      const Slot s = slots[k];  // offers below never touch this cell's slots
      const bool from_source = s.root < n_;
      const Uv r = point(s.root);
      const std::int32_t hop_via_q = from_source ? cell_base_ + c : s.first_hop;
      // In open space only the neighbours away from r can have Q between them and r (at most three).
      const double qdu = q.u - r.u, qdv = q.v - r.v;
      const bool forward_only = open_space && std::abs(qdu) >= 1.0 && std::abs(qdv) >= 1.0;
      const int fx = qdu > 0 ? 1 : -1, fy = qdv > 0 ? 1 : -1;
      for (int ey = -1; ey <= 1; ++ey)
        for (int ex = -1; ex <= 1; ++ex) {
          if (ex == 0 && ey == 0) continue;
          if (forward_only && ((ex != 0 && ex != fx) || (ey != 0 && ey != fy))) continue;
          const int pi = qi + ex, pj = qj + ey;
          if (blocked(pi, pj)) continue;
          const bool diagonal = ex != 0 && ey != 0;
          if (diagonal && blocked(qi + ex, qj) && blocked(qi, qj + ey)) continue;
          const int seen = sees(qi, qj, ex, ey, r, s.source, s.root);
          const Uv p{pi + 0.5, pj + 0.5};
          const int target = cell(pi, pj);
          if (seen == kClear) {
            offer_cell(target, {s.d_root + metric(r, p), s.d_root, s.source, s.root, from_source ? kSelf : s.first_hop, true});
            continue;
          }
          if (seen == kNotDownstream && (diagonal || open_space)) continue;
          // A path through Q's centre: always feasible, so every reachable cell gets a label.
          const double d = s.d + metric(q, p);
          if (would_take(slots_of_cell(target), s.source, d)) offer_cell(target, {d, s.d, s.source, cell_base_ + c, hop_via_q, true});
          if (seen >= 0)
            offer_blocker_corners(seen, s.source, p, s.root, slots_of_cell(target), [&](const Slot& cand) { offer_cell(target, cand); });
        }
      if (!near_obstacle) continue;  // no blocked neighbour: none of its vertices is a corner
      for (int l = qj; l <= qj + 1; ++l)
        for (int kx = qi; kx <= qi + 1; ++kx) {
          const std::int32_t corner = corner_of_vertex_[static_cast<std::size_t>(vertex(kx, l))];
          if (corner < 0 || vertex_base_ + vertex(kx, l) == s.root) continue;
          const Uv v{static_cast<double>(kx), static_cast<double>(l)};
          const double d = s.d_root + metric(r, v);
          Slot* cs = slots_of_corner(corner);
          if (!would_take(cs, s.source, d)) continue;
          const int seen = blocker(r, v);
          if (seen == kClear) {
            offer_corner(corner, {d, s.d_root, s.source, s.root, from_source ? kSelf : s.first_hop, true});
            continue;
          }
          const double dq = s.d + metric(q, v);
          if (would_take(cs, s.source, dq)) offer_corner(corner, {dq, s.d, s.source, cell_base_ + c, hop_via_q, true});
          if (seen >= 0)
            offer_blocker_corners(seen, s.source, v, vertex_base_ + vertex(kx, l), cs, [&](const Slot& cand) { offer_corner(corner, cand); });
        }
    }
    requeue_rest(c, slots);
  }

  void process_corner(int corner) {
    const int vid = corner_vertex_[static_cast<std::size_t>(corner)];
    const int kx = vid % (nx_ + 1), l = vid / (nx_ + 1);
    const Uv v{static_cast<double>(kx), static_cast<double>(l)};
    Slot* slots = slots_of_corner(corner);
    for (int k = 0; k < m_; ++k) {
      if (!slots[k].dirty || bucket_of(slots[k].d) != current_) continue;
      slots[k].dirty = false;
      const Slot s = slots[k];
      const Slot label{kInf, s.d, s.source, vertex_base_ + vid, s.first_hop == kSelf ? vertex_base_ + vid : s.first_hop, true};
      for (int j = l - 1; j <= l; ++j)
        for (int i = kx - 1; i <= kx; ++i) {
          if (blocked(i, j)) continue;
          Slot cand = label;
          cand.d = s.d + metric(v, {i + 0.5, j + 0.5});
          offer_cell(cell(i, j), cand);
        }
      seed_shadow(v, point(s.root), label);
    }
    requeue_rest(cells() + corner, slots);
  }

  // The cells just behind corner v as seen from root r, along the shadow line r -> v extended, are the
  // first to bend at v. The neighbours of v may all see r, so without these seeds a thin shadow would
  // never hear of v. The seeds stop at an obstacle or after kShadowSeeds cells; propagation goes on.
  void seed_shadow(Uv v, Uv r, const Slot& label) {
    constexpr int kShadowSeeds = 32;
    const double du = v.u - r.u, dv = v.v - r.v;
    if (du == 0.0 && dv == 0.0) return;
    const int sx = du > 0 ? 1 : (du < 0 ? -1 : 0), sy = dv > 0 ? 1 : (dv < 0 ? -1 : 0);
    // The cell the ray enters from v; along an axis, the one of the two beside it that is free.
    int i = sx >= 0 ? static_cast<int>(v.u) : static_cast<int>(v.u) - 1;
    int j = sy >= 0 ? static_cast<int>(v.v) : static_cast<int>(v.v) - 1;
    if (sx == 0 && blocked(i, j)) i -= 1;
    if (sy == 0 && blocked(i, j)) j -= 1;
    const double adu = std::abs(du), adv = std::abs(dv);
    for (int step = 0; step < kShadowSeeds; ++step) {
      if (blocked(i, j)) return;
      const Uv c{i + 0.5, j + 0.5};
      const double d = label.d_root + metric(v, c);
      if (would_take(slots_of_cell(cell(i, j)), label.source, d) && clear(v, c)) {
        Slot cand = label;
        cand.d = d;
        offer_cell(cell(i, j), cand);
      }
      // A corner of a crossed cell may lie in the shadow too (a thin one, along an obstacle's side)
      // while its own cells all see r: it bends at v as well.
      for (int l = j; l <= j + 1; ++l)
        for (int k = i; k <= i + 1; ++k) {
          const std::int32_t corner = corner_of_vertex_[static_cast<std::size_t>(vertex(k, l))];
          if (corner < 0 || vertex_base_ + vertex(k, l) == label.root) continue;
          const Uv w{static_cast<double>(k), static_cast<double>(l)};
          const double dw = label.d_root + metric(v, w);
          if (would_take(slots_of_corner(corner), label.source, dw) && clear(v, w)) {
            Slot cand = label;
            cand.d = dw;
            offer_corner(corner, cand);
          }
        }
      // Next cell along the ray (distances to the next grid lines, compared by cross-multiplication).
      const double ex = sx > 0 ? i + 1 - v.u : (sx < 0 ? v.u - i : kInf);
      const double ey = sy > 0 ? j + 1 - v.v : (sy < 0 ? v.v - j : kInf);
      if (sx == 0) { j += sy; continue; }
      if (sy == 0) { i += sx; continue; }
      const double cx = ex * adv, cy = ey * adu;
      if (cx == cy) {
        if (blocked(i + sx, j) && blocked(i, j + sy)) return;
        i += sx;
        j += sy;
      } else if (cx < cy) {
        i += sx;
      } else {
        j += sy;
      }
    }
  }

  int nx_, ny_;
  int m_ = 0, per_cell_ = 0, n_ = 0;  // m_: slots kept while propagating, per_cell_ of them returned
  double hx_, hy_, lo_x_, lo_y_;
  std::vector<std::uint8_t> mask_;
  const std::uint8_t* blocked_ = nullptr;
  std::int32_t vertex_base_ = 0, cell_base_ = 0;
  std::vector<Uv> source_uv_;
  // The per-cell arrays are read at scattered places (one wavefront per source): huge pages spare
  // the TLB misses on large grids. Small ones fit the TLB anyway and would pay for zeroing 2 MiB pages.
  template <class T>
  struct CellAllocator {
    using value_type = T;
    static constexpr std::size_t kHugeFrom = std::size_t{8} << 20;
    CellAllocator() = default;
    template <class U>
    CellAllocator(const CellAllocator<U>&) {}
    T* allocate(std::size_t n) {
      if (n * sizeof(T) >= kHugeFrom) return detail::HugePageAllocator<T>().allocate(n);
      return std::allocator<T>().allocate(n);
    }
    void deallocate(T* p, std::size_t n) {
      if (n * sizeof(T) >= kHugeFrom) detail::HugePageAllocator<T>().deallocate(p, n);
      else std::allocator<T>().deallocate(p, n);
    }
    template <class U>
    bool operator==(const CellAllocator<U>&) const { return true; }
  };
  template <class T>
  using Cells = std::vector<T, CellAllocator<T>>;
  Cells<std::uint8_t> clearance_;
  Cells<std::uint8_t> final_;  // per cell: its M + 1 Euclidean-nearest sources all visible (prefill)
  Cells<std::int32_t> corner_of_vertex_;
  std::vector<std::int32_t> corner_vertex_;
  Cells<Slot> cell_slots_;
  std::vector<Slot> corner_slots_;
  Cells<std::uint32_t> queued_;
  std::vector<std::vector<std::int32_t>> ring_;
  using Far = std::pair<std::uint32_t, std::int32_t>;
  std::priority_queue<Far, std::vector<Far>, std::greater<>> far_;
  double bucket_width_ = 1.0;
  std::uint32_t current_ = 0;
  std::size_t pending_ = 0;
};

void check_input(const Grid& grid, const std::vector<Vec3>& sources, int per_cell) {
  if (grid.dims() != 2) {
    std::string message = "geodesic_field: only 2-D grids (this one has ";
    message += std::to_string(grid.dims());
    message += " dimensions)";
    throw std::invalid_argument(message);
  }
  if (per_cell < 1) throw std::invalid_argument("geodesic_field: at least one label per cell");
  const int nx = grid.cells()[0], ny = grid.cells()[1];
  if (static_cast<double>(nx + 1) * (ny + 1) + nx * static_cast<double>(ny) + static_cast<double>(sources.size()) > 2.0e9)
    throw std::invalid_argument("geodesic_field: grid too large for 32-bit point ids");
  for (std::size_t s = 0; s < sources.size(); ++s) {
    const Vec3& p = sources[s];
    std::string where = "geodesic_field: source ";
    where += std::to_string(s);
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !grid.contains(p)) {
      where += " is outside the domain";
      throw std::invalid_argument(where);
    }
    // Free when some free cell's closed square holds it (a point on a blocked square's side is free).
    const double u = (p.x() - grid.lo()[0]) / grid.cell_size(0), v = (p.y() - grid.lo()[1]) / grid.cell_size(1);
    bool free = false;
    for (int j = static_cast<int>(std::ceil(v)) - 1; j <= static_cast<int>(std::floor(v)); ++j)
      for (int i = static_cast<int>(std::ceil(u)) - 1; i <= static_cast<int>(std::floor(u)); ++i)
        if (i >= 0 && j >= 0 && i < nx && j < ny && !grid.blocked(grid.index(i, j))) free = true;
    if (!free) {
      where += " lies inside a blocked cell";
      throw std::invalid_argument(where);
    }
  }
}

}  // namespace

struct GeodesicWorkspace::State {
  std::unique_ptr<Propagation> propagation;  // for the grid of the last call
  GeodesicLabels labels;
};

GeodesicWorkspace::GeodesicWorkspace() : state_(std::make_unique<State>()) {}
GeodesicWorkspace::~GeodesicWorkspace() = default;
GeodesicWorkspace::GeodesicWorkspace(GeodesicWorkspace&&) noexcept = default;
GeodesicWorkspace& GeodesicWorkspace::operator=(GeodesicWorkspace&&) noexcept = default;

void GeodesicWorkspace::fill(const Grid& grid, const std::vector<Vec3>& sources, int per_cell, GeodesicLabels& out) {
  check_input(grid, sources, per_cell);
  out.per_cell_ = per_cell;
  out.nx_ = grid.cells()[0];
  out.ny_ = grid.cells()[1];
  out.lo_x_ = grid.lo()[0];
  out.lo_y_ = grid.lo()[1];
  out.hx_ = grid.cell_size(0);
  out.hy_ = grid.cell_size(1);
  out.sources_ = sources;
  if (sources.empty()) {
    out.labels_.assign(grid.size() * static_cast<std::size_t>(per_cell), GeodesicLabel{});
    return;
  }
  if (!state_->propagation || !state_->propagation->built_for(grid)) {
    state_->propagation.reset();  // the old buffers go before the new ones come
    state_->propagation = std::make_unique<Propagation>(grid);
  }
  state_->propagation->run(sources, per_cell);
  state_->propagation->write(out.labels_);
}

const GeodesicLabels& GeodesicWorkspace::nearest(const Grid& grid, const std::vector<Vec3>& sources, int per_cell) {
  fill(grid, sources, per_cell, state_->labels);
  return state_->labels;
}

std::size_t GeodesicWorkspace::bytes() const {
  return state_->labels.bytes() + (state_->propagation ? state_->propagation->bytes() : 0);
}

GeodesicLabels geodesic_nearest(const Grid& grid, const std::vector<Vec3>& sources, int per_cell) {
  GeodesicLabels out;
  GeodesicWorkspace().fill(grid, sources, per_cell, out);
  return out;
}

Vec3 GeodesicLabels::first_point(std::size_t cell, const GeodesicLabel& label) const {
  const int n = static_cast<int>(sources_.size());
  const int vertices = (nx_ + 1) * (ny_ + 1);
  double u = 0, v = 0;
  if (label.first_hop == kSelf) {
    u = static_cast<double>(cell % static_cast<std::size_t>(nx_)) + 0.5;
    v = static_cast<double>(cell / static_cast<std::size_t>(nx_)) + 0.5;
  } else if (label.first_hop < n + vertices) {
    const int id = label.first_hop - n;
    u = id % (nx_ + 1);
    v = id / (nx_ + 1);
  } else {
    const int id = label.first_hop - n - vertices;
    u = id % nx_ + 0.5;
    v = id / nx_ + 0.5;
  }
  return {lo_x_ + u * hx_, lo_y_ + v * hy_, 0.0};
}

Vec3 GeodesicLabels::gradient(std::size_t cell, const GeodesicLabel& label) const {
  if (label.source < 0) return Vec3::Zero();
  const Vec3 diff = sources_[static_cast<std::size_t>(label.source)] - first_point(cell, label);
  // A plain square root (the coordinates are domain-sized, far from overflow): std::hypot's care cost
  // a tenth of a whole coverage evaluation at 200 x 200 cells.
  const double norm = std::sqrt(diff.x() * diff.x() + diff.y() * diff.y());
  if (!(norm > 0.0)) return Vec3::Zero();
  const double inv = 1.0 / norm;
  return Vec3(diff.x() * inv, diff.y() * inv, 0.0);
}

GeodesicField geodesic_field(const Grid& grid, const Vec3& source) {
  const GeodesicLabels labels = geodesic_nearest(grid, {source}, 1);
  GeodesicField field;
  field.distance.resize(labels.cells());
  field.gradient.resize(labels.cells());
  for (std::size_t c = 0; c < labels.cells(); ++c) {
    const GeodesicLabel& label = labels.at(c)[0];
    field.distance[c] = label.distance;
    field.gradient[c] = labels.gradient(c, label);
  }
  return field;
}

}  // namespace ef::coverage
