// The responsibility regions for the page, coded incrementally (see regions_coding.hpp).
#include "server/regions_coding.hpp"

#include <cassert>
#include <limits>

#include "server/codec.hpp"
#include "server/state_json.hpp"

namespace ef::server {

namespace {

using json = nlohmann::json;

// A cell of an overlay that no change touched (owners are vehicle indices or -1).
constexpr std::int32_t kUnchanged = std::numeric_limits<std::int32_t>::min();

// The runs (skip, count, owner) of the touched cells of an overlay.
std::vector<std::int64_t> runs_of(const std::vector<std::int32_t>& overlay) {
  std::vector<std::int64_t> runs;
  std::size_t end = 0;  // where the previous run ended
  std::size_t k = 0;
  while (k < overlay.size()) {
    if (overlay[k] == kUnchanged) {
      ++k;
      continue;
    }
    std::size_t last = k + 1;
    while (last < overlay.size() && overlay[last] == overlay[k]) ++last;
    runs.push_back(static_cast<std::int64_t>(k - end));
    runs.push_back(static_cast<std::int64_t>(last - k));
    runs.push_back(overlay[k]);
    end = last;
    k = last;
  }
  return runs;
}

// Writes the runs of one level into an overlay.
void apply_runs(const std::vector<std::int64_t>& runs, std::vector<std::int32_t>& overlay) {
  assert(runs.size() % 3 == 0);
  std::size_t k = 0;
  for (std::size_t r = 0; r + 2 < runs.size(); r += 3) {
    k += static_cast<std::size_t>(runs[r]);
    const auto count = static_cast<std::size_t>(runs[r + 1]);
    for (std::size_t n = 0; n < count; ++n) overlay[k + n] = static_cast<std::int32_t>(runs[r + 2]);
    k += count;
  }
}

}  // namespace

void RegionsCoder::update(const sim::RegionsView& regions, const Scenario& scenario, std::uint64_t generation) {
  if (has_regions_ && generation == generation_ && regions.version == version_) return;
  const auto slice = map_slice(scenario);
  std::vector<std::vector<std::int32_t>> owners;
  for (const auto& level : regions.owner) {
    std::vector<std::int32_t> cells(slice.size(), -1);
    if (level.size() == scenario.grid.size())
      for (std::size_t s = 0; s < slice.size(); ++s) cells[s] = level[slice[s]];
    owners.push_back(std::move(cells));
  }
  const bool comparable = has_regions_ && generation == generation_ && owners.size() == owners_.size() &&
                          (owners.empty() || owners.front().size() == owners_.front().size());
  if (!comparable) {
    changes_.clear();
  } else {
    Change change{version_, regions.version, {}};
    for (std::size_t m = 0; m < owners.size(); ++m) {
      std::vector<std::int32_t> overlay(owners[m].size(), kUnchanged);
      for (std::size_t c = 0; c < overlay.size(); ++c)
        if (owners[m][c] != owners_[m][c]) overlay[c] = owners[m][c];
      change.runs.push_back(runs_of(overlay));
    }
    changes_.push_back(std::move(change));
    if (changes_.size() > kRegionsChangesKept) changes_.pop_front();
  }
  has_regions_ = true;
  generation_ = generation;
  version_ = regions.version;
  levels_ = regions.levels;
  nx_ = scenario.grid.cells()[0];
  ny_ = scenario.grid.cells()[1];
  owners_ = std::move(owners);
}

json RegionsCoder::full() const {
  json owners = json::array();
  for (const auto& level : owners_) owners.push_back(run_length_encode(level));
  return json{{"type", "regions"},
              {"version", version_},
              {"levels", levels_},
              {"cells", {nx_, ny_}},
              {"owners", std::move(owners)}};
}

std::optional<json> RegionsCoder::delta(std::uint64_t from) const {
  std::size_t first = 0;
  while (first < changes_.size() && changes_[first].from != from) ++first;
  if (!has_regions_ || first == changes_.size()) return std::nullopt;
  json changes = json::array();
  if (first + 1 == changes_.size()) {
    for (const auto& runs : changes_.back().runs) changes.push_back(runs);
  } else {
    // Several changes at once: later ones overwrite earlier ones cell by cell.
    for (std::size_t m = 0; m < owners_.size(); ++m) {
      std::vector<std::int32_t> overlay(owners_[m].size(), kUnchanged);
      for (std::size_t k = first; k < changes_.size(); ++k) apply_runs(changes_[k].runs[m], overlay);
      changes.push_back(runs_of(overlay));
    }
  }
  return json{{"type", "regions_delta"},
              {"from", from},
              {"version", version_},
              {"levels", levels_},
              {"cells", {nx_, ny_}},
              {"changes", std::move(changes)}};
}

}  // namespace ef::server
