// A guarded YAML reader: parses one document into a plain tree that keeps every node's line and column.
// It rejects what the scenario format forbids before anything is interpreted: a second document,
// anchors and aliases, duplicate keys, nesting deeper than 64 and inputs over 1 MiB.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ef::yaml {

inline constexpr std::size_t max_input_bytes = 1u << 20;
inline constexpr int max_depth = 64;

struct Node {
  enum class Kind { null, scalar, sequence, map };
  Kind kind = Kind::null;
  int line = 1;    // 1-based
  int column = 1;  // 1-based
  std::string value;     // scalars
  bool quoted = false;   // scalar written in quotes (never a number)
  std::vector<Node> items;                      // sequences
  std::vector<std::pair<Node, Node>> entries;   // maps, in file order (keys are scalars)

  // Declared here, defaulted in yaml_tree.cpp: a Node holds pairs of Nodes, and clang with libstdc++
  // would otherwise need the implicit ones while Node is still incomplete.
  Node();
  Node(const Node&);
  Node(Node&&) noexcept;
  Node& operator=(const Node&);
  Node& operator=(Node&&) noexcept;
  ~Node();

  const Node* find(std::string_view key) const;
};

inline const Node* Node::find(std::string_view key) const {
  for (const auto& [k, v] : entries)
    if (k.value == key) return &v;
  return nullptr;
}

// Parses `text`; throws ef::InputError "name:line:col: reason" on any syntax or structural problem.
Node parse(std::string_view text, const std::string& name);

// Throws ef::InputError "name:line:col: ..." for a control character (other than tab and line feed) in a
// key or a string: parse() applies it, and so must any other maker of trees (the Python module's dicts).
void check_strings(const Node& root, const std::string& name);

}  // namespace ef::yaml
