// The pieces of hush's pages (a run's index.html, a sweep's
// results/index.html) and of their Markdown twins (summary.md): escaping,
// tables, the warnings box. The pages are self-contained files: styles and
// scripts inline, nothing fetched from a network.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace hush {

// `text` with <, >, & and " escaped for HTML text and attribute values.
std::string HtmlEscaped(std::string_view text);

// "<!DOCTYPE html>" through "<body>": the title and the pages' shared style.
std::string HtmlHead(const std::string& title);

// A table of text cells, the first row the header.
std::string HtmlTable(const std::vector<std::vector<std::string>>& rows);
std::string MarkdownTable(const std::vector<std::vector<std::string>>& rows);

// A cell of a sortable table: its text, the value it sorts by (a number, or
// empty to sort by the text) and an optional link.
struct HtmlCell {
  std::string text;
  std::string sort_value{};
  std::string href{};
};

// A table whose rows sort by any column on a click of its header (again:
// reversed), by an inline script: numbers as numbers, empty cells last.
std::string SortableHtmlTable(const std::vector<std::string>& header,
                              const std::vector<std::vector<HtmlCell>>& rows);

// The warnings box at the top of a page ("" without warnings): amber, a bold
// title with the count, one item per warning, styled inline.
std::string WarningsHtml(const std::vector<std::string>& warnings);
// summary.md's warnings section ("" without warnings).
std::string WarningsMarkdown(const std::vector<std::string>& warnings);

}  // namespace hush
