#include "reefmap/eval/table/results_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include "reefmap/datasets/io/tum_files.h"
#include "reefmap/eval/stats/distribution_stats.h"

namespace reefmap {
namespace {

std::string Header(const TableColumn& column) {
  return column.unit.empty() ? column.name : column.name + " [" + column.unit + "]";
}

std::string Fixed(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  double rounded = std::round(value * scale) / scale;
  if (rounded == 0.0) rounded = 0.0;  // no "-0.00"
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, rounded);
  return buffer;
}

std::string Full(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.10g", value);
  return buffer;
}

// The group of each row: rows sharing their first group_key_count keys, numbered in order of
// first appearance.
std::vector<std::size_t> RowGroups(const ResultsTable& table) {
  std::vector<std::vector<std::string>> seen;
  std::vector<std::size_t> group(table.rows.size());
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const std::vector<std::string>& keys = table.rows[r].keys;
    const std::vector<std::string> prefix(
        keys.begin(), keys.begin() + std::min(table.group_key_count, keys.size()));
    const auto it = std::find(seen.begin(), seen.end(), prefix);
    group[r] = static_cast<std::size_t>(it - seen.begin());
    if (it == seen.end()) seen.push_back(prefix);
  }
  return group;
}

// best[g][c]: the rounded best mean of column c in row group g, or nullopt when fewer than two
// rows of the group have a value.
using BestValues = std::vector<std::vector<std::optional<double>>>;

BestValues BestPerGroupAndColumn(const ResultsTable& table, const std::vector<std::size_t>& group) {
  const std::size_t groups =
      group.empty() ? 0 : *std::max_element(group.begin(), group.end()) + 1;
  BestValues best(groups, std::vector<std::optional<double>>(table.columns.size()));
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    const TableColumn& column = table.columns[c];
    const double scale = std::pow(10.0, column.decimals);
    std::vector<std::size_t> rows_with_value(groups, 0);
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      const SeedSummary s = SummariseOverSeeds(table.rows[r].values[c]);
      if (s.count == 0) continue;
      std::optional<double>& b = best[group[r]][c];
      ++rows_with_value[group[r]];
      const double rounded = std::round(s.mean * scale);
      const bool better = !b || (column.direction == MetricDirection::kLowerIsBetter
                                     ? rounded < *b
                                     : rounded > *b);
      if (better) b = rounded;
    }
    for (std::size_t g = 0; g < groups; ++g) {
      if (rows_with_value[g] < 2) best[g][c].reset();
    }
  }
  return best;
}

// Which cells are bold: bold[r][c].
std::vector<std::vector<bool>> BoldCells(const ResultsTable& table) {
  const std::vector<std::size_t> group = RowGroups(table);
  const BestValues best = BestPerGroupAndColumn(table, group);
  std::vector<std::vector<bool>> bold(table.rows.size(),
                                      std::vector<bool>(table.columns.size(), false));
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      const SeedSummary s = SummariseOverSeeds(table.rows[r].values[c]);
      const std::optional<double>& b = best[group[r]][c];
      bold[r][c] = s.count > 0 && b &&
                   std::round(s.mean * std::pow(10.0, table.columns[c].decimals)) == *b;
    }
  }
  return bold;
}

struct Markup {
  std::string plus_minus, missing, bold_open, bold_close;
};

// The seeds each row averages (its most values in any column), when the rows differ in it (a
// sweep stopped part way): Markdown and LaTeX then end every row with them, as a "seeds" column.
// Empty when every row with a value has the same count (a row without any, all dashes, says
// so itself).
std::vector<std::size_t> MixedSeedCounts(const ResultsTable& table) {
  std::vector<std::size_t> counts;
  std::set<std::size_t> distinct;
  for (const TableRow& row : table.rows) {
    std::size_t n = 0;
    for (const std::vector<double>& values : row.values) n = std::max(n, SummariseOverSeeds(values).count);
    counts.push_back(n);
    if (n > 0) distinct.insert(n);
  }
  return distinct.size() > 1 ? counts : std::vector<std::size_t>();
}

// "mean ± std" of row r, column c, bold when it is its group's best.
std::string FormatCell(const ResultsTable& table, std::size_t r, std::size_t c,
                       const std::vector<std::vector<bool>>& bold, const Markup& markup) {
  const TableColumn& column = table.columns[c];
  const SeedSummary s = SummariseOverSeeds(table.rows[r].values[c]);
  if (s.count == 0) return markup.missing;
  std::string text = Fixed(s.mean, column.decimals);
  if (s.count > 1) text += markup.plus_minus + Fixed(s.std_dev, column.decimals);
  return bold[r][c] ? markup.bold_open + text + markup.bold_close : text;
}

