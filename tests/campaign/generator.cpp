// Random missions for the campaign: domains with box obstacles, fleets with explicit starts, Poisson demand
// from light load to overload, scripted bursts that crowd each other, walls and obstacles, and failures.
// Everything derives from the seed through ef::Rng, so a seed replays its mission exactly.
#include "generator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <queue>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/rng.hpp"

namespace ef::campaign {

GeneratorSize ci_size() { return GeneratorSize{2, 5, 30.0, 45.0}; }
GeneratorSize long_size() { return GeneratorSize{2, 30, 30.0, 120.0}; }

namespace {

constexpr double kSeparation = 0.5;  // vehicle.separation, written into every scenario

// Rounds to a decimal step (0.1, 0.01, 1e-3): k / 10^d is the double nearest the decimal, so it prints short.
double round_to(double x, double step) {
  const double inv = std::round(1.0 / step);
  return std::round(x * inv) / inv;
}
std::string num(double x) {
  const double r = round_to(x, 1e-3);
  return fmt::format("{}", r == 0.0 ? 0.0 : r);  // never "-0"
}

struct P2 {
  double x = 0, y = 0;
};
// An obstacle as cell indices [i0, i1) x [j0, j1): its sides lie on cell boundaries, so the rasterised
// grid of scenario.md blocks exactly the cells under the box and no free cell overlaps a box.
struct CellBox {
  int i0, i1, j0, j1;
};
struct Event {
  double time;
  P2 p;
  int uavs;
};

class Builder {
 public:
  Builder(std::uint64_t seed, const GeneratorSize& size) : seed_(seed), size_(size), rng_(seed * 0x9E3779B97F4A7C15ull + 17) {}

  std::string build() {
    make_domain();
    make_obstacles();
    make_fleet();
    duration_ = std::round(rng_.uniform(size_.min_duration, size_.max_duration));
    make_demand();
    make_scripted();
    make_failures();
    return write();
  }

 private:
  // ---- geometry -------------------------------------------------------------------------------------
  void make_domain() {
    h_ = round_to(rng_.uniform(0.2, 0.5), 0.01);
    const double wx = rng_.uniform(4.0, 20.0);
    const double wy = rng_.uniform() < 0.5 ? wx : rng_.uniform(4.0, 20.0);
    cx_ = std::clamp(static_cast<int>(std::lround(wx / h_)), static_cast<int>(std::ceil(4.0 / h_)), static_cast<int>(20.0 / h_));
    cy_ = std::clamp(static_cast<int>(std::lround(wy / h_)), static_cast<int>(std::ceil(4.0 / h_)), static_cast<int>(20.0 / h_));
    // Half the domains sit away from the origin, so that no code can assume lo = 0.
    lox_ = rng_.uniform() < 0.5 ? 0.0 : round_to(rng_.uniform(-5.0, 5.0), 0.1);
    loy_ = rng_.uniform() < 0.5 ? 0.0 : round_to(rng_.uniform(-5.0, 5.0), 0.1);
    hix_ = round_to(lox_ + cx_ * h_, 1e-3);
    hiy_ = round_to(loy_ + cy_ * h_, 1e-3);
    blocked_.assign(static_cast<std::size_t>(cx_ * cy_), 0);
  }

  double bx(int i) const { return lox_ + i * h_; }
  double by(int j) const { return loy_ + j * h_; }

  void make_obstacles() {
    const int wanted = rng_.uniform() < 0.3 ? 0 : 1 + static_cast<int>(rng_.below(5));
    const int limit = static_cast<int>(0.15 * cx_ * cy_);
    for (int attempt = 0; attempt < 40 && static_cast<int>(boxes_.size()) < wanted; ++attempt) {
      const int w = 1 + static_cast<int>(rng_.below(static_cast<std::uint64_t>(std::max(1, cx_ / 4))));
      const int hgt = 1 + static_cast<int>(rng_.below(static_cast<std::uint64_t>(std::max(1, cy_ / 4))));
      const int i0 = static_cast<int>(rng_.below(static_cast<std::uint64_t>(cx_ - w + 1)));
      const int j0 = static_cast<int>(rng_.below(static_cast<std::uint64_t>(cy_ - hgt + 1)));
      const CellBox b{i0, i0 + w, j0, j0 + hgt};
      auto trial = blocked_;
      for (int i = b.i0; i < b.i1; ++i)
        for (int j = b.j0; j < b.j1; ++j) trial[static_cast<std::size_t>(j * cx_ + i)] = 1;
      if (std::count(trial.begin(), trial.end(), 1) > limit || !connected(trial)) continue;
      blocked_ = std::move(trial);
      boxes_.push_back(b);
    }
  }

