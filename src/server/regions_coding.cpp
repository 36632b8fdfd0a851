// The responsibility regions for the page, coded incrementally within a message budget (see
// regions_coding.hpp).
#include "server/regions_coding.hpp"

#include <algorithm>
#include <iterator>

#include <fmt/format.h>

#include "server/bounded_deflate.hpp"
#include "server/state_json.hpp"

namespace ef::server {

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
    // A new epoch: every cell as of change 1, and every client is sent every block whole.
    ++epoch_;
    seq_ = 1;
    const std::size_t cells = owners.empty() ? 0 : owners.front().size();
    const std::size_t levels = std::max<std::size_t>(1, owners.size());
    block_cells_ = std::max<std::size_t>(1, (kRegionsMessageBudget - kRegionsHeadBytes - 64) / (levels * kRegionsRunBytes));
    changed_.assign(owners.size(), std::vector<std::uint32_t>(cells, seq_));
    block_changed_.assign(owners.empty() ? 0 : (cells + block_cells_ - 1) / block_cells_, seq_);
  } else {
    const std::uint32_t next = seq_ + 1;
    bool any = false;
    for (std::size_t m = 0; m < owners.size(); ++m)
      for (std::size_t c = 0; c < owners[m].size(); ++c)
        if (owners[m][c] != owners_[m][c]) {
          changed_[m][c] = next;
          block_changed_[c / block_cells_] = next;
          any = true;
        }
    if (any) seq_ = next;
  }
  has_regions_ = true;
  generation_ = generation;
  version_ = regions.version;
  nx_ = scenario.grid.cells()[0];
  ny_ = scenario.grid.cells()[1];
  owners_ = std::move(owners);
}

namespace {

// The owner of a changed run [k, next) as a "d" run writes it: most changes move a boundary by a cell or
// two, so the run takes the owner of the unchanged cell before it (kSameAsBefore) or after it
// (kSameAsAfter), which the page holds as it is now; otherwise the owner itself.
std::int64_t reference(const std::vector<std::int32_t>& owner, const std::vector<std::uint32_t>& changed,
                       std::uint32_t from, std::size_t begin, std::size_t end, std::size_t k, std::size_t next) {
  if (k > begin && changed[k - 1] <= from && owner[k - 1] == owner[k]) return kSameAsBefore;
  if (next < end && changed[next] <= from && owner[next] == owner[k]) return kSameAsAfter;
  return owner[k];
}

}  // namespace

std::string RegionsCoder::block_text(std::size_t b, std::uint32_t from) const {
  const std::size_t begin = b * block_cells_;
  const std::size_t end = owners_.empty() ? begin : std::min(owners_.front().size(), begin + block_cells_);
  fmt::memory_buffer out;
  auto it = std::back_inserter(out);
  fmt::format_to(it, R"({{"s":{},"{}":[)", begin, from == 0 ? 'w' : 'd');
  for (std::size_t m = 0; m < owners_.size(); ++m) {
    const auto& owner = owners_[m];
    const auto& changed = changed_[m];
    if (m > 0) out.push_back(',');
    out.push_back('[');
    bool first = true;
    std::size_t last_end = begin;  // where the previous run ended
    for (std::size_t k = begin; k < end;) {
      if (from != 0 && changed[k] <= from) {
        ++k;
        continue;
      }
      std::size_t next = k + 1;
      while (next < end && owner[next] == owner[k] && (from == 0 || changed[next] > from)) ++next;
      if (!first) out.push_back(',');
      first = false;
      if (from == 0)
        fmt::format_to(it, "{},{}", owner[k], next - k);
      else
        fmt::format_to(it, "{},{},{}", k - last_end, next - k, reference(owner, changed, from, begin, end, k, next));
      last_end = next;
      k = next;
    }
    out.push_back(']');
  }
  out.append(std::string_view("]}"));
  return fmt::to_string(out);
}

std::optional<std::string> RegionsCoder::message(RegionsHeld& held, BlockCache& cache) const {
  if (!has_regions_) return std::nullopt;
  const bool fresh = held.epoch != epoch_;
  if (fresh) {
    held.epoch = epoch_;
    held.seq.assign(blocks(), 0);
    held.cursor = 0;
  }
  const std::size_t n = blocks();
  BoundedDeflate packed(kRegionsMessageBudget - kRegionsHeadBytes);
  packed.add("[");
  std::size_t sent = 0;
  std::size_t b = n == 0 ? 0 : held.cursor % n;
  for (std::size_t visited = 0; visited < n; ++visited, b = (b + 1) % n) {
    if (held.seq[b] >= block_changed_[b]) continue;
    auto it = cache.find({b, held.seq[b]});
    if (it == cache.end()) it = cache.emplace(std::make_pair(b, held.seq[b]), block_text(b, held.seq[b])).first;
    if (!packed.add(it->second, sent > 0 ? "," : "")) break;
    held.seq[b] = seq_;
    ++sent;
  }
  held.cursor = n == 0 ? 0 : b;
  if (sent == 0 && !fresh) return std::nullopt;
  std::size_t pending = 0;
  for (std::size_t k = 0; k < n; ++k) pending += held.seq[k] < block_changed_[k] ? 1 : 0;
  const std::string head =
      fmt::format(R"({{"type":"regions","seq":{},"version":{},"levels":{},"cells":[{},{}],"block":{},"count":{},"pending":{}}})",
                  seq_, version_, owners_.size(), nx_, ny_, block_cells_, sent, pending);
  const std::string body = packed.finish("]");
  std::string out;
  out.reserve(4 + head.size() + body.size());
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((head.size() >> (8 * k)) & 0xFF));
  out += head;
  out += body;
  return out;
}

}  // namespace ef::server
