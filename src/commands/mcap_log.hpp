// `eventfleet run --mcap FILE` (docs/mcap.md): records a running sim::Mission into an MCAP file
// (https://mcap.dev/spec, written by io/mcap/mcap_writer.hpp) for Foxglove. Every channel is JSON
// (message encoding "json") with a JSON Schema (schema encoding "jsonschema"):
//   /<id>/pose    foxglove.PoseInFrame, one channel per vehicle, every record() (50 Hz)
//   /goals        eventfleet.Goals: every vehicle's goal, status and event, when any of them changes
//   /events       eventfleet.Event: an event when it appears and whenever its state changes
//   /assignments  eventfleet.Assignment: the vehicles on an event, whenever they change
//   /regions      foxglove.SceneUpdate: the responsibility regions Z^1 as boxes, when they change
//   /scene        foxglove.SceneUpdate: the open events and the goals as markers, when they change
// log_time = publish_time = the simulated time in nanoseconds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>

#include "io/mcap/mcap_writer.hpp"
#include "sim/mission.hpp"

namespace ef::commands {

class McapLog {
 public:
  static constexpr double kPosePeriod = 0.02;    // s: call record() this often (50 Hz)
  static constexpr int kRegionsEvery = 5;        // records: the regions are looked at 10 Hz (the Group System's rate)

  // Opens the file (io::mcap::McapError when it cannot be written) and writes the channels of the
  // mission's fleet. Nothing is recorded yet.
  McapLog(const std::filesystem::path& path, const sim::Mission& mission,
          io::mcap::Compression compression = io::mcap::Compression::zstd,
          std::size_t chunk_size = io::mcap::McapWriter::kDefaultChunkSize);
  ~McapLog();  // without close(): no file is left
  McapLog(const McapLog&) = delete;
  McapLog& operator=(const McapLog&) = delete;

  // Records the mission as it is now: the poses, and whatever changed since the last call.
  void record(const sim::Mission& mission);
  // Finishes the file (its summary and index) and moves it into place.
  void close();

  std::uint64_t messages() const;
  std::uint64_t bytes() const;
  double seconds() const;  // wall time spent in record() and close()

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ef::commands
