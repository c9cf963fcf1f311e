// The YAML reading every hush input file shares (world files, sweep files):
// the checks of the text as a whole, one document read into a tree of plain
// nodes with their lines and columns, and typed values with messages that
// say what and where. Errors are WorldError (sim/input_error.h: file,
// line[, column], message), whichever the kind of file. It stands below the
// parsers of the files (sim/world_file.h, app/sweep_file.h).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "sim/input_error.h"
#include "sim/limits.h"
#include "sim/link_model.h"
#include "sim/setting_names.h"
#include "sim/setting_text.h"

namespace hush {

// A YAML node as the world parser sees it: plain values with their lines.
struct YamlNode {
  enum class Kind { kNull, kScalar, kSequence, kMap };
  Kind kind = Kind::kNull;
  int line = 1;                 // 1-based line of the node's first character
  int column = 1;               // 1-based column of that character
  size_t offset = 0;            // byte offset of that character in the text
  std::string scalar;           // kScalar: the value
  bool plain = false;           // kScalar: unquoted, untagged (numbers and booleans must be)
  std::vector<YamlNode> items;  // kSequence: the items; kMap: key, value, key, value, ...

  // The first key node equal to `key` in a mapping, or nullptr.
  const YamlNode* FindKey(std::string_view key) const {
    for (size_t k = 0; k + 1 < items.size(); k += 2) {
      if (items[k].scalar == key) return &items[k];
    }
    return nullptr;
  }
  // The value of that entry, or nullptr.
  const YamlNode* Find(std::string_view key) const {
    const YamlNode* found = FindKey(key);
    return found ? found + 1 : nullptr;
  }
};

// Line (1-based) of byte `offset` of `text`.
int LineOf(std::string_view text, size_t offset);

// The bytes of an input file of `kind` ("world file"), at most one more than
// limits::kFileBytes (so that ReadYamlDocument can tell it is too large).
std::string ReadInputFile(const std::filesystem::path& path, const std::string& kind);

// The one YAML document of `text`, the file `file` of `kind`: the text at
// most limits::kFileBytes, UTF-8, no control characters but tab, newline and
// CR LF line ends, an optional byte-order mark; no aliases, anchors, tags,
// keys that are not scalars, nesting deeper than limits::kNesting, or second
// document; not empty.
YamlNode ReadYamlDocument(std::string_view text, const std::filesystem::path& file,
                          const std::string& kind);

// `text` after its UTF-8 byte-order mark, if any (what yaml-cpp's offsets count).
std::string_view WithoutByteOrderMark(std::string_view text);

// "a, b, c"
std::string ListOf(const std::set<std::string>& names);

// Typed values of YamlNodes, failing with file, line (and column once
// `columns_` is set) and what is wrong.
class YamlReader {
 public:
  explicit YamlReader(std::filesystem::path file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const YamlNode& node, const std::string& message) const {
    if (columns_) throw WorldError(file_, node.line, node.column, message);
    throw WorldError(file_, node.line, message);
  }
  [[noreturn]] void FailAt(int line, const std::string& message) const {
    throw WorldError(file_, line, message);
  }

  // A mapping whose keys are all in `allowed`, each at most once.
  void ExpectMap(const YamlNode& node, const std::string& what,
                 const std::set<std::string>& allowed) const {
    if (node.kind != YamlNode::Kind::kMap) Fail(node, what + " must be a mapping");
    std::map<std::string_view, int> seen;  // key -> line
    for (size_t k = 0; k < node.items.size(); k += 2) {
      const YamlNode& key = node.items[k];
      if (!allowed.count(key.scalar)) {
        Fail(key, "unknown key " + Quoted(key.scalar) + " in " + what +
                      " (allowed: " + ListOf(allowed) + ")");
      }
      const auto [first, inserted] = seen.emplace(key.scalar, key.line);
      if (!inserted) {
        Fail(key, "duplicate key " + Quoted(key.scalar) + " in " + what + " (first on line " +
                      std::to_string(first->second) + ")");
      }
    }
  }

