// Scenario loading and validation (../shared/spec/scenario.md). Every key is checked: unknown keys,
// wrong types, non-finite numbers and out-of-range values are errors "file:line:col: key.path: reason".
#include "scenario/load_scenario.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/movingai.hpp"
#include "core/rng.hpp"
#include "scenario/yaml_reader.hpp"
#include "scenario/yaml_tree.hpp"

namespace ef {
namespace {

using yaml::Node;
using yaml::Reader;

constexpr double kPi = 3.14159265358979323846;
constexpr long kMaxCellsPerDim = 100000;
constexpr double kMaxCells = 5.0e7;
// What a mission keeps per grid cell: about 72 + 16 M bytes for M demand levels (measured: peak RSS of
// `eventfleet run` on 1000^2 and 2000^2 cells, 88, 104 and 136 bytes per cell for M = 1, 2, 4). A scenario
// whose grid would need more than kMemoryBound is refused up front.
constexpr double kBytesPerCellBase = 72.0, kBytesPerCellPerLevel = 16.0;
constexpr double kMemoryBound = 4.0 * 1024 * 1024 * 1024;
constexpr long kMaxVehicles = 100000;

class ScenarioParser {
 public:
  ScenarioParser(const std::string& file, const std::filesystem::path& base_dir) : r_(file), file_(file), base_(base_dir) {}

  Scenario parse(const Node& root) {
    Scenario sc;
    sc.source = file_;
    r_.keys(root, "", {"version", "name", "seed", "domain", "demand", "cost", "fleet", "vehicle", "paths", "events",
                       "failures", "sensing", "wind", "service_time", "duration"});
    sc.version = static_cast<int>(r_.integer(r_.require(root, "", "version"), "version", 1, 1));
    if (const Node* n = root.find("name")) sc.name = r_.string(*n, "name");
    if (const Node* n = root.find("seed")) sc.seed = r_.unsigned_integer(*n, "seed");
    parse_domain(r_.require(root, "", "domain"), sc);
    parse_fleet(r_.require(root, "", "fleet"), sc);
    // The memory bound first with the levels the demand names (read leniently; the strict reading
    // follows): reading a density over a grid far over the bound would itself take seconds.
    {
      int levels = declared_levels(r_.require(root, "", "demand"));
      if (!sc.vehicles.empty()) levels = std::min(levels, static_cast<int>(sc.vehicles.size()));
      check_memory(sc, levels);
    }
    parse_demand(r_.require(root, "", "demand"), sc);
    check_memory(sc, sc.max_uavs());
    if (const Node* n = root.find("cost")) parse_cost(*n, sc);
    if (const Node* n = root.find("vehicle")) parse_vehicle(*n, sc);
    if (count_node_) draw_starts(*count_node_, sc);
    if (const Node* n = root.find("paths")) parse_paths(*n, sc);
    if (const Node* n = root.find("events")) parse_events(*n, sc);
    if (const Node* n = root.find("failures")) parse_failures(*n, sc);
    if (const Node* n = root.find("sensing")) parse_sensing(*n, sc);
    if (const Node* n = root.find("wind")) parse_wind(*n, sc);
    if (const Node* n = root.find("service_time")) sc.service_time = r_.non_negative(*n, "service_time");
    if (const Node* n = root.find("duration")) sc.duration = r_.positive(*n, "duration");
    return sc;
  }

 private:
  // A point in domain coordinates: N numbers (or N..3 where a z is allowed).
  Vec3 domain_point(const Node& node, const std::string& path, const Scenario& sc, bool must_be_free,
                    const char* what) const {
    Vec3 p = r_.vector(node, path, sc.domain.dims, sc.domain.dims);
    if (!sc.grid.contains(p)) r_.fail(node, path, fmt::format("{} lies outside the domain", what));
    if (must_be_free && !sc.is_free(p)) r_.fail(node, path, fmt::format("{} lies in a blocked cell (obstacle or map)", what));
    return p;
  }

