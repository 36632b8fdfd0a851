// The connected parts of the planning grid's graph (core/grid_graph.hpp): two free cells share a label
// exactly when a grid path joins them, i.e. when a travel field from one is finite at the other (the
// graph is symmetric). Event Handling asks "can this UAV reach that slot at all" here instead of
// growing a whole travel field for it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/grid_graph.hpp"

namespace ef::planning {

class GridComponents {
 public:
  explicit GridComponents(const GridGraph& graph);

  // The label of a free cell, or kNone for a blocked cell or an index past the grid.
  static constexpr std::uint32_t kNone = 0xffffffffu;
  std::uint32_t label(std::size_t cell) const { return cell < label_.size() ? label_[cell] : kNone; }
  // Both cells free and joined by a grid path.
  bool joined(std::size_t a, std::size_t b) const { return label(a) != kNone && label(a) == label(b); }
  std::uint32_t count() const { return count_; }

 private:
  std::vector<std::uint32_t> label_;
  std::uint32_t count_ = 0;
};

}  // namespace ef::planning