  const std::string& Scalar(const YamlNode& node, const std::string& what) const {
    if (node.kind == YamlNode::Kind::kNull) Fail(node, what + " has no value");
    if (node.kind != YamlNode::Kind::kScalar) Fail(node, what + " must be a single value");
    return node.scalar;
  }
  // The text of a number or a boolean: a plain scalar.
  const std::string& Literal(const YamlNode& node, const std::string& what) const {
    const std::string& text = Scalar(node, what);
    if (!node.plain) Fail(node, what + " is a quoted string; write the value without quotes");
    return text;
  }

  template <typename T>
  T Integer(const YamlNode& node, const std::string& what, T min, T max) const {
    std::string error;
    const auto value = ParseInteger(Literal(node, what), static_cast<std::uint64_t>(min),
                                    static_cast<std::uint64_t>(max), error);
    if (!value) Fail(node, what + " " + error);
    return static_cast<T>(*value);
  }
  double Real(const YamlNode& node, const std::string& what, double min, double max) const {
    std::string error;
    const auto value = ParseReal(Literal(node, what), min, max, error);
    if (!value) Fail(node, what + " " + error);
    return *value;
  }
  double Probability(const YamlNode& node, const std::string& what) const {
    std::string error;
    const auto value = ParseReal(Literal(node, what), 0.0, 1.0, error);
    if (!value) Fail(node, what + " must be a probability in [0, 1]");
    return *value;
  }
  double Weight(const YamlNode& node, const std::string& what) const {
    return Real(node, what, limits::kMinWeight, limits::kMaxWeight);
  }
  double LengthCap(const YamlNode& node, const std::string& what) const {
    return Real(node, what, 1.0, limits::kMaxLength);
  }
  bool Boolean(const YamlNode& node, const std::string& what) const {
    const std::string& text = Literal(node, what);
    static const std::set<std::string> kTrue = {"true", "True", "TRUE", "yes", "Yes", "YES"};
    static const std::set<std::string> kFalse = {"false", "False", "FALSE", "no", "No", "NO"};
    if (kTrue.count(text)) return true;
    if (kFalse.count(text)) return false;
    Fail(node, what + " must be true or false, not " + Quoted(text));
  }
  // Free text: UTF-8 without control characters (tab and newline allowed when
  // `multiline`), so that it can go into the report as it is.
  std::string Text(const YamlNode& node, const std::string& what, bool multiline) const {
    const std::string& text = Scalar(node, what);
    const size_t invalid = FindInvalidUtf8(text);
    if (invalid != std::string::npos) Fail(node, what + " is not UTF-8 text");
    const size_t control = FindControlCharacter(text, multiline);
    if (control != std::string::npos) {
      Fail(node, what + " contains the control character " + CodePointAt(text, control));
    }
    return text;
  }
  // A communication setting spelled as on the command line (sim/link_model.h).
  LinkModel Link(const YamlNode& node, const std::string& what,
                 double default_range = kDefaultLineOfSightRange) const {
    const std::string& text = Scalar(node, what);
    try {
      return ParseLinkModel(text, default_range);
    } catch (const std::invalid_argument& error) {
      Fail(node, what + ": " + error.what());
    }
  }

  template <typename Enum, std::size_t N>
  Enum OneOf(const YamlNode& node, const std::string& what,
             const std::array<SettingName<Enum>, N>& names) const {
    const std::string& v = Scalar(node, what);
    if (const auto value = FindSetting(names, v)) return *value;
    const std::vector<std::string> list = SettingNames(names);
    Fail(node, what + " must be one of " + ListOf(std::set<std::string>(list.begin(), list.end())) +
                   ", not " + Quoted(v));
  }

 protected:
  std::filesystem::path file_;
  bool columns_ = false;  // whether messages name the column
};

}  // namespace hush