  void parse_domain(const Node& node, Scenario& sc) {
    const std::string path = "domain";
    r_.keys(node, path, {"bounds", "cells", "altitude", "obstacles", "map"});
    domain_node_ = &node;
    Domain& d = sc.domain;
    const Node& bounds = r_.require(node, path, "bounds");
    r_.expect(bounds, Node::Kind::sequence, "domain.bounds");
    if (bounds.items.empty() || bounds.items.size() > 3)
      r_.fail(bounds, "domain.bounds", fmt::format("expected 1, 2 or 3 rows [min, max], found {}", bounds.items.size()));
    d.dims = static_cast<int>(bounds.items.size());
    for (int k = 0; k < d.dims; ++k) {
      const std::string row_path = Reader::index("domain.bounds", static_cast<std::size_t>(k));
      const Node& row = bounds.items[static_cast<std::size_t>(k)];
      Vec3 lohi = r_.vector(row, row_path, 2, 2);
      if (!(lohi[0] < lohi[1])) r_.fail(row, row_path, "min must be less than max");
      d.lo[static_cast<std::size_t>(k)] = lohi[0];
      d.hi[static_cast<std::size_t>(k)] = lohi[1];
    }
    std::optional<MovingAiMap> map;
    if (const Node* m = node.find("map")) {
      std::string rel = r_.string(*m, "domain.map");
      if (d.dims != 2) r_.fail(*m, "domain.map", "a Moving AI map needs a 2-D domain");
      d.map = base_ / rel;
      try {
        map = read_movingai_map(*d.map);
      } catch (const InputError& e) {
        r_.fail(*m, "domain.map", e.what());
      }
    }
    const Node* cells = node.find("cells");
    if (cells) {
      r_.expect(*cells, Node::Kind::sequence, "domain.cells");
      if (static_cast<int>(cells->items.size()) != d.dims)
        r_.fail(*cells, "domain.cells", fmt::format("expected {} counts (one per bounds row), found {}", d.dims, cells->items.size()));
      double total = 1;
      for (int k = 0; k < d.dims; ++k) {
        d.cells[static_cast<std::size_t>(k)] = static_cast<int>(
            r_.integer(cells->items[static_cast<std::size_t>(k)], Reader::index("domain.cells", static_cast<std::size_t>(k)), 1, kMaxCellsPerDim));
        total *= d.cells[static_cast<std::size_t>(k)];
      }
      if (total > kMaxCells) r_.fail(*cells, "domain.cells", fmt::format("{:.0f} cells is over the limit of {:.0f}", total, kMaxCells));
      cells_node_ = cells;
      if (map && (d.cells[0] != map->width || d.cells[1] != map->height))
        r_.fail(*cells, "domain.cells", fmt::format("the map is {} x {}; cells must match it or be left out", map->width, map->height));
    } else if (map) {
      d.cells = {map->width, map->height, 1};
    } else {
      r_.fail(node, path, "missing required key 'cells'");
    }
    if (const Node* a = node.find("altitude")) d.altitude = r_.positive(*a, "domain.altitude");
    if (const Node* obs = node.find("obstacles")) {
      r_.expect(*obs, Node::Kind::sequence, "domain.obstacles");
      for (std::size_t i = 0; i < obs->items.size(); ++i) {
        const std::string op = Reader::index("domain.obstacles", i);
        const Node& o = obs->items[i];
        r_.keys(o, op, {"min", "max"});
        Box box;
        box.min = r_.vector(r_.require(o, op, "min"), op + ".min", d.dims, d.dims);
        box.max = r_.vector(r_.require(o, op, "max"), op + ".max", d.dims, d.dims);
        for (int k = 0; k < d.dims; ++k)
          if (!(box.min[k] <= box.max[k])) r_.fail(o, op, "min must not exceed max in any dimension");
        d.obstacles.push_back(box);
      }
    }
    sc.grid = Grid(d.dims, d.lo, d.hi, d.cells);
    for (const Box& box : d.obstacles) sc.grid.block_box(box);
    if (map)
      for (int y = 0; y < map->height; ++y)
        for (int x = 0; x < map->width; ++x)
          if (!map->free(x, y)) sc.grid.set_blocked(sc.grid.index(x, y), true);
    if (sc.grid.free_count() == 0) r_.fail(node, path, "every cell of the domain is blocked");
  }