  // The free cells form one 4-connected region: no event can lie where no UAV can fly.
  bool connected(const std::vector<char>& blocked) const {
    const auto n = blocked.size();
    const auto first = std::find(blocked.begin(), blocked.end(), 0);
    if (first == blocked.end()) return false;
    std::vector<char> seen(n, 0);
    std::queue<int> q;
    q.push(static_cast<int>(first - blocked.begin()));
    seen[static_cast<std::size_t>(q.front())] = 1;
    std::size_t reached = 1;
    while (!q.empty()) {
      const int c = q.front();
      q.pop();
      const int i = c % cx_, j = c / cx_;
      const int next[4][2] = {{i + 1, j}, {i - 1, j}, {i, j + 1}, {i, j - 1}};
      for (const auto& nb : next) {
        if (nb[0] < 0 || nb[1] < 0 || nb[0] >= cx_ || nb[1] >= cy_) continue;
        const auto k = static_cast<std::size_t>(nb[1] * cx_ + nb[0]);
        if (blocked[k] || seen[k]) continue;
        seen[k] = 1;
        ++reached;
        q.push(static_cast<int>(k));
      }
    }
    return reached == static_cast<std::size_t>(std::count(blocked.begin(), blocked.end(), 0));
  }

  // Distance from p to the box (0 inside).
  double box_distance(const P2& p, const CellBox& b) const {
    const double dx = std::max({bx(b.i0) - p.x, 0.0, p.x - bx(b.i1)});
    const double dy = std::max({by(b.j0) - p.y, 0.0, p.y - by(b.j1)});
    return std::hypot(dx, dy);
  }
  // p (rounded as it will be written) lies in the domain, `margin` clear of every box.
  bool free_at(const P2& p, double margin) const {
    if (p.x <= lox_ || p.x >= hix_ || p.y <= loy_ || p.y >= hiy_) return false;
    for (const auto& b : boxes_)
      if (box_distance(p, b) <= margin) return false;
    return true;
  }
  P2 rounded(P2 p) const { return {round_to(p.x, 1e-3), round_to(p.y, 1e-3)}; }
  P2 random_point() { return rounded({rng_.uniform(lox_, hix_), rng_.uniform(loy_, hiy_)}); }
  P2 random_free_point() {
    for (;;) {
      const P2 p = random_point();
      if (free_at(p, 0.02)) return p;
    }
  }

  // ---- fleet ----------------------------------------------------------------------------------------
  void make_fleet() {
    const int wanted = size_.min_vehicles + static_cast<int>(rng_.below(static_cast<std::uint64_t>(size_.max_vehicles - size_.min_vehicles + 1)));
    for (int attempt = 0; attempt < 5000 && static_cast<int>(starts_.size()) < wanted; ++attempt) {
      const P2 p = random_point();
      if (p.x < lox_ + 0.15 || p.x > hix_ - 0.15 || p.y < loy_ + 0.15 || p.y > hiy_ - 0.15) continue;
      if (!free_at(p, 0.3)) continue;
      const bool clear = std::all_of(starts_.begin(), starts_.end(),
                                     [&](const P2& q) { return std::hypot(p.x - q.x, p.y - q.y) >= kSeparation + 1e-9; });
      if (clear) starts_.push_back(p);
    }
    n_ = static_cast<int>(starts_.size());
  }

  int max_m() const { return std::min(4, n_); }
  int random_m(int lo = 1) { return lo + static_cast<int>(rng_.below(static_cast<std::uint64_t>(max_m() - lo + 1))); }

