// Moving AI grid benchmark files (N. Sturtevant, "Benchmarks for Grid-Based Pathfinding", 2012):
// `.map` grids and version-1 `.scen` query lists.
#pragma once

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

namespace ef {

struct MovingAiMap {
  int width = 0;
  int height = 0;
  // passable[x + width * y]; x is the column, y the row, row 0 is the file's first (top) row.
  std::vector<unsigned char> passable;
  bool free(int x, int y) const { return passable[static_cast<std::size_t>(x) + static_cast<std::size_t>(width) * y] != 0; }
};

struct ScenQuery {
  int bucket = 0;
  std::string map;
  int width = 0, height = 0;
  int start_x = 0, start_y = 0, goal_x = 0, goal_y = 0;
  double optimal_length = 0.0;
  // The file's rounding: half a unit in the last decimal written (e.g. 0.5e-8 for "12.41421356").
  double rounding = 0.0;
};

// Throws ScenarioError naming the file and line on any malformed content.
MovingAiMap read_movingai_map(const std::filesystem::path& file);
std::vector<ScenQuery> read_movingai_scen(const std::filesystem::path& file);
// The same from a stream; `file` names it in the messages.
MovingAiMap parse_movingai_map(std::istream& in, const std::filesystem::path& file);
std::vector<ScenQuery> parse_movingai_scen(std::istream& in, const std::filesystem::path& file);

}  // namespace ef