  // fleet.count's starts (scenario.md, normative): drawn from the seed in free cells, each at least one
  // separation from every start before it: a uniformly random free cell, then a uniform point in it,
  // redrawn while it is too close; when random draws keep failing (the domain is crowded), the free
  // points of a square lattice one separation apart, randomly shifted. Too many to fit even so is an error.
  void draw_starts(const Node& count, Scenario& sc) {
    // The k-th free cell in index order, from a count per block of 1024 cells: a list of every free cell
    // cost 8 bytes a cell (200 MB and seconds for the largest grids, a fuzzer's time-out).
    constexpr std::size_t kBlock = 1024;
    std::vector<std::size_t> free_before;  // free cells in the blocks before block b
    std::size_t free_total = 0;
    const auto& mask = sc.grid.blocked_mask();
    for (std::size_t b = 0; b < mask.size(); b += kBlock) {
      free_before.push_back(free_total);
      const auto end = mask.begin() + static_cast<std::ptrdiff_t>(std::min(mask.size(), b + kBlock));
      free_total += static_cast<std::size_t>(std::count(mask.begin() + static_cast<std::ptrdiff_t>(b), end, std::uint8_t{0}));
    }
    if (free_total == 0) r_.fail(count, "fleet.count", "the domain has no free cell to start in");
    auto kth_free = [&](std::size_t k) {
      const std::size_t b = static_cast<std::size_t>(std::upper_bound(free_before.begin(), free_before.end(), k) - free_before.begin()) - 1;
      std::size_t left = k - free_before[b];
      for (std::size_t j = b * kBlock;; ++j)
        if (!sc.grid.blocked(j) && left-- == 0) return j;
    };
    Rng rng = Rng(sc.seed).split(0x5741525453ull);  // "STARTS"
    const double separation = sc.vehicle.separation;
    std::vector<Vec3> placed;
    auto fits = [&](const Vec3& p) {
      if (!sc.is_free(p)) return false;
      for (const Vec3& q : placed)
        if ((p - q).norm() < separation) return false;
      return true;
    };
    // Random draws first; where the domain is too crowded for them (random sequential placement jams
    // at about half the densest packing), the lattice below.
    bool random_ok = true;
    for (auto& v : sc.vehicles) {
      bool done = false;
      for (int attempt = 0; attempt < 200 && !done; ++attempt) {
        const std::size_t cell = kth_free(rng.below(free_total));
        Vec3 c = sc.grid.centre(cell);
        for (int d = 0; d < sc.domain.dims; ++d) c[d] += (rng.uniform() - 0.5) * sc.grid.cell_size(d);
        if (fits(c)) {
          v.start = c;
          done = true;
        }
      }
      if (!done) {
        random_ok = false;
        break;
      }
      placed.push_back(v.start);
    }
    if (random_ok) return;
    // A square lattice one separation apart, shifted by a random offset (the best of 16 draws): every
    // pair of its points keeps the separation; its free points, in a random order, are the starts.
    std::vector<Vec3> best;
    const double pitch = separation * (1.0 + 1e-9);  // never a hair below the separation after rounding
    for (int draw = 0; draw < 16 && best.size() < sc.vehicles.size(); ++draw) {
      std::array<double, 3> offset{0, 0, 0};
      std::array<int, 3> count_per{1, 1, 1};
      for (int d = 0; d < sc.domain.dims; ++d) {
        const auto k = static_cast<std::size_t>(d);
        offset[k] = sc.grid.lo()[k] + rng.uniform() * (sc.grid.hi()[k] - sc.grid.lo()[k] >= pitch ? pitch : 0.0);
        count_per[k] = std::max(0, static_cast<int>(std::floor((sc.grid.hi()[k] - offset[k]) / pitch)) + 1);
      }
      std::vector<Vec3> lattice;
      for (int a = 0; a < count_per[0]; ++a)
        for (int b = 0; b < count_per[1]; ++b)
          for (int c = 0; c < count_per[2]; ++c) {
            Vec3 p = Vec3::Zero();
            const int index[3] = {a, b, c};
            for (int d = 0; d < sc.domain.dims; ++d) p[d] = offset[static_cast<std::size_t>(d)] + index[d] * pitch;
            if (sc.grid.contains(p) && sc.is_free(p)) lattice.push_back(p);
          }
      if (lattice.size() > best.size()) best = std::move(lattice);
    }
    if (best.size() < sc.vehicles.size())
      r_.fail(count, "fleet.count",
              fmt::format("{} vehicles do not fit in the free part of the domain {} m apart (vehicle.separation); "
                          "at most {} were placed",
                          sc.vehicles.size(), separation, std::max(best.size(), placed.size())));
    for (std::size_t k = best.size(); k > 1; --k) std::swap(best[k - 1], best[rng.below(k)]);
    for (std::size_t k = 0; k < sc.vehicles.size(); ++k) sc.vehicles[k].start = best[k];
  }

  void parse_fleet(const Node& node, Scenario& sc) {
    r_.keys(node, "fleet", {"vehicles", "count"});
    const Node* list = node.find("vehicles");
    const Node* count = node.find("count");
    if ((list != nullptr) == (count != nullptr)) r_.fail(node, "fleet", "give exactly one of 'vehicles' or 'count'");
    if (count) {
      // The starts are drawn once the vehicle block (its separation) is known: draw_starts().
      const long n = r_.integer(*count, "fleet.count", 1, kMaxVehicles);
      for (long i = 0; i < n; ++i) {
        VehicleSpec v;
        v.id = fmt::format("uav{}", i + 1);
        sc.vehicles.push_back(v);
      }
      count_node_ = count;
      return;
    }
    r_.expect(*list, Node::Kind::sequence, "fleet.vehicles");
    if (list->items.empty()) r_.fail(*list, "fleet.vehicles", "the fleet needs at least one vehicle");
    if (static_cast<long>(list->items.size()) > kMaxVehicles) r_.fail(*list, "fleet.vehicles", "too many vehicles");
    std::set<std::string> ids;
    for (std::size_t i = 0; i < list->items.size(); ++i) {
      const std::string vp = Reader::index("fleet.vehicles", i);
      const Node& vn = list->items[i];
      r_.keys(vn, vp, {"id", "start", "speed"});
      VehicleSpec v;
      const Node& idn = r_.require(vn, vp, "id");
      v.id = r_.string(idn, vp + ".id");
      if (!ids.insert(v.id).second) r_.fail(idn, vp + ".id", fmt::format("duplicate vehicle id '{}'", v.id));
      v.start = domain_point(r_.require(vn, vp, "start"), vp + ".start", sc, true, "the start");
      if (const Node* s = vn.find("speed")) v.speed = r_.positive(*s, vp + ".speed");
      sc.vehicles.push_back(v);
    }
  }

