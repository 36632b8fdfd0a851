// A travel field grown only as far as it is needed (issue 14): the same Dijkstra pass as TravelField,
// stopped once the cells a caller asks about are settled, and resumable later. Its distances are those of
// TravelField bit for bit: it settles the same cells in the same order (ties by cell index) with the same
// relaxations, and merely stops early. The Event Handling module grows one per slot until the fleet's
// nearest free UAVs are settled: at 1000 UAVs on 1000 x 1000 cells, a few thousand cells instead of a
// million per slot.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/grid_graph.hpp"
#include "individual/planning/dijkstra_step.hpp"
#include "individual/planning/travel_field.hpp"

namespace ef::planning {

class FieldSearch {
 public:
  // A search from `source` (a free cell of graph's grid; any other index gives an empty search).
  FieldSearch(std::shared_ptr<const GridGraph> graph, std::size_t source);

  // Settles the next cell and returns it, or grid.size() when every reachable cell is settled.
  std::size_t settle_next();
  // Settles every cell whose distance is at most `radius` (all reachable cells for +inf).
  void grow_to(double radius);
  // The distance of the next cell to settle: every unsettled cell is at least this far (+inf when the
  // search is complete).
  double frontier();

  bool settled(std::size_t cell) const { return settled_[cell] != 0; }
  // The grid path length from the source when `cell` is settled (TravelField's value, bit for bit);
  // unreachable otherwise.
  double distance(std::size_t cell) const { return settled_[cell] ? distance_[cell] : unreachable; }
  bool complete();
  std::size_t source() const { return source_; }
  std::size_t settled_count() const { return settled_count_; }

 private:
  std::shared_ptr<const GridGraph> graph_;
  std::size_t source_;
  std::vector<double> distance_;
  std::vector<std::uint8_t> settled_;
  OpenList open_;
  std::size_t settled_count_ = 0;
};

}  // namespace ef::planning
