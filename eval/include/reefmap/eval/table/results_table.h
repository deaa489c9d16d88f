#pragma once
// Results tables for papers: rows (e.g. dataset × method) × metric columns, each cell the values
// of one metric over seeds, rendered as mean ± std (SummariseOverSeeds, distribution_stats.h)
// with the best value per column in bold and the unit in the header, as Markdown, LaTeX
// (booktabs) or CSV.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "reefmap/core/status.h"
#include "reefmap/eval/metric_types.h"

namespace reefmap {

struct TableColumn {
  std::string name;  // metric name shown in the header, e.g. "accuracy"
  std::string unit;  // shown as "name [unit]"; empty for unitless metrics
  MetricDirection direction = MetricDirection::kLowerIsBetter;  // which value is bold
  int decimals = 3;  // digits after the decimal point (Markdown and LaTeX; CSV keeps all)
};

struct TableRow {
  std::vector<std::string> keys;            // one per ResultsTable::key_headers
  std::vector<std::vector<double>> values;  // per column, the values over seeds; NaN = missing
};

struct ResultsTable {
  std::vector<std::string> key_headers;  // leading text columns, e.g. {"dataset", "method"}
  std::vector<TableColumn> columns;
  std::vector<TableRow> rows;
  // Rows whose first group_key_count keys are equal form a group (e.g. 1: one dataset), and the
  // best value is bold within each group: methods compete on the same data, not across
  // datasets. 0: the whole table is one group.
  std::size_t group_key_count = 0;

  // Row shapes match the headers and columns, decimals in [0, 12]; the message names the row.
  Status Validate() const;
};

// The table as text. LaTeX tables with row groups separate the groups by a rule and print the
// group's keys (e.g. the dataset) on its first row only. Markdown and LaTeX print "mean ± std" (just the mean for one seed, a dash
// for none) rounded to the column's decimals; the best rounded mean of a column within a row
// group (group_key_count) is bold in every row of the group that reaches it, when at least two
// rows of the group have a value. When the rows average different numbers of seeds (a sweep
// stopped part way), Markdown and LaTeX end each row with a "seeds" column: its most values in
// any column. CSV prints per metric the
// columns "<name> [unit] mean", "… std" and "… n" at full precision, without markup.
// Throws InputError when the table is invalid.
std::string RenderTable(const ResultsTable& table, TableFormat format);

// Every cell of the table as LaTeX definitions, so sentences quote the numbers of the tables
// rather than typing them: \reefmapvalue{name}{room/surfel}{F@2cm} expands to the cell's mean
// exactly as the table prints it (the column's decimals, "--" when missing), \reefmapstd to its
// std over seeds, \reefmapseeds to the number of seeds; the row key joins the row's keys with
// "/". An undefined cell stops LaTeX with an error naming it. Several files (one per table,
// each with its own name) can be \input together. Throws InputError when the table is
// invalid or a name or key holds one of \ { } % #.
std::string RenderLatexMacros(const ResultsTable& table, const std::string& name);

// Writes RenderTable atomically; throws InputError naming the file when it cannot be written.
void WriteTable(const std::filesystem::path& file, const ResultsTable& table, TableFormat format);

}  // namespace reefmap