  Density parse_density(const Node& node, const std::string& path, const Scenario& sc) {
    Density density;
    if (node.kind == Node::Kind::scalar) {
      if (node.value != "uniform") r_.fail(node, path, fmt::format("'{}' is not a density: use 'uniform' or 'gaussians:'", node.value));
      return density;
    }
    r_.keys(node, path, {"gaussians"});
    const Node& list = r_.require(node, path, "gaussians");
    const std::string gp = path + ".gaussians";
    r_.expect(list, Node::Kind::sequence, gp);
    if (list.items.empty()) r_.fail(list, gp, "needs at least one gaussian");
    density.uniform = false;
    for (std::size_t i = 0; i < list.items.size(); ++i) {
      const std::string ep = Reader::index(gp, i);
      const Node& g = list.items[i];
      r_.keys(g, ep, {"mean", "sigma", "weight"});
      Gaussian gauss;
      gauss.mean = r_.vector(r_.require(g, ep, "mean"), ep + ".mean", sc.domain.dims, sc.domain.dims);
      const Node& sn = r_.require(g, ep, "sigma");
      gauss.sigma = r_.vector(sn, ep + ".sigma", sc.domain.dims, sc.domain.dims);
      for (int d = 0; d < sc.domain.dims; ++d)
        if (!(gauss.sigma[d] > 0)) r_.fail(sn.items[static_cast<std::size_t>(d)], Reader::index(ep + ".sigma", static_cast<std::size_t>(d)), "sigma must be > 0");
      if (const Node* w = g.find("weight")) gauss.weight = r_.positive(*w, ep + ".weight");
      density.gaussians.push_back(gauss);
    }
    return density;
  }

  void parse_demand(const Node& node, Scenario& sc) {
    r_.expect(node, Node::Kind::sequence, "demand");
    if (node.items.empty()) r_.fail(node, "demand", "needs at least one entry");
    std::set<int> levels;
    double total_rate = 0;
    for (std::size_t i = 0; i < node.items.size(); ++i) {
      const std::string dp = Reader::index("demand", i);
      const Node& e = node.items[i];
      r_.keys(e, dp, {"uavs", "rate", "density"});
      DemandEntry entry;
      const Node& un = r_.require(e, dp, "uavs");
      entry.uavs = static_cast<int>(r_.integer(un, dp + ".uavs", 1, kMaxVehicles));
      if (entry.uavs > static_cast<int>(sc.vehicles.size()))
        r_.fail(un, dp + ".uavs", fmt::format("events needing {} UAVs, but the fleet has only {}", entry.uavs, sc.vehicles.size()));
      if (!levels.insert(entry.uavs).second) r_.fail(un, dp + ".uavs", fmt::format("a second entry for uavs: {}", entry.uavs));
      entry.rate = r_.non_negative(r_.require(e, dp, "rate"), dp + ".rate");
      total_rate += entry.rate;
      const Node& dn = r_.require(e, dp, "density");
      entry.density = parse_density(dn, dp + ".density", sc);
      // Some free cell must carry density; the first one found settles it (a uniform density at once,
      // where summing a grid of millions of cells took seconds: a fuzzer's time-out).
      bool carries = false;
      for (std::size_t j = 0; j < sc.grid.size() && !carries; ++j)
        carries = !sc.grid.blocked(j) && entry.density.at(sc.grid.centre(j), sc.domain.dims) > 0;
      if (!carries) r_.fail(dn, dp + ".density", "the density is zero on every free cell of the grid");
      sc.demand.push_back(entry);
    }
    if (!(total_rate > 0)) r_.fail(node, "demand", "the total rate must be > 0");
  }

  void parse_cost(const Node& node, Scenario& sc) {
    r_.keys(node, "cost", {"kind", "distance"});
    if (!node.find("distance")) r_.require(node, "cost", "kind");
    if (const Node* k = node.find("kind")) {
      std::string kind = r_.string(*k, "cost.kind");
      if (kind == "squared") sc.cost = CostKind::squared;
      else if (kind == "travel_time") sc.cost = CostKind::travel_time;
      else r_.fail(*k, "cost.kind", fmt::format("'{}' is not a cost kind (squared, travel_time)", kind));
    }
    if (const Node* d = node.find("distance")) {
      std::string distance = r_.string(*d, "cost.distance");
      if (distance == "euclidean") sc.distance = DistanceKind::euclidean;
      else if (distance == "geodesic") sc.distance = DistanceKind::geodesic;
      else r_.fail(*d, "cost.distance", fmt::format("'{}' is not a distance (euclidean, geodesic)", distance));
      if (sc.distance == DistanceKind::geodesic && sc.domain.dims != 2)
        r_.fail(*d, "cost.distance", fmt::format("geodesic needs a 2-D domain (this one has {} dimensions)", sc.domain.dims));
    }
  }