std::string EscapeMarkdown(const std::string& text) {
  std::string out;
  for (char ch : text) {
    if (ch == '|') out += '\\';
    out += ch;
  }
  return out;
}

std::string EscapeLatex(const std::string& text) {
  std::string out;
  for (char ch : text) {
    switch (ch) {
      case '\\': out += "\\textbackslash{}"; break;
      case '~': out += "\\textasciitilde{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '&': case '%': case '$': case '#': case '_': case '{': case '}':
        out += '\\';
        out += ch;
        break;
      default: out += ch;
    }
  }
  return out;
}

std::string EscapeCsv(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char ch : text) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

std::string RenderMarkdown(const ResultsTable& table) {
  const auto bold = BoldCells(table);
  const std::vector<std::size_t> seeds = MixedSeedCounts(table);
  const Markup markup{" ± ", "–", "**", "**"};
  std::ostringstream out;
  out << '|';
  for (const std::string& key : table.key_headers) out << ' ' << EscapeMarkdown(key) << " |";
  for (const TableColumn& column : table.columns) {
    out << ' ' << EscapeMarkdown(Header(column))
        << (column.direction == MetricDirection::kLowerIsBetter ? " ↓" : " ↑") << " |";
  }
  if (!seeds.empty()) out << " seeds |";
  out << "\n|";
  for (std::size_t k = 0; k < table.key_headers.size(); ++k) out << "---|";
  for (std::size_t c = 0; c < table.columns.size(); ++c) out << "---:|";
  if (!seeds.empty()) out << "---:|";
  out << '\n';
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    out << '|';
    for (const std::string& key : table.rows[r].keys) out << ' ' << EscapeMarkdown(key) << " |";
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      out << ' ' << FormatCell(table, r, c, bold, markup) << " |";
    }
    if (!seeds.empty()) out << ' ' << seeds[r] << " |";
    out << '\n';
  }
  return out.str();
}

std::string RenderLatex(const ResultsTable& table) {
  const auto bold = BoldCells(table);
  const std::vector<std::size_t> group = RowGroups(table);
  const std::vector<std::size_t> seeds = MixedSeedCounts(table);
  const Markup markup{" $\\pm$ ", "--", "\\textbf{", "}"};
  std::ostringstream out;
  out << "\\begin{tabular}{" << std::string(table.key_headers.size(), 'l')
      << std::string(table.columns.size() + (seeds.empty() ? 0 : 1), 'r') << "}\n\\toprule\n";
  std::vector<std::string> cells;
  for (const std::string& key : table.key_headers) cells.push_back(EscapeLatex(key));
  for (const TableColumn& column : table.columns) {
    cells.push_back(EscapeLatex(Header(column)) +
                    (column.direction == MetricDirection::kLowerIsBetter ? " $\\downarrow$"
                                                                         : " $\\uparrow$"));
  }
  if (!seeds.empty()) cells.push_back("seeds");
  const auto emit_row = [&out](const std::vector<std::string>& row) {
    for (std::size_t i = 0; i < row.size(); ++i) out << (i ? " & " : "") << row[i];
    out << " \\\\\n";
  };
  emit_row(cells);
  out << "\\midrule\n";
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    // Row groups (one dataset) are separated by a rule and name their keys once.
    const bool continues_group =
        table.group_key_count > 0 && r > 0 && group[r] == group[r - 1];
    if (table.group_key_count > 0 && r > 0 && !continues_group) out << "\\midrule\n";
    cells.clear();
    for (std::size_t k = 0; k < table.rows[r].keys.size(); ++k) {
      cells.push_back(continues_group && k < table.group_key_count
                          ? std::string()
                          : EscapeLatex(table.rows[r].keys[k]));
    }
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      cells.push_back(FormatCell(table, r, c, bold, markup));
    }
    if (!seeds.empty()) cells.push_back(std::to_string(seeds[r]));
    emit_row(cells);
  }
  out << "\\bottomrule\n\\end{tabular}\n";
  return out.str();
}

