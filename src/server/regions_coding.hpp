// The responsibility regions for the page, coded incrementally (issue 14): the whole map slice,
// run-length coded per level, for a client that has none; otherwise the runs of cells whose owner
// changed since the version the client has, as long as the changes since then are still kept.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario.hpp"
#include "sim/mission.hpp"

namespace ef::server {

// How many changes of the regions are kept: a client further behind gets the whole.
inline constexpr std::size_t kRegionsChangesKept = 8;

class RegionsCoder {
 public:
  // Takes the frame's regions when their version, or the scenario's generation, is new.
  void update(const sim::RegionsView& regions, const Scenario& scenario, std::uint64_t generation);
  bool empty() const { return !has_regions_; }
  std::uint64_t version() const { return version_; }
  std::uint64_t generation() const { return generation_; }

  // {"type":"regions","version","levels","cells":[nx,ny],"owners":[[v,n,v,n,..],..]}, as regions_json.
  nlohmann::json full() const;
  // {"type":"regions_delta","from","version","levels","cells","changes":[[skip,count,owner,..],..]}: per
  // level, `skip` cells unchanged since `from` (counted on from the previous run), then `count` cells
  // that all belong to `owner` now. Nothing when `from` is older than the changes kept (or is not a
  // version of this scenario's).
  std::optional<nlohmann::json> delta(std::uint64_t from) const;

  // The owners of the map slice's cells (map_slice order), per level.
  const std::vector<std::vector<std::int32_t>>& owners() const { return owners_; }

 private:
  // The runs of one change, per level, as delta() lists them.
  struct Change {
    std::uint64_t from = 0, to = 0;
    std::vector<std::vector<std::int64_t>> runs;
  };

  bool has_regions_ = false;
  std::uint64_t generation_ = 0, version_ = 0;
  int levels_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<std::int32_t>> owners_;
  std::deque<Change> changes_;  // oldest first; each one's `from` is the one before's `to`
};

}  // namespace ef::server