  void parse_vehicle(const Node& node, Scenario& sc) {
    const std::string p = "vehicle";
    r_.keys(node, p, {"model", "layout", "separation", "max_speed", "min_speed", "curvature_gain", "switch_distance", "arrival_radius"});
    VehicleConfig& v = sc.vehicle;
    if (const Node* n = node.find("model")) {
      v.model = r_.string(*n, "vehicle.model");
      if (v.model != "crazyflie2") r_.fail(*n, "vehicle.model", fmt::format("unknown model '{}' (built in: crazyflie2)", v.model));
    }
    if (const Node* n = node.find("layout")) {
      std::string layout = r_.string(*n, "vehicle.layout");
      if (layout == "x") v.layout = RotorLayout::x;
      else if (layout == "plus") v.layout = RotorLayout::plus;
      else r_.fail(*n, "vehicle.layout", fmt::format("'{}' is not a layout (x, plus)", layout));
    }
    if (const Node* n = node.find("separation")) v.separation = r_.positive(*n, "vehicle.separation");
    if (const Node* n = node.find("max_speed")) v.max_speed = r_.number_in(*n, "vehicle.max_speed", 1e-6, 20.0, "in (0, 20] m/s");
    if (const Node* n = node.find("min_speed")) v.min_speed = r_.positive(*n, "vehicle.min_speed");
    if (v.min_speed > v.max_speed) r_.fail(node.find("min_speed") ? *node.find("min_speed") : node, "vehicle.min_speed", "min_speed must not exceed max_speed");
    if (const Node* n = node.find("curvature_gain")) v.curvature_gain = r_.non_negative(*n, "vehicle.curvature_gain");
    if (const Node* n = node.find("switch_distance")) v.switch_distance = r_.non_negative(*n, "vehicle.switch_distance");
    if (const Node* n = node.find("arrival_radius")) v.arrival_radius = r_.positive(*n, "vehicle.arrival_radius");
  }

  void parse_paths(const Node& node, Scenario& sc) {
    r_.expect(node, Node::Kind::sequence, "paths");
    std::set<std::string> seen;
    for (std::size_t i = 0; i < node.items.size(); ++i) {
      const std::string pp = Reader::index("paths", i);
      const Node& pn = node.items[i];
      r_.keys(pn, pp, {"vehicle", "lissajous", "waypoints", "reverse", "start", "laps"});
      PathSpec path;
      const Node& vn = r_.require(pn, pp, "vehicle");
      path.vehicle = r_.string(vn, pp + ".vehicle");
      if (sc.vehicle_index(path.vehicle) < 0) r_.fail(vn, pp + ".vehicle", fmt::format("no vehicle '{}' in the fleet", path.vehicle));
      if (!seen.insert(path.vehicle).second) r_.fail(vn, pp + ".vehicle", fmt::format("vehicle '{}' already has a path", path.vehicle));
      const Node* ln = pn.find("lissajous");
      const Node* wn = pn.find("waypoints");
      if ((ln != nullptr) == (wn != nullptr)) r_.fail(pn, pp, "give exactly one of 'lissajous' or 'waypoints'");
      if (const Node* n = pn.find("reverse")) path.reverse = r_.boolean(*n, pp + ".reverse");
      if (const Node* n = pn.find("start")) {
        path.start = r_.number(*n, pp + ".start");
        if (!(path.start >= 0 && path.start < 1)) r_.fail(*n, pp + ".start", "must be a fraction in [0, 1)");
        if (wn && path.start != 0) r_.fail(*n, pp + ".start", "applies to closed (lissajous) paths only");
      }
      if (const Node* n = pn.find("laps")) {
        path.laps = static_cast<int>(r_.integer(*n, pp + ".laps", 1, 1000));
        if (wn && path.laps != 1) r_.fail(*n, pp + ".laps", "an open waypoint path is flown once");
      }
      const double altitude = sc.domain.altitude;
      if (ln) {
        const std::string lp = pp + ".lissajous";
        r_.keys(*ln, lp, {"center", "amplitude", "frequency", "phase", "points"});
        Lissajous l;
        l.center = r_.vector(r_.require(*ln, lp, "center"), lp + ".center", 3, 3);
        l.amplitude = r_.vector(r_.require(*ln, lp, "amplitude"), lp + ".amplitude", 3, 3);
        l.frequency = r_.vector(r_.require(*ln, lp, "frequency"), lp + ".frequency", 3, 3);
        if (const Node* n = ln->find("phase")) l.phase = r_.vector(*n, lp + ".phase", 3, 3);
        if (const Node* n = ln->find("points")) l.points = static_cast<int>(r_.integer(*n, lp + ".points", 3, 1000000));
        path.lissajous = l;
        path.closed = true;
        std::vector<Vec3> samples;
        for (int k = 0; k < l.points; ++k) {
          const double s = 2.0 * kPi * k / l.points;
          Vec3 p;
          for (int d = 0; d < 3; ++d) p[d] = l.center[d] + l.amplitude[d] * std::sin(l.frequency[d] * s + l.phase[d]);
          if (sc.domain.dims <= 2 && l.amplitude[2] == 0) p[2] = altitude;
          samples.push_back(p);
        }
        check_path_points(*ln, lp, samples, sc);
        path.polyline = flight_order_closed(samples, path.reverse, path.start);
        if (path_length(path.polyline, true) <= 0) r_.fail(*ln, lp, "the curve has zero length");
      } else {
        const std::string wp = pp + ".waypoints";
        r_.expect(*wn, Node::Kind::sequence, wp);
        if (wn->items.size() < 2) r_.fail(*wn, wp, "needs at least two waypoints");
        for (std::size_t k = 0; k < wn->items.size(); ++k) {
          Vec3 p = r_.vector(wn->items[k], Reader::index(wp, k), std::min(sc.domain.dims, 2), 3);
          if (sc.domain.dims <= 2 && wn->items[k].items.size() < 3) p[2] = altitude;
          path.waypoints.push_back(p);
        }
        check_path_points(*wn, wp, path.waypoints, sc);
        path.polyline = path.waypoints;
        if (path.reverse) std::reverse(path.polyline.begin(), path.polyline.end());
        if (path_length(path.polyline, false) <= 0) r_.fail(*wn, wp, "the path has zero length");
      }
      sc.paths.push_back(std::move(path));
    }
  }

