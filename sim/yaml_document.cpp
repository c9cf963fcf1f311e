#include "sim/yaml_document.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>

namespace hush {

int LineOf(std::string_view text, size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + offset, '\n'));
}

std::string_view WithoutByteOrderMark(std::string_view text) {
  constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
  if (text.substr(0, kByteOrderMark.size()) == kByteOrderMark) {
    text.remove_prefix(kByteOrderMark.size());
  }
  return text;
}

std::string ListOf(const std::set<std::string>& names) {
  std::string list;
  for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
  return list;
}

namespace {

// Builds the YamlNode tree of one document from yaml-cpp's parser events and
// refuses what hush's files have no use for: aliases and anchors, tags, keys
// that are not scalars, nesting deeper than limits::kNesting, a second document.
class TreeBuilder : public YAML::EventHandler {
 public:
  TreeBuilder(const std::filesystem::path& file, std::string_view text, const std::string& kind)
      : file_(file), text_(text), kind_(kind) {}

  // The document's root; nullopt for a stream without a document.
  std::optional<YamlNode>& root() { return root_; }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (documents_++ > 0) {
      Fail(mark, "a " + kind_ + " holds one YAML document; a second one starts here");
    }
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    YamlNode node = Start(mark, "", anchor, YamlNode::Kind::kNull);
    // yaml-cpp marks an empty value at the next token: go back over the
    // white space to the `key:` or `-` that introduced it.
    const size_t next = std::min(node.offset, text_.size());
    size_t k = next;
    while (k > 0 && std::isspace(static_cast<unsigned char>(text_[k - 1]))) --k;
    node.line = std::max(
        1, node.line - static_cast<int>(std::count(text_.begin() + k, text_.begin() + next, '\n')));
    // Its column: just after that `key:` or `-` (npos + 1 is 0: the first line).
    const size_t line_start = k == 0 ? 0 : text_.find_last_of('\n', k - 1) + 1;
    node.column = 1 + static_cast<int>(k - line_start);
    Add(std::move(node));
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    Fail(mark, "YAML aliases (*name) are not supported in " + kind_ + "s; write the value out");
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    YamlNode node = Start(mark, tag, anchor, YamlNode::Kind::kScalar);
    node.plain = tag == "?";
    node.scalar = value;
    if (node.plain && (value == "~" || value == "null" || value == "Null" || value == "NULL")) {
      node.kind = YamlNode::Kind::kNull;
    }
    Add(std::move(node));
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(Start(mark, tag, anchor, YamlNode::Kind::kSequence));
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Open(Start(mark, tag, anchor, YamlNode::Kind::kMap));
  }
  void OnMapEnd() override { Close(); }

 private:
  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& message) const {
    throw WorldError(file_, std::max(1, mark.line + 1), message);
  }

  // A node at `mark`; tags other than the non-specific ones (none, `!`) and
  // anchors are refused.
  YamlNode Start(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                 YamlNode::Kind kind) const {
    if (anchor != YAML::NullAnchor) {
      Fail(mark, "YAML anchors (&name) are not supported in " + kind_ + "s");
    }
    if (!tag.empty() && tag != "?" && tag != "!") {
      Fail(mark, "YAML tags (" + Quoted(tag) + ") are not supported in " + kind_ + "s");
    }
    YamlNode node;
    node.kind = kind;
    node.line = std::max(1, mark.line + 1);
    node.column = std::max(1, mark.column + 1);
    node.offset = static_cast<size_t>(std::max(0, mark.pos));
    return node;
  }

  void Open(YamlNode node) {
    if (open_.size() >= static_cast<size_t>(limits::kNesting)) {
      throw WorldError(file_, node.line,
                       "nested deeper than " + std::to_string(limits::kNesting) + " levels");
    }
    open_.push_back(std::move(node));
  }
  void Close() {
    YamlNode node = std::move(open_.back());
    open_.pop_back();
    Add(std::move(node));
  }
  void Add(YamlNode node) {
    if (open_.empty()) {
      root_ = std::move(node);
      return;
    }
    YamlNode& parent = open_.back();
    const bool is_key = parent.kind == YamlNode::Kind::kMap && parent.items.size() % 2 == 0;
    if (is_key && node.kind != YamlNode::Kind::kScalar) {
      throw WorldError(file_, node.line, "mapping keys must be names");
    }
    parent.items.push_back(std::move(node));
  }

  const std::filesystem::path& file_;
  std::string_view text_;
  const std::string& kind_;  // "world file", for messages
  int documents_ = 0;
  std::vector<YamlNode> open_;  // the collections being built, innermost last
  std::optional<YamlNode> root_;
};