  // ---- demand ---------------------------------------------------------------------------------------
  void make_demand() {
    service_ = rng_.uniform() < 0.4 ? 0.0 : round_to(rng_.uniform(0.5, 5.0), 0.1);
    std::vector<int> levels;
    for (int m = 1; m <= max_m(); ++m) levels.push_back(m);
    // A random non-empty subset of the levels.
    const int count = 1 + static_cast<int>(rng_.below(std::min<std::uint64_t>(3, levels.size())));
    for (std::size_t k = levels.size(); k > 1; --k) std::swap(levels[k - 1], levels[rng_.below(k)]);
    levels.resize(static_cast<std::size_t>(count));
    std::sort(levels.begin(), levels.end());
    // Load: the fleet-seconds asked per second over those available, from 0.1 (light) to 2 (overload).
    const double load = std::exp(rng_.uniform(std::log(0.1), std::log(2.0)));
    const double travel = 0.4 * std::sqrt((hix_ - lox_) * (hiy_ - loy_)) + 2.0;
    std::vector<double> share;
    double busy = 0.0;
    for (int m : levels) {
      share.push_back(rng_.uniform(0.2, 1.0));
      busy += share.back() * m * (travel + service_);
    }
    const double total_rate = load * n_ / busy;
    for (std::size_t k = 0; k < levels.size(); ++k) {
      std::string density = "uniform";
      if (rng_.uniform() < 0.5) {
        density = "{gaussians: [";
        const int g = 1 + static_cast<int>(rng_.below(2));
        for (int q = 0; q < g; ++q) {
          const P2 mean = random_point();
          density += fmt::format("{}{{mean: [{}, {}], sigma: [{}, {}], weight: {}}}", q ? ", " : "", num(mean.x), num(mean.y),
                                 num(rng_.uniform(0.3, 0.4 * (hix_ - lox_))), num(rng_.uniform(0.3, 0.4 * (hiy_ - loy_))),
                                 num(rng_.uniform(0.2, 1.0)));
        }
        density += "]}";
      }
      demand_ += fmt::format("  - {{uavs: {}, rate: {:.6g}, density: {}}}\n", levels[k],
                             std::max(1e-4, share[k] * total_rate), density);
    }
    poisson_until_ = std::max(1.0, round_to(duration_ * rng_.uniform(0.5, 1.0), 0.1));
  }

  // ---- scripted events: the geometries that crowd ----------------------------------------------------
  static double ring(int m) { return m <= 1 ? 0.0 : kSeparation / (2.0 * std::sin(std::numbers::pi / m)); }
  double random_time() { return round_to(rng_.uniform(0.0, 0.8 * duration_), 0.1); }

  void make_scripted() {
    const int groups = static_cast<int>(rng_.below(5));
    for (int g = 0; g < groups; ++g) {
      switch (rng_.below(5)) {
        case 0: burst(); break;
        case 1: repeat(); break;
        case 2: corner(); break;
        case 3: wall(); break;
        default: beside_obstacle(); break;
      }
    }
  }

  // k events at once, all within a radius smaller than their slot rings.
  void burst() {
    if (max_m() < 2) return;
    const double t = random_time();
    const P2 c = random_free_point();
    const int k = 2 + static_cast<int>(rng_.below(3));
    for (int q = 0; q < k; ++q) {
      const int m = random_m(2);
      const double r = rng_.uniform(0.0, 0.9 * ring(2));  // ring(2) is the smallest ring of m >= 2
      const double a = rng_.uniform(0.0, 2.0 * std::numbers::pi);
      const P2 p = rounded({c.x + r * std::cos(a), c.y + r * std::sin(a)});
      if (free_at(p, 0.02)) events_.push_back({t, p, m});
    }
  }
  // The same point two or three times, at once or a few seconds apart.
  void repeat() {
    const P2 p = random_free_point();
    const double t = random_time();
    const bool together = rng_.uniform() < 0.5;
    const int k = 2 + static_cast<int>(rng_.below(2));
    for (int q = 0; q < k; ++q) events_.push_back({together ? t : round_to(t + rng_.uniform(0.0, 5.0), 0.1), p, random_m()});
  }
  void corner() {
    const double dx = rng_.uniform(0.02, 0.2), dy = rng_.uniform(0.02, 0.2);
    const P2 p = rounded({rng_.uniform() < 0.5 ? lox_ + dx : hix_ - dx, rng_.uniform() < 0.5 ? loy_ + dy : hiy_ - dy});
    if (free_at(p, 0.02)) events_.push_back({random_time(), p, random_m()});
  }
  void wall() {
    const double d = rng_.uniform(0.02, 0.2);
    P2 p = random_point();
    switch (rng_.below(4)) {
      case 0: p.x = lox_ + d; break;
      case 1: p.x = hix_ - d; break;
      case 2: p.y = loy_ + d; break;
      default: p.y = hiy_ - d; break;
    }
    p = rounded(p);
    if (free_at(p, 0.02)) events_.push_back({random_time(), p, random_m()});
  }
  void beside_obstacle() {
    if (boxes_.empty()) return;
    const CellBox& b = boxes_[rng_.below(boxes_.size())];
    const double d = rng_.uniform(0.03, 0.15);
    P2 p{rng_.uniform(bx(b.i0), bx(b.i1)), rng_.uniform(by(b.j0), by(b.j1))};
    switch (rng_.below(4)) {
      case 0: p.x = bx(b.i0) - d; break;
      case 1: p.x = bx(b.i1) + d; break;
      case 2: p.y = by(b.j0) - d; break;
      default: p.y = by(b.j1) + d; break;
    }
    p = rounded(p);
    if (free_at(p, 0.02)) events_.push_back({random_time(), p, random_m()});
  }

