// A resumable Dijkstra over the planning grid; see field_search.hpp.
#include "individual/planning/field_search.hpp"

namespace ef::planning {

FieldSearch::FieldSearch(std::shared_ptr<const GridGraph> graph, std::size_t source)
    : graph_(std::move(graph)), source_(source) {
  const Grid& grid = graph_->grid();
  distance_.assign(grid.size(), unreachable);
  settled_.assign(grid.size(), 0);
  if (source >= grid.size() || grid.blocked(source)) return;
  distance_[source] = 0.0;
  open_.emplace(0.0, source);
}

double FieldSearch::frontier() {
  while (!open_.empty() && settled_[open_.top().second]) open_.pop();
  return open_.empty() ? unreachable : open_.top().first;
}

bool FieldSearch::complete() { return frontier() == unreachable; }

std::size_t FieldSearch::settle_next() {
  if (frontier() == unreachable) return graph_->grid().size();
  const auto [dist, cell] = open_.top();
  open_.pop();
  settle_cell(*graph_, cell, dist, distance_, settled_, open_);
  ++settled_count_;
  return cell;
}

void FieldSearch::grow_to(double radius) {
  for (double next = frontier(); next != unreachable && next <= radius; next = frontier()) settle_next();
}

}  // namespace ef::planning
