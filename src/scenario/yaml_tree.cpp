// Builds ef::yaml::Node trees from yaml-cpp's event parser. Only the single-document path of the
// parser is used: yaml-cpp 0.7.0's LoadAll never returns on some tiny inputs (a lone ',').
#include "scenario/yaml_tree.hpp"

#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include "core/error.hpp"

namespace ef::yaml {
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

}  // namespace

Node parse(std::string_view text, const std::string& name) {
  if (text.size() > max_input_bytes)
    throw ScenarioError(fmt::format("{}: file is {} bytes, over the 1 MiB limit", name, text.size()));
  if (text.find('\0') != std::string_view::npos)
    throw ScenarioError(fmt::format("{}: file contains a NUL byte (not a text file)", name));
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
    return root;
  } catch (const YAML::Exception& e) {
    builder.fail(e.mark, fmt::format("YAML syntax error: {}", e.msg));
  }
}

}  // namespace ef::yaml