std::string RenderCsv(const ResultsTable& table) {
  std::ostringstream out;
  std::vector<std::string> cells;
  for (const std::string& key : table.key_headers) cells.push_back(EscapeCsv(key));
  for (const TableColumn& column : table.columns) {
    for (const char* suffix : {" mean", " std", " n"}) {
      cells.push_back(EscapeCsv(Header(column) + suffix));
    }
  }
  const auto emit_row = [&out](const std::vector<std::string>& row) {
    for (std::size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << row[i];
    out << '\n';
  };
  emit_row(cells);
  for (const TableRow& row : table.rows) {
    cells.clear();
    for (const std::string& key : row.keys) cells.push_back(EscapeCsv(key));
    for (const std::vector<double>& values : row.values) {
      const SeedSummary s = SummariseOverSeeds(values);
      cells.push_back(s.count ? Full(s.mean) : "");
      cells.push_back(s.count ? Full(s.std_dev) : "");
      cells.push_back(std::to_string(s.count));
    }
    emit_row(cells);
  }
  return out.str();
}

// A key of a macro: detokenized by TeX, so only its own braces, comment and parameter
// characters and backslashes could break the file.
void CheckMacroKey(const std::string& key, const std::string& what) {
  if (key.find_first_of("\\{}%#") != std::string::npos || key.empty()) {
    throw InputError("macros: " + what + " '" + key +
                     "' is empty or holds one of \\ { } % # (it names a LaTeX macro)");
  }
}

}  // namespace

std::string RenderLatexMacros(const ResultsTable& table, const std::string& name) {
  table.Validate().WithContext("results table: ").ThrowIfError();
  CheckMacroKey(name, "table name");
  std::ostringstream out;
  out << "% Every cell of the results table '" << name
      << "', written by reefmap table --format macros.\n"
         "% \\reefmapvalue{" << name
      << "}{<row keys joined by />}{<column>}: the mean as the table prints it;\n"
         "% \\reefmapstd{...}: the std over seeds; \\reefmapseeds{...}: the number of seeds.\n"
         "% An undefined key stops LaTeX with an error naming it.\n"
         "\\providecommand{\\reefmapcell}[4]{\\ifcsname reefmap@#1@\\detokenize{#2/#3/#4}\\endcsname"
         "\\csname reefmap@#1@\\detokenize{#2/#3/#4}\\endcsname\\else"
         "\\PackageError{reefmap}{no table cell #2 / #3 / #4 (#1)}{Regenerate the macros "
         "files, or fix the key.}\\fi}\n"
         "\\providecommand{\\reefmapvalue}[3]{\\reefmapcell{v}{#1}{#2}{#3}}\n"
         "\\providecommand{\\reefmapstd}[3]{\\reefmapcell{s}{#1}{#2}{#3}}\n"
         "\\providecommand{\\reefmapseeds}[3]{\\reefmapcell{n}{#1}{#2}{#3}}\n";
  const auto define = [&out](const char* kind, const std::string& key, const std::string& value) {
    out << "\\expandafter\\def\\csname reefmap@" << kind << "@\\detokenize{" << key
        << "}\\endcsname{" << value << "}\n";
  };
  for (const TableRow& row : table.rows) {
    std::string row_key;
    for (const std::string& k : row.keys) {
      CheckMacroKey(k, "row key");
      row_key += (row_key.empty() ? "" : "/") + k;
    }
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      const TableColumn& column = table.columns[c];
      CheckMacroKey(column.name, "column");
      const SeedSummary s = SummariseOverSeeds(row.values[c]);
      const std::string key = name + "/" + row_key + "/" + column.name;
      define("v", key, s.count ? Fixed(s.mean, column.decimals) : "--");
      define("s", key, s.count ? Fixed(s.std_dev, column.decimals) : "--");
      define("n", key, std::to_string(s.count));
    }
  }
  return out.str();
}

Status ResultsTable::Validate() const {
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c].decimals < 0 || columns[c].decimals > 12) {
      return Status::Error("columns[" + std::to_string(c) + "] (" + columns[c].name +
                           "): decimals must be in [0, 12], got " +
                           std::to_string(columns[c].decimals));
    }
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].keys.size() != key_headers.size()) {
      return Status::Error("rows[" + std::to_string(r) + "] has " +
                           std::to_string(rows[r].keys.size()) + " keys for " +
                           std::to_string(key_headers.size()) + " key headers");
    }
    if (rows[r].values.size() != columns.size()) {
      return Status::Error("rows[" + std::to_string(r) + "] has " +
                           std::to_string(rows[r].values.size()) + " value lists for " +
                           std::to_string(columns.size()) + " columns");
    }
  }
  return Status::Ok();
}

std::string RenderTable(const ResultsTable& table, TableFormat format) {
  table.Validate().WithContext("results table: ").ThrowIfError();
  switch (format) {
    case TableFormat::kMarkdown: return RenderMarkdown(table);
    case TableFormat::kLatex: return RenderLatex(table);
    case TableFormat::kCsv: return RenderCsv(table);
  }
  return {};
}

void WriteTable(const std::filesystem::path& file, const ResultsTable& table, TableFormat format) {
  WriteFileAtomically(file, RenderTable(table, format));
}

}  // namespace reefmap