  void check_path_points(const Node& node, const std::string& path, const std::vector<Vec3>& points, const Scenario& sc) const {
    for (std::size_t k = 0; k < points.size(); ++k)
      if (!sc.grid.contains(points[k]))
        r_.fail(node, path, fmt::format("point {} ({:.3f}, {:.3f}, {:.3f}) lies outside the domain", k, points[k][0], points[k][1], points[k][2]));
  }

  static double path_length(const std::vector<Vec3>& pts, bool closed) {
    double len = 0;
    for (std::size_t k = 1; k < pts.size(); ++k) len += (pts[k] - pts[k - 1]).norm();
    if (closed && pts.size() > 1) len += (pts.front() - pts.back()).norm();
    return len;
  }

  // The closed polyline re-ordered so that it starts at fraction `start` of its length (measured in the
  // sampled direction) and runs backwards when `reverse`.
  static std::vector<Vec3> flight_order_closed(const std::vector<Vec3>& samples, bool reverse, double start) {
    const std::size_t n = samples.size();
    std::vector<Vec3> out;
    const double total = path_length(samples, true);
    double target = start * total, run = 0;
    std::size_t seg = 0;
    Vec3 first = samples[0];
    for (; seg < n; ++seg) {
      const Vec3& a = samples[seg];
      const Vec3& b = samples[(seg + 1) % n];
      const double len = (b - a).norm();
      if (run + len > target || seg == n - 1) {
        const double t = len > 0 ? std::clamp((target - run) / len, 0.0, 1.0) : 0.0;
        first = a + t * (b - a);
        break;
      }
      run += len;
    }
    // Forward order from the start point: first, samples[seg+1], ..., samples[seg] (wrapping).
    std::vector<Vec3> forward;
    forward.push_back(first);
    for (std::size_t k = 1; k <= n; ++k) {
      const Vec3& p = samples[(seg + k) % n];
      if ((p - forward.back()).norm() > 1e-12 && !(k == n && (p - first).norm() <= 1e-12)) forward.push_back(p);
    }
    if (!reverse) return forward;
    out.push_back(forward[0]);
    for (std::size_t k = forward.size() - 1; k >= 1; --k) out.push_back(forward[k]);
    return out;
  }

