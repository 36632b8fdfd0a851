// The figures of `eventfleet track` (the paper's Figs. 10 and 11): reference path against flown
// trajectory, and cross-track error over time, each as PNG and SVG.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/vec.hpp"

namespace ef::io {

// What the figures draw: per vehicle its reference and cross-track error per sample, and the flown
// positions, positions[sample][vehicle], at the sample times.
struct TrackFigureVehicle {
  std::string id;
  std::vector<Vec3> reference;
  bool closed = false;  // the reference's last point joins its first
  std::vector<double> cross_track;
  double max_cross_track = 0.0;
};
struct TrackFigureData {
  std::vector<TrackFigureVehicle> vehicles;
  std::vector<double> times;
  std::vector<std::vector<Vec3>> positions;
};

// Writes DIR/track_paths.{png,svg} and DIR/track_cross_track.{png,svg} (each through a temporary file
// renamed into place).
void write_track_figures(const TrackFigureData& result, const std::filesystem::path& dir);

}  // namespace ef::io
