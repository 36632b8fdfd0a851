// Readers for the Moving AI benchmark's `.map` and version-1 `.scen` files.
// Quirks handled (shared/data/movingai/README.md): CRLF line endings, tab- or space-separated
// fields, "version 1" and "version 1.0" headers.
#include "core/movingai.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/error.hpp"

namespace ef {
namespace {

std::string strip_cr(std::string line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.pop_back();
  return line;
}

[[noreturn]] void fail(const std::filesystem::path& file, int line, const std::string& reason) {
  throw ScenarioError(fmt::format("{}:{}: {}", file.string(), line, reason));
}

// Half a unit in the last decimal written: "12.41" -> 0.005, "7" -> 0.5.
double rounding_of(const std::string& text) {
  auto dot = text.find('.');
  if (dot == std::string::npos) return 0.5;
  auto exp = text.find_first_of("eE");
  std::size_t end = exp == std::string::npos ? text.size() : exp;
  int decimals = static_cast<int>(end - dot - 1);
  double r = 0.5 * std::pow(10.0, -decimals);
  if (exp != std::string::npos) r *= std::pow(10.0, std::stod(text.substr(exp + 1)));
  return r;
}

}  // namespace

MovingAiMap read_movingai_map(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError(fmt::format("{}: cannot open map file", file.string()));
  return parse_movingai_map(in, file);
}

MovingAiMap parse_movingai_map(std::istream& in, const std::filesystem::path& file) {
  MovingAiMap map;
  std::string line;
  int line_no = 0;
  bool have_type = false, in_grid = false;
  int height = -1, width = -1;
  while (!in_grid && std::getline(in, line)) {
    ++line_no;
    line = strip_cr(line);
    if (line.empty()) continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "type") {
      std::string type;
      words >> type;
      if (type != "octile") fail(file, line_no, fmt::format("unsupported map type '{}' (expected octile)", type));
      have_type = true;
    } else if (key == "height" || key == "width") {
      long value = -1;
      if (!(words >> value) || value < 1 || value > 100000)
        fail(file, line_no, fmt::format("{} must be an integer in [1, 100000]", key));
      (key == "height" ? height : width) = static_cast<int>(value);
    } else if (key == "map") {
      in_grid = true;
    } else {
      fail(file, line_no, fmt::format("unexpected header line '{}'", line.substr(0, 40)));
    }
  }
  if (!have_type) fail(file, line_no, "missing 'type octile' header");
  if (height < 0 || width < 0) fail(file, line_no, "missing 'height' or 'width' header");
  if (!in_grid) fail(file, line_no, "missing 'map' line before the grid");
  map.width = width;
  map.height = height;
  // Grown a row at a time, as the rows arrive: a header may declare up to 10^10 cells, and only a file that
  // holds them may cost their memory.
  for (int y = 0; y < height; ++y) {
    if (!std::getline(in, line)) fail(file, line_no, fmt::format("expected {} grid rows, found {}", height, y));
    ++line_no;
    line = strip_cr(line);
    if (static_cast<int>(line.size()) != width)
      fail(file, line_no, fmt::format("grid row {} has {} cells, expected {}", y, line.size(), width));
    map.passable.resize(map.passable.size() + static_cast<std::size_t>(width), 0);
    for (int x = 0; x < width; ++x) {
      char c = line[static_cast<std::size_t>(x)];
      switch (c) {
        case '.': case 'G': case 'S':
          map.passable[static_cast<std::size_t>(x) + static_cast<std::size_t>(width) * y] = 1;
          break;
        case '@': case 'O': case 'T': case 'W':
          break;
        default:
          fail(file, line_no, fmt::format("unknown map character '{}' at column {}", c, x));
      }
    }
  }
  while (std::getline(in, line)) {
    ++line_no;
    if (!strip_cr(line).empty()) fail(file, line_no, "extra content after the grid");
  }
  return map;
}

std::vector<ScenQuery> read_movingai_scen(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError(fmt::format("{}: cannot open scenario file", file.string()));
  return parse_movingai_scen(in, file);
}

std::vector<ScenQuery> parse_movingai_scen(std::istream& in, const std::filesystem::path& file) {
  std::vector<ScenQuery> queries;
  std::string line;
  int line_no = 0;
  bool have_version = false;
  while (std::getline(in, line)) {
    ++line_no;
    line = strip_cr(line);
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (!have_version) {
      std::istringstream words(line);
      std::string key, version;
      words >> key >> version;
      if (key != "version" || (version != "1" && version != "1.0"))
        fail(file, line_no, "expected a 'version 1' header");
      have_version = true;
      continue;
    }
    // Nine fields separated by tabs (most files) or spaces (bg512). Map names contain no whitespace.
    std::istringstream words(line);
    ScenQuery q;
    std::string length_text;
    if (!(words >> q.bucket >> q.map >> q.width >> q.height >> q.start_x >> q.start_y >> q.goal_x >> q.goal_y >>
          length_text))
      fail(file, line_no, "expected 9 fields: bucket map width height start_x start_y goal_x goal_y length");
    std::string extra;
    if (words >> extra) fail(file, line_no, "more than 9 fields");
    try {
      std::size_t used = 0;
      q.optimal_length = std::stod(length_text, &used);
      if (used != length_text.size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      fail(file, line_no, fmt::format("optimal length '{}' is not a number", length_text));
    }
    if (!std::isfinite(q.optimal_length) || q.optimal_length < 0)
      fail(file, line_no, "optimal length must be finite and non-negative");
    if (q.width < 1 || q.height < 1 || q.start_x < 0 || q.start_y < 0 || q.goal_x < 0 || q.goal_y < 0 ||
        q.start_x >= q.width || q.goal_x >= q.width || q.start_y >= q.height || q.goal_y >= q.height)
      fail(file, line_no, "start or goal outside the map size given on this line");
    q.rounding = rounding_of(length_text);
    queries.push_back(std::move(q));
  }
  if (!have_version) fail(file, line_no, "empty file: expected a 'version 1' header");
  return queries;
}

}  // namespace ef
