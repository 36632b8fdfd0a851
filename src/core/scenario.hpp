// The scenario file, version 1 (../shared/spec/scenario.md): the validated, in-memory form.
// Every command reads a Scenario through scenario/load_scenario.hpp; nothing else parses YAML.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/grid.hpp"
#include "core/faults.hpp"
#include "core/vec.hpp"

namespace ef {

struct Gaussian {
  Vec3 mean = Vec3::Zero();
  Vec3 sigma = Vec3::Ones();
  double weight = 1.0;
};

// An (unnormalised) event density over the domain: uniform, or a Gaussian mixture.
struct Density {
  bool uniform = true;
  std::vector<Gaussian> gaussians;
  // The normative weight w at point p: 1 if uniform, else sum weight * exp(-1/2 sum_d ((p_d - mean_d)/sigma_d)^2),
  // summing over the first `dims` coordinates.
  double at(const Vec3& p, int dims) const;
};

// One demand entry: events that need `uavs` UAVs, arriving at `rate` per second, with `density`.
struct DemandEntry {
  int uavs = 1;
  double rate = 0.0;
  Density density;
};

enum class CostKind { squared, travel_time };
// The distance x in f_i(x): straight lines, or shortest paths around the obstacles (scenario.md,
// "Geodesic distance").
enum class DistanceKind { euclidean, geodesic };
enum class RotorLayout { x, plus };

struct VehicleSpec {
  std::string id;
  Vec3 start = Vec3::Zero();  // domain coordinates (first N components)
  double speed = 1.0;         // used by cost travel_time
};

// The `vehicle:` block: one model for the whole fleet.
struct VehicleConfig {
  std::string model = "crazyflie2";
  RotorLayout layout = RotorLayout::x;
  double separation = 0.5;
  double max_speed = 1.0;
  double min_speed = 0.3;
  double curvature_gain = 0.15;
  double switch_distance = 0.1;
  double arrival_radius = 0.1;
};

struct Lissajous {
  Vec3 center = Vec3::Zero();
  Vec3 amplitude = Vec3::Zero();
  Vec3 frequency = Vec3::Zero();
  Vec3 phase = Vec3::Zero();
  int points = 200;
};

// A fixed reference path for `track`.
struct PathSpec {
  std::string vehicle;
  std::optional<Lissajous> lissajous;  // closed curve, if given
  std::vector<Vec3> waypoints;         // open polyline, if given (3-D points)
  bool reverse = false;
  double start = 0.0;  // fraction of a closed path's length
  int laps = 1;
  // The reference polyline in 3-D space, in FLIGHT ORDER: `reverse` and `start` are already applied,
  // so polyline[0] is where the vehicle starts. Closed paths (Lissajous) join the last point to the
  // first (the first point is not repeated at the end); the vehicle flies `laps` turns of it. Open paths
  // (waypoints) are flown once, first to last. In 2-D domains a Lissajous with zero z amplitude and
  // 2-D waypoints fly at domain.altitude.
  std::vector<Vec3> polyline;
  bool closed = false;
};

struct ScriptedEvent {
  double time = 0.0;
  Vec3 position = Vec3::Zero();
  int uavs = 1;
};

// A fault injected into one vehicle (scenario.md, "Faults": `failures`).
enum class FailureKind : std::uint8_t {
  land,   // the vehicle lands where it is and takes no work (the default)
  link,   // its set-points stop arriving for `duration` s (for ever without one): its supervisor's
          // watchdog holds it after 0.5 s and lands it after 2 s
  rotor   // rotor `rotor` keeps `efficiency` of its thrust from then on (0: lost): a tumble the
          // supervisor cuts, or a vehicle it flags degraded
};
struct Failure {
  std::string vehicle;
  double time = 0.0;
  FailureKind kind = FailureKind::land;
  std::optional<double> duration;  // link only
  int rotor = 1;                   // rotor only: 1..4, in the layout's numbering
  double efficiency = 0.0;         // rotor only: in [0, 1)
};

struct Domain {
  int dims = 2;
  std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
  std::array<int, 3> cells{1, 1, 1};
  double altitude = 1.0;
  std::vector<Box> obstacles;
  std::optional<std::filesystem::path> map;  // resolved against the scenario's folder
};

struct Scenario {
  std::string source;  // the file name as the user gave it (for messages)
  int version = 1;
  std::string name;
  std::uint64_t seed = 1;
  Domain domain;
  Grid grid;  // the discretised domain with every blocked cell marked
  std::vector<DemandEntry> demand;
  CostKind cost = CostKind::squared;
  DistanceKind distance = DistanceKind::euclidean;
  std::vector<VehicleSpec> vehicles;
  VehicleConfig vehicle;
  std::vector<PathSpec> paths;
  std::vector<ScriptedEvent> scripted_events;
  std::optional<double> poisson_until;
  std::vector<Failure> failures;
  SensingConfig sensing;
  WindConfig wind;
  double service_time = 0.0;
  std::optional<double> duration;

  // M: the largest `uavs` among the demand entries.
  int max_uavs() const;
  // True when p lies in the domain and not in a blocked cell.
  bool is_free(const Vec3& p) const;
  // Index of the vehicle with this id, or -1.
  int vehicle_index(std::string_view id) const;
};

}  // namespace ef
