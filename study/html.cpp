#include "study/html.h"

namespace hush {

std::string HtmlEscaped(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string HtmlHead(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" +
         HtmlEscaped(title) +
         "</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:1400px}"
         "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:4px 8px;"
         "text-align:right}th{background:#eee}figure{display:inline-block;margin:8px;"
         "vertical-align:top}img{max-width:640px}figcaption{font-size:90%;color:#333}"
         "video{object-fit:contain;object-position:top;background:#1e2230}"
         "th.sortable{cursor:pointer;user-select:none}th.sortable:hover{background:#ddd}"
         "td{white-space:nowrap}td.text{text-align:left}img.wide{max-width:900px}div.scroll{"
         "overflow-x:auto}"
         "</style></head><body>\n";
}

std::string HtmlTable(const std::vector<std::vector<std::string>>& rows) {
  std::string html = "<table>\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    html += "<tr>";
    for (const std::string& cell : rows[r]) {
      html += (r == 0 ? "<th>" : "<td>") + HtmlEscaped(cell) + (r == 0 ? "</th>" : "</td>");
    }
    html += "</tr>\n";
  }
  return html + "</table>\n";
}

std::string MarkdownTable(const std::vector<std::vector<std::string>>& rows) {
  std::string text;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    text += "|";
    for (const std::string& cell : rows[r]) text += " " + cell + " |";
    text += "\n";
    if (r == 0) {
      text += "|";
      for (std::size_t c = 0; c < rows[r].size(); ++c) text += "---|";
      text += "\n";
    }
  }
  return text;
}

namespace {

// Sorts the rows of the table whose header cell was clicked by that
// column's data-sort values (else the text): numbers numerically, empty and
// '-' (no figure) last;
// a second click on the same column reverses.
constexpr char kSortScript[] = R"js(<script>
document.querySelectorAll('table.sortable').forEach(function (table) {
  var heads = table.querySelectorAll('th');
  heads.forEach(function (th, column) {
    th.addEventListener('click', function () {
      var body = table.tBodies[0];
      var rows = Array.prototype.slice.call(body.rows);
      var down = th.getAttribute('aria-sort') === 'ascending';
      heads.forEach(function (h) { h.removeAttribute('aria-sort'); });
      th.setAttribute('aria-sort', down ? 'descending' : 'ascending');
      function key(row) {
        var cell = row.cells[column];
        var v = cell.hasAttribute('data-sort') ? cell.getAttribute('data-sort') : cell.textContent;
        v = v.trim();
        return v === '-' ? '' : v;  // no figure: last, as empty
      }
      rows.sort(function (a, b) {
        var x = key(a), y = key(b);
        if (x === '' || y === '') return (x === '') - (y === '');
        var nx = Number(x), ny = Number(y);
        var order = (!isNaN(nx) && !isNaN(ny)) ? nx - ny : x.localeCompare(y);
        return down ? -order : order;
      });
      rows.forEach(function (row) { body.appendChild(row); });
    });
  });
});
</script>
)js";

std::string CellHtml(const HtmlCell& cell) {
  const bool numeric = !cell.sort_value.empty();
  std::string html =
      numeric ? "<td data-sort=\"" + HtmlEscaped(cell.sort_value) + "\">" : "<td class=\"text\">";
  if (!cell.href.empty()) {
    html += "<a href=\"" + HtmlEscaped(cell.href) + "\">" + HtmlEscaped(cell.text) + "</a>";
  } else {
    html += HtmlEscaped(cell.text);
  }
  return html + "</td>";
}

}  // namespace

std::string SortableHtmlTable(const std::vector<std::string>& header,
                              const std::vector<std::vector<HtmlCell>>& rows) {
  std::string html = "<table class=\"sortable\">\n<thead><tr>";
  for (const std::string& name : header) {
    html += "<th class=\"sortable\" title=\"sort by " + HtmlEscaped(name) + "\">" +
            HtmlEscaped(name) + "</th>";
  }
  html += "</tr></thead>\n<tbody>\n";
  for (const std::vector<HtmlCell>& row : rows) {
    html += "<tr>";
    for (const HtmlCell& cell : row) html += CellHtml(cell);
    html += "</tr>\n";
  }
  return html + "</tbody>\n</table>\n" + kSortScript;
}

std::string WarningsHtml(const std::vector<std::string>& warnings) {
  if (warnings.empty()) return "";
  std::string html =
      "<div class=\"warnings\" role=\"alert\" style=\"background:#fff3cd;border:2px solid "
      "#d39e00;border-left:10px solid #d39e00;border-radius:4px;padding:0.8em 1.2em;"
      "margin:1em 0;color:#533f03\">\n<strong style=\"font-size:120%\">&#9888; " +
      std::to_string(warnings.size()) + (warnings.size() == 1 ? " warning" : " warnings") +
      ": read before the figures</strong>\n<ul>\n";
  for (const std::string& warning : warnings) html += "<li>" + HtmlEscaped(warning) + "</li>\n";
  return html + "</ul>\n</div>\n";
}

std::string WarningsMarkdown(const std::vector<std::string>& warnings) {
  if (warnings.empty()) return "";
  std::string text = "## Warnings\n\n";
  for (const std::string& warning : warnings) text += "- **Warning:** " + warning + "\n";
  return text + "\n";
}

}  // namespace hush