// The text as a whole: its size, UTF-8, no control characters.
void CheckText(std::string_view text, const std::filesystem::path& file, const std::string& kind) {
  const auto FailAt = [&](int line, const std::string& message) {
    throw WorldError(file, line, message);
  };
  if (text.size() > limits::kFileBytes) {
    FailAt(WorldError::kWholeFile,
           kind + " is larger than " + std::to_string(limits::kFileBytes >> 20) + " MiB");
  }
  const size_t invalid = FindInvalidUtf8(text);
  if (invalid != std::string_view::npos) {
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02x", static_cast<unsigned char>(text[invalid]));
    FailAt(LineOf(text, invalid), kind + " is not UTF-8 text (byte " + byte + ")");
  }
  // Carriage returns only as part of CR LF line ends.
  for (size_t from = 0; from < text.size(); ++from) {
    const size_t at = FindControlCharacter(text.substr(from), true);
    if (at == std::string_view::npos) break;
    from += at;
    if (text[from] == '\r' && from + 1 < text.size() && text[from + 1] == '\n') continue;
    FailAt(LineOf(text, from), kind + " holds the control character " + CodePointAt(text, from) +
                                   " (" + kind + "s are plain text)");
  }
}

// What to add to a syntax error at `line` (1-based) whose line, or the one
// before it, is indented with a tab: YAML forbids tabs there, and yaml-cpp's
// message does not say so.
std::string TabHint(std::string_view text, int line) {
  size_t begin = 0;
  for (int k = 1; k < line - 1 && begin != std::string_view::npos; ++k) {
    begin = text.find('\n', begin);
    if (begin != std::string_view::npos) ++begin;
  }
  for (int k = std::max(1, line - 1); k <= line && begin < text.size(); ++k) {
    const size_t end = std::min(text.find('\n', begin), text.size());
    const std::string_view row = text.substr(begin, end - begin);
    const size_t indent = row.find_first_not_of(" \t");
    if (row.substr(0, indent).find('\t') != std::string_view::npos) {
      return "; line " + std::to_string(k) +
             " is indented with a tab, which YAML does not allow: indent with spaces";
    }
    begin = end + 1;
  }
  return "";
}

YamlNode ReadTree(std::string_view text, const std::filesystem::path& file,
                  const std::string& kind) {
  const auto FailAt = [&](int line, const std::string& message) {
    throw WorldError(file, line, message);
  };
  TreeBuilder builder(file, text, kind);
  try {
    std::istringstream stream{std::string(text)};
    YAML::Parser parser(stream);
    while (parser.HandleNextDocument(builder)) {
    }
  } catch (const YAML::Exception& e) {
    const int line = std::max(1, e.mark.line + 1);
    FailAt(line, "YAML syntax error: " + e.msg + TabHint(text, line));
  }
  if (!builder.root() || builder.root()->kind == YamlNode::Kind::kNull) {
    FailAt(1, kind + " is empty");
  }
  return std::move(*builder.root());
}

}  // namespace

std::string ReadInputFile(const std::filesystem::path& path, const std::string& kind) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw WorldError(path, WorldError::kWholeFile,
                     "cannot read the " + kind + ": it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw WorldError(path, WorldError::kWholeFile,
                     "cannot open the " + kind + ": " + std::strerror(errno));
  }
  std::string text(limits::kFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw WorldError(path, WorldError::kWholeFile, "cannot read the " + kind);
  text.resize(static_cast<size_t>(in.gcount()));
  return text;
}

YamlNode ReadYamlDocument(std::string_view text, const std::filesystem::path& file,
                          const std::string& kind) {
  CheckText(text, file, kind);
  return ReadTree(WithoutByteOrderMark(text), file, kind);
}

}  // namespace hush
