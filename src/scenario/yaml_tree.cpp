// Builds ef::yaml::Node trees from yaml-cpp's event parser. Only the single-document path of the
// parser is used: yaml-cpp 0.7.0's LoadAll never returns on some tiny inputs (a lone ',').
#include "scenario/yaml_tree.hpp"

#include <algorithm>
#include <cstdint>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include "core/error.hpp"

namespace ef::yaml {

Node::Node() = default;
Node::Node(const Node&) = default;
Node::Node(Node&&) noexcept = default;
Node& Node::operator=(const Node&) = default;
Node& Node::operator=(Node&&) noexcept = default;
Node::~Node() = default;

namespace {

class TreeBuilder : public YAML::EventHandler {
 public:
  explicit TreeBuilder(const std::string& name) : name_(name) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    check_anchor(mark, anchor);
    complete(make(Node::Kind::null, mark));
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    fail(mark, "aliases (*name) are not allowed in scenario files");
  }
  void OnAnchor(const YAML::Mark& mark, const std::string&) override {
    fail(mark, "anchors (&name) are not allowed in scenario files");
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    check_anchor(mark, anchor);
    check_tag(mark, tag);
    Node node = make(Node::Kind::scalar, mark);
    node.value = value;
    node.quoted = tag == "!";
    complete(std::move(node));
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(make(Node::Kind::sequence, mark), tag, anchor);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(make(Node::Kind::map, mark), tag, anchor);
  }
  void OnMapEnd() override {
    if (stack_.back().awaiting_value) fail_at(stack_.back().node, "a key without a value");
    close();
  }

  bool done() const { return have_root_; }
  Node take() { return std::move(root_); }

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& reason) const {
    const int line = mark.line >= 0 ? mark.line + 1 : 1;
    const int column = mark.column >= 0 ? mark.column + 1 : 1;
    throw ScenarioError(fmt::format("{}:{}:{}: {}", name_, line, column, reason));
  }

 private:
  struct Open {
    Node node;
    bool awaiting_value = false;  // maps: a key has been read, its value has not
  };

  static Node make(Node::Kind kind, const YAML::Mark& mark) {
    Node node;
    node.kind = kind;
    node.line = mark.line + 1;
    node.column = mark.column + 1;
    return node;
  }
  [[noreturn]] void fail_at(const Node& node, const std::string& reason) const {
    throw ScenarioError(fmt::format("{}:{}:{}: {}", name_, node.line, node.column, reason));
  }
  void check_anchor(const YAML::Mark& mark, YAML::anchor_t anchor) const {
    if (anchor != YAML::NullAnchor) fail(mark, "anchors (&name) are not allowed in scenario files");
  }
  void check_tag(const YAML::Mark& mark, const std::string& tag) const {
    if (!tag.empty() && tag != "?" && tag != "!") fail(mark, fmt::format("tags ({}) are not allowed", tag));
  }
  void open(Node node, const std::string& tag, YAML::anchor_t anchor) {
    if (anchor != YAML::NullAnchor) fail_at(node, "anchors (&name) are not allowed in scenario files");
    if (!tag.empty() && tag != "?" && tag != "!") fail_at(node, fmt::format("tags ({}) are not allowed", tag));
    if (static_cast<int>(stack_.size()) >= max_depth)
      fail_at(node, fmt::format("nesting deeper than {} levels", max_depth));
    stack_.push_back(Open{std::move(node), false});
  }
  void close() {
    Node node = std::move(stack_.back().node);
    stack_.pop_back();
    complete(std::move(node));
  }
  void complete(Node node) {
    if (stack_.empty()) {
      root_ = std::move(node);
      have_root_ = true;
      return;
    }
    Open& parent = stack_.back();
    if (parent.node.kind == Node::Kind::sequence) {
      parent.node.items.push_back(std::move(node));
    } else if (!parent.awaiting_value) {
      if (node.kind != Node::Kind::scalar) fail_at(node, "a map key must be a plain scalar");
      for (const auto& [key, value] : parent.node.entries)
        if (key.value == node.value)
          fail_at(node, fmt::format("key '{}' given twice (first at line {})", node.value, key.line));
      parent.node.entries.emplace_back(std::move(node), Node{});
      parent.awaiting_value = true;
    } else {
      parent.node.entries.back().second = std::move(node);
      parent.awaiting_value = false;
    }
  }

  const std::string& name_;
  std::vector<Open> stack_;
  Node root_;
  bool have_root_ = false;
};

