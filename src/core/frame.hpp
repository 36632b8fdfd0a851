// Domain coordinates (the coverage problem's first N components) and flight coordinates (3-D, z up):
// in 1-D and 2-D domains the UAVs fly at domain.altitude.
#pragma once

#include "core/scenario.hpp"
#include "core/vec.hpp"

namespace ef {

struct FlightFrame {
  int dims = 2;           // the domain's dimensions
  double altitude = 1.0;  // flight height in 1-D and 2-D domains (m)
};

inline FlightFrame flight_frame(const Domain& domain) { return {domain.dims, domain.altitude}; }

inline Vec3 to_flight(const FlightFrame& frame, const Vec3& domain_point) {
  Vec3 q = domain_point;
  if (frame.dims < 3) q[2] = frame.altitude;
  if (frame.dims < 2) q[1] = 0.0;
  return q;
}

inline Vec3 to_domain(const FlightFrame& frame, const Vec3& flight_point) {
  Vec3 q = Vec3::Zero();
  for (int d = 0; d < frame.dims; ++d) q[d] = flight_point[d];
  return q;
}

inline Vec3 to_flight(const Scenario& scenario, const Vec3& p) { return to_flight(flight_frame(scenario.domain), p); }
inline Vec3 to_domain(const Scenario& scenario, const Vec3& p) { return to_domain(flight_frame(scenario.domain), p); }

}  // namespace ef