  void parse_events(const Node& node, Scenario& sc) {
    r_.keys(node, "events", {"scripted", "poisson"});
    if (const Node* s = node.find("scripted")) {
      r_.expect(*s, Node::Kind::sequence, "events.scripted");
      for (std::size_t i = 0; i < s->items.size(); ++i) {
        const std::string ep = Reader::index("events.scripted", i);
        const Node& en = s->items[i];
        r_.keys(en, ep, {"time", "position", "uavs"});
        ScriptedEvent ev;
        ev.time = r_.non_negative(r_.require(en, ep, "time"), ep + ".time");
        ev.position = domain_point(r_.require(en, ep, "position"), ep + ".position", sc, true, "the event");
        if (const Node* u = en.find("uavs")) {
          ev.uavs = static_cast<int>(r_.integer(*u, ep + ".uavs", 1, kMaxVehicles));
          if (ev.uavs > static_cast<int>(sc.vehicles.size()))
            r_.fail(*u, ep + ".uavs", fmt::format("the event needs {} UAVs, but the fleet has only {}", ev.uavs, sc.vehicles.size()));
        }
        sc.scripted_events.push_back(ev);
      }
      std::stable_sort(sc.scripted_events.begin(), sc.scripted_events.end(),
                       [](const ScriptedEvent& a, const ScriptedEvent& b) { return a.time < b.time; });
    }
    if (const Node* p = node.find("poisson")) {
      r_.keys(*p, "events.poisson", {"until"});
      sc.poisson_until = r_.positive(r_.require(*p, "events.poisson", "until"), "events.poisson.until");
    }
  }

  void parse_failures(const Node& node, Scenario& sc) {
    r_.expect(node, Node::Kind::sequence, "failures");
    for (std::size_t i = 0; i < node.items.size(); ++i) {
      const std::string fp = Reader::index("failures", i);
      const Node& fn = node.items[i];
      r_.keys(fn, fp, {"vehicle", "time", "kind", "duration", "rotor", "efficiency"});
      Failure f;
      const Node& vn = r_.require(fn, fp, "vehicle");
      f.vehicle = r_.string(vn, fp + ".vehicle");
      if (sc.vehicle_index(f.vehicle) < 0) r_.fail(vn, fp + ".vehicle", fmt::format("no vehicle '{}' in the fleet", f.vehicle));
      for (const Failure& other : sc.failures)
        if (other.vehicle == f.vehicle) r_.fail(vn, fp + ".vehicle", fmt::format("vehicle '{}' already fails earlier in the list", f.vehicle));
      f.time = r_.non_negative(r_.require(fn, fp, "time"), fp + ".time");
      if (const Node* k = fn.find("kind")) {
        const std::string kind = r_.string(*k, fp + ".kind");
        if (kind == "land") f.kind = FailureKind::land;
        else if (kind == "link") f.kind = FailureKind::link;
        else if (kind == "rotor") f.kind = FailureKind::rotor;
        else r_.fail(*k, fp + ".kind", fmt::format("'{}' is not one of land, link, rotor", kind));
      }
      auto only_for = [&](const char* key, FailureKind kind, const char* kind_name) -> const Node* {
        const Node* n = fn.find(key);
        if (n && f.kind != kind) r_.fail(*n, fp + "." + key, fmt::format("only a failure of kind {} takes it", kind_name));
        return n;
      };
      if (const Node* n = only_for("duration", FailureKind::link, "link")) f.duration = r_.positive(*n, fp + ".duration");
      if (const Node* n = only_for("rotor", FailureKind::rotor, "rotor")) f.rotor = static_cast<int>(r_.integer(*n, fp + ".rotor", 1, 4));
      if (const Node* n = only_for("efficiency", FailureKind::rotor, "rotor"))
        f.efficiency = r_.number_in(*n, fp + ".efficiency", 0.0, 0.999, "in [0, 1) (1 would be no fault)");
      sc.failures.push_back(f);
    }
  }

  // A grid the program could not keep: refused with the estimate and the bound (kMemoryBound).
  // The largest `uavs` of the demand entries that give one as a plain integer (at least 1).
  static int declared_levels(const Node& demand) {
    int levels = 1;
    for (const Node& e : demand.items) {
      const Node* u = e.find("uavs");
      if (!u || u->kind != Node::Kind::scalar || u->quoted || u->value.empty() || u->value.size() > 6) continue;
      if (u->value.find_first_not_of("0123456789") != std::string::npos) continue;
      levels = std::max(levels, std::stoi(u->value));
    }
    return levels;
  }

  void check_memory(const Scenario& sc, int levels) const {
    const double cells = static_cast<double>(sc.grid.size());
    const double bytes = cells * (kBytesPerCellBase + kBytesPerCellPerLevel * levels);
    if (bytes <= kMemoryBound || !domain_node_) return;
    r_.fail(cells_node_ ? *cells_node_ : *domain_node_, cells_node_ ? "domain.cells" : "domain",
            fmt::format("{:.0f} cells with {} demand levels need about {:.1f} GiB for a mission ({:.0f} + {:.0f} M bytes "
                        "per cell), over the {:.0f} GiB this program is bounded to; use fewer cells",
                        cells, levels, bytes / (1024.0 * 1024 * 1024), kBytesPerCellBase, kBytesPerCellPerLevel,
                        kMemoryBound / (1024.0 * 1024 * 1024)));
  }

