// The responsibility regions for the page, coded incrementally and within a message budget (issue 14).
//
// The map slice's cells are cut into blocks of consecutive cells. The coder numbers each change of the
// regions (seq, from 1) and keeps, per cell and level, the number of the change that last touched it,
// and per block the latest of these. A client holds, per block, the number of the change it was last
// sent that block at (0: never). Each regions message carries blocks the client lacks, taken round
// from where the previous message stopped, until the next block would take it past
// kRegionsMessageBudget bytes. It is a binary WebSocket message: a head's length n (4 bytes, little
// endian), the head, n bytes of JSON
//   {"type":"regions","seq":S,"version":V,"levels":M,"cells":[nx,ny],"block":B,"count":K,"pending":P}
// and then the K blocks, a JSON array packed with raw deflate (RFC 1951):
//   [{"s":start,"w":[[owner,count,..] per level]} | {"s":start,"d":[[skip,count,owner,..] per level]},..]
// "w" is the whole block, run-length coded; "d" the cells of the block that changed since the client
// was sent it, as runs: `skip` cells unchanged (counted on from the end of the previous run), then
// `count` cells that all belong to `owner` now, where an owner of -2 (kSameAsBefore) means the owner of
// the cell just before the run, and -3 (kSameAsAfter) the one just after it: an unchanged cell of the
// block, which the client holds as it is now. After a message the client holds every block it was sent
// as it is at change S. P counts the blocks still to come; with P = 0 the client holds the regions of
// change S, version V of the frame's regions, whole. A client that falls behind is never sent more than
// the budget in one message: a burst of changes (or the whole, at 1000 UAVs 1.6 MB) reaches it over
// several ticks, every block within one round.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/scenario.hpp"
#include "sim/mission.hpp"

namespace ef::server {

// Bytes of one message at most, its head included (kRegionsHeadBytes bounds the head). A block's text
// is never larger than the budget (kRegionsRunBytes), so every message carries at least one block.
inline constexpr std::size_t kRegionsMessageBudget = 50 * 1000;
inline constexpr std::size_t kRegionsHeadBytes = 512;
// Bytes a block's text takes per cell and level at most: a run of one cell, "0,1,999999," (a "d" run) or
// "999999,1," (a "w" one), is 11 for fleets under 10^6 (owners are UAV indices, or -1); a longer skip
// or count covers as many more cells. Blocks hold kRegionsMessageBudget / (levels * this) cells, so that
// any block's text, packed or not, fits a message.
inline constexpr std::size_t kRegionsRunBytes = 16;

// The owners a "d" run may name instead of a UAV's index (-1 is no owner).
inline constexpr std::int64_t kSameAsBefore = -2;
inline constexpr std::int64_t kSameAsAfter = -3;

// What one client holds of the regions.
struct RegionsHeld {
  std::uint64_t epoch = 0;          // the coder's epoch this is of (0: none)
  std::vector<std::uint32_t> seq;   // per block: the change it was last sent at (0: never)
  std::size_t cursor = 0;           // the block the next message starts from
};

class RegionsCoder {
 public:
  // Block texts made in one tick, by (block, the change the client holds it at), shared by its clients.
  using BlockCache = std::map<std::pair<std::size_t, std::uint32_t>, std::string>;

  // Takes the frame's regions when their version, or the scenario's generation, is new.
  void update(const sim::RegionsView& regions, const Scenario& scenario, std::uint64_t generation);
  bool empty() const { return !has_regions_; }
  std::uint64_t version() const { return version_; }
  std::uint64_t generation() const { return generation_; }
  // Changes the cells' shape (a new scenario, another number of levels): every client starts anew.
  std::uint64_t epoch() const { return epoch_; }
  std::uint32_t seq() const { return seq_; }
  std::size_t blocks() const { return block_changed_.size(); }
  std::size_t block_cells() const { return block_cells_; }
  std::uint32_t block_changed(std::size_t b) const { return block_changed_[b]; }

  // The next message for a client (binary, as above), updating what it holds; nothing when it holds
  // every block as it is now (and has had a message of this epoch).
  std::optional<std::string> message(RegionsHeld& held, BlockCache& cache) const;
  // One block's entry in a message (JSON), for a client that holds it at change `from` (0: not at all).
  std::string block_text(std::size_t b, std::uint32_t from) const;

  // The owners of the map slice's cells (map_slice order), per level.
  const std::vector<std::vector<std::int32_t>>& owners() const { return owners_; }

 private:
  bool has_regions_ = false;
  std::uint64_t generation_ = 0, version_ = 0, epoch_ = 0;
  std::uint32_t seq_ = 0;
  int nx_ = 0, ny_ = 0;
  std::size_t block_cells_ = 1;
  std::vector<std::vector<std::int32_t>> owners_;
  std::vector<std::vector<std::uint32_t>> changed_;  // per level and cell: the change that last set it
  std::vector<std::uint32_t> block_changed_;         // per block: the latest change of any of its cells
};

}  // namespace ef::server