  // ---- failures -------------------------------------------------------------------------------------
  void make_failures() {
    const int most = n_ / 3;
    if (most == 0 || rng_.uniform() < 0.4) return;
    const int count = 1 + static_cast<int>(rng_.below(static_cast<std::uint64_t>(most)));
    std::vector<int> ids(static_cast<std::size_t>(n_));
    for (int i = 0; i < n_; ++i) ids[static_cast<std::size_t>(i)] = i + 1;
    for (std::size_t k = ids.size(); k > 1; --k) std::swap(ids[k - 1], ids[rng_.below(k)]);
    for (int k = 0; k < count; ++k)
      failures_ += fmt::format("  - {{vehicle: uav{}, time: {}}}\n", ids[static_cast<std::size_t>(k)],
                               round_to(rng_.uniform(0.0, duration_), 0.1));
  }

  // ---- the file -------------------------------------------------------------------------------------
  std::string write() const {
    std::string s = fmt::format("# Generated by the mission campaign (tests/campaign), seed {}.\n", seed_);
    s += fmt::format("version: 1\nname: campaign-{}\nseed: {}\n", seed_, seed_);
    s += fmt::format("domain:\n  bounds: [[{}, {}], [{}, {}]]\n  cells: [{}, {}]\n", num(lox_), num(hix_), num(loy_), num(hiy_), cx_, cy_);
    if (!boxes_.empty()) {
      s += "  obstacles:\n";
      for (const auto& b : boxes_)
        s += fmt::format("    - {{min: [{}, {}], max: [{}, {}]}}\n", num(bx(b.i0)), num(by(b.j0)), num(bx(b.i1)), num(by(b.j1)));
    }
    s += "demand:\n" + demand_;
    s += "fleet:\n  vehicles:\n";
    for (int i = 0; i < n_; ++i)
      s += fmt::format("    - {{id: uav{}, start: [{}, {}]}}\n", i + 1, num(starts_[static_cast<std::size_t>(i)].x),
                       num(starts_[static_cast<std::size_t>(i)].y));
    s += fmt::format("vehicle:\n  separation: {}\n", kSeparation);
    s += "events:\n";
    s += fmt::format("  poisson: {{until: {}}}\n", poisson_until_);
    if (!events_.empty()) {
      s += "  scripted:\n";
      for (const auto& e : events_)
        s += fmt::format("    - {{time: {}, position: [{}, {}], uavs: {}}}\n", e.time, num(e.p.x), num(e.p.y), e.uavs);
    }
    if (!failures_.empty()) s += "failures:\n" + failures_;
    s += fmt::format("service_time: {}\nduration: {}\n", service_, duration_);
    return s;
  }

  std::uint64_t seed_;
  GeneratorSize size_;
  Rng rng_;
  double h_ = 0.25, lox_ = 0, loy_ = 0, hix_ = 0, hiy_ = 0;
  int cx_ = 1, cy_ = 1, n_ = 0;
  std::vector<char> blocked_;
  std::vector<CellBox> boxes_;
  std::vector<P2> starts_;
  std::vector<Event> events_;
  std::string demand_, failures_;
  double duration_ = 60, poisson_until_ = 60, service_ = 0;
};

}  // namespace

std::string generate_mission(std::uint64_t seed, const GeneratorSize& size) { return Builder(seed, size).build(); }

}  // namespace ef::campaign