// The text must be UTF-8 (YAML 1.2, 5.2) without control characters other than tab, line feed and
// carriage return (5.1): an invalid byte would otherwise reach the JSON writers and the figures.
void check_characters(std::string_view text, const std::string& name) {
  int line = 1, column = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t length = 1;
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f)
        throw ScenarioError(fmt::format("{}:{}:{}: a control character (0x{:02X}) is not allowed in a scenario file", name,
                                        line, column, c));
    } else {
      // The length from the lead byte, then continuation bytes 10xxxxxx, no overlong forms, no surrogates.
      std::uint32_t cp = 0;
      if (c >= 0xc2 && c <= 0xdf) length = 2, cp = c & 0x1f;
      else if (c >= 0xe0 && c <= 0xef) length = 3, cp = c & 0x0f;
      else if (c >= 0xf0 && c <= 0xf4) length = 4, cp = c & 0x07;
      else length = 0;
      bool ok = length > 0 && i + length <= text.size();
      for (std::size_t k = 1; ok && k < length; ++k) {
        const auto b = static_cast<unsigned char>(text[i + k]);
        if ((b & 0xc0) != 0x80) ok = false;
        cp = (cp << 6) | (b & 0x3f);
      }
      if (ok && ((length == 3 && (cp < 0x800 || (cp >= 0xd800 && cp <= 0xdfff))) || (length == 4 && (cp < 0x10000 || cp > 0x10ffff))))
        ok = false;
      if (!ok)
        throw ScenarioError(fmt::format("{}:{}:{}: the file is not UTF-8 text (byte 0x{:02X})", name, line, column, c));
    }
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
    i += length;
  }
}

// A directive (%YAML, %TAG) must be followed by the document marker '---' (YAML 1.2, 9.2).
void check_directives(std::string_view text, const std::string& name) {
  bool directive = false;
  int line = 0;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    const std::string_view l = text.substr(begin, end - begin);
    ++line;
    const std::size_t first = l.find_first_not_of(" \t\r");
    if (first != std::string_view::npos && l[first] != '#') {
      if (l[0] == '%') {
        directive = true;
      } else {
        if (directive && l.substr(0, 3) != "---")
          throw ScenarioError(fmt::format("{}:{}:1: a YAML directive (%...) must be followed by the document marker '---'", name, line));
        return;
      }
    }
    if (end == text.size()) break;
    begin = end + 1;
  }
  if (directive) throw ScenarioError(fmt::format("{}:{}:1: a YAML directive (%...) must be followed by the document marker '---'", name, line));
}

}  // namespace

namespace {

// Escapes in double-quoted scalars ("\x01", "\u0000") can still make control characters.
void check_strings_at(const Node& node, const std::string& name, const std::string& path) {
  auto check = [&](const Node& n, const std::string& at) {
    for (unsigned char c : n.value)
      if ((c < 0x20 && c != '\t' && c != '\n') || c == 0x7f)
        throw ScenarioError(fmt::format("{}:{}:{}: {}: a control character (0x{:02X}) is not allowed in a string", name,
                                        n.line, n.column, at.empty() ? "(top)" : at, c));
  };
  if (node.kind == Node::Kind::scalar) check(node, path);
  for (std::size_t i = 0; i < node.items.size(); ++i) check_strings_at(node.items[i], name, fmt::format("{}[{}]", path, i));
  for (const auto& [k, v] : node.entries) {
    const std::string at = path.empty() ? k.value : path + "." + k.value;
    check(k, path.empty() ? "(top)" : path);
    check_strings_at(v, name, at);
  }
}

}  // namespace

void check_strings(const Node& root, const std::string& name) { check_strings_at(root, name, ""); }

Node parse(std::string_view text, const std::string& name) {
  if (text.size() > max_input_bytes)
    throw ScenarioError(fmt::format("{}: file is {} bytes, over the 1 MiB limit", name, text.size()));
  if (text.find('\0') != std::string_view::npos)
    throw ScenarioError(fmt::format("{}: file contains a NUL byte (not a text file)", name));
  check_characters(text, name);
  check_directives(text, name);
  std::istringstream in{std::string(text)};
  TreeBuilder builder(name);
  try {
    YAML::Parser parser(in);
    if (!parser.HandleNextDocument(builder) || !builder.done())
      throw ScenarioError(fmt::format("{}:1:1: the file holds no YAML document", name));
    Node root = builder.take();
    TreeBuilder second(name);
    if (parser.HandleNextDocument(second))
      throw ScenarioError(fmt::format("{}: text after the first YAML document (a second document or a stray token) is not allowed: one scenario per file", name));
    check_strings(root, name);
    return root;
  } catch (const YAML::Exception& e) {
    builder.fail(e.mark, fmt::format("YAML syntax error: {}", e.msg));
  }
}

}  // namespace ef::yaml