  // scenario.md, "Faults". The bounds keep the models meaningful: a noise or a wind beyond them is not a
  // fault a quadcopter of this size flies in.
  void parse_sensing(const Node& node, Scenario& sc) {
    r_.keys(node, "sensing", {"position_noise", "velocity_noise", "dropout", "dropout_burst", "latency"});
    SensingConfig& c = sc.sensing;
    if (const Node* n = node.find("position_noise")) c.position_noise = r_.number_in(*n, "sensing.position_noise", 0.0, 1.0, "in [0, 1] m");
    if (const Node* n = node.find("velocity_noise")) c.velocity_noise = r_.number_in(*n, "sensing.velocity_noise", 0.0, 5.0, "in [0, 5] m/s");
    if (const Node* n = node.find("dropout")) c.dropout = r_.number_in(*n, "sensing.dropout", 0.0, 0.99, "in [0, 0.99] (a probability; 1 would lose every measurement)");
    if (const Node* n = node.find("dropout_burst")) c.dropout_burst = r_.number_in(*n, "sensing.dropout_burst", 0.0, 10.0, "in [0, 10] s");
    if (const Node* n = node.find("latency")) c.latency = r_.number_in(*n, "sensing.latency", 0.0, 1.0, "in [0, 1] s");
  }

  void parse_wind(const Node& node, Scenario& sc) {
    r_.keys(node, "wind", {"mean", "turbulence", "gusts"});
    WindConfig& c = sc.wind;
    auto air = [&](const Node& n, const std::string& path) {
      const Vec3 v = r_.vector(n, path, 2, 3);
      if (v.norm() > 20.0) r_.fail(n, path, fmt::format("{:.3g} m/s is beyond the 20 m/s this model is for", v.norm()));
      return v;
    };
    if (const Node* n = node.find("mean")) c.mean = air(*n, "wind.mean");
    if (const Node* n = node.find("turbulence")) {
      const std::string t = r_.string(*n, "wind.turbulence");
      if (t == "none") c.turbulence = Turbulence::none;
      else if (t == "light") c.turbulence = Turbulence::light;
      else if (t == "moderate") c.turbulence = Turbulence::moderate;
      else if (t == "severe") c.turbulence = Turbulence::severe;
      else r_.fail(*n, "wind.turbulence", fmt::format("'{}' is not one of none, light, moderate, severe", t));
    }
    if (const Node* n = node.find("gusts")) {
      r_.expect(*n, Node::Kind::sequence, "wind.gusts");
      for (std::size_t i = 0; i < n->items.size(); ++i) {
        const std::string gp = Reader::index("wind.gusts", i);
        const Node& g = n->items[i];
        r_.keys(g, gp, {"time", "direction", "speed", "duration"});
        Gust gust;
        gust.time = r_.non_negative(r_.require(g, gp, "time"), gp + ".time");
        const Node& dn = r_.require(g, gp, "direction");
        const Vec3 d = r_.vector(dn, gp + ".direction", 2, 3);
        if (!(d.norm() > 1e-9)) r_.fail(dn, gp + ".direction", "must not be the zero vector");
        gust.direction = d / d.norm();
        gust.speed = r_.number_in(r_.require(g, gp, "speed"), gp + ".speed", 0.0, 20.0, "in [0, 20] m/s");
        gust.duration = r_.positive(r_.require(g, gp, "duration"), gp + ".duration");
        c.gusts.push_back(gust);
      }
    }
  }

  Reader r_;
  const Node* count_node_ = nullptr;  // fleet.count, when the starts are drawn
  const Node* cells_node_ = nullptr;   // domain.cells
  const Node* domain_node_ = nullptr;  // domain
  const std::string& file_;
  std::filesystem::path base_;
};

}  // namespace

Scenario parse_scenario(std::string_view text, const std::string& display_name, const std::filesystem::path& base_dir) {
  return parse_scenario_tree(yaml::parse(text, display_name), display_name, base_dir);
}

Scenario parse_scenario_tree(const yaml::Node& root, const std::string& display_name, const std::filesystem::path& base_dir) {
  if (root.kind != yaml::Node::Kind::map)
    throw ScenarioError(fmt::format("{}:{}:{}: (top): a scenario is a map of keys (version, domain, demand, fleet, ...)",
                                 display_name, root.line, root.column));
  return ScenarioParser(display_name, base_dir).parse(root);
}

std::string read_scenario_text(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw ScenarioError(fmt::format("{}: is a directory, not a scenario file", name));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError(fmt::format("{}: cannot open scenario file", name));
  std::string text;
  char buffer[65536];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > yaml::max_input_bytes)
      throw ScenarioError(fmt::format("{}: file is over the 1 MiB limit", name));
  }
  return text;
}

Scenario load_scenario(const std::filesystem::path& file) {
  return parse_scenario(read_scenario_text(file), file.string(), file.parent_path());
}

}  // namespace ef
