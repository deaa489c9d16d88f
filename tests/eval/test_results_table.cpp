#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "reefmap/eval/table/results_table.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

const double kNaN = std::nan("");

ResultsTable SmallTable() {
  ResultsTable table;
  table.key_headers = {"dataset", "method"};
  table.columns = {{"accuracy", "cm", MetricDirection::kLowerIsBetter, 2},
                   {"completeness", "%", MetricDirection::kHigherIsBetter, 1}};
  table.rows = {{{"room", "surfel"}, {{1.0, 1.2}, {90.0, 92.0}}},
                {{"room", "octomap"}, {{2.0}, {95.0, 97.0, 96.0}}},
                {{"room", "voxel_5cm"}, {{}, {kNaN, 80.0}}}};
  return table;
}

// The rows average different numbers of seeds (2, 3 and 1 values at most), so each ends with
// its count; BestIsBoldPerDatasetGroupNotAcrossDatasets has none, all rows having one seed.
TEST(ResultsTable, MarkdownBoldsTheBestMeanPerColumn) {
  const std::string expected =
      "| dataset | method | accuracy [cm] ↓ | completeness [%] ↑ | seeds |\n"
      "|---|---|---:|---:|---:|\n"
      "| room | surfel | **1.10 ± 0.14** | 91.0 ± 1.4 | 2 |\n"
      "| room | octomap | 2.00 | **96.0 ± 1.0** | 3 |\n"
      "| room | voxel_5cm | – | 80.0 | 1 |\n";
  EXPECT_EQ(RenderTable(SmallTable(), TableFormat::kMarkdown), expected);
}

TEST(ResultsTable, BestIsBoldPerDatasetGroupNotAcrossDatasets) {
  ResultsTable table;
  table.key_headers = {"dataset", "method"};
  table.columns = {{"accuracy", "cm", MetricDirection::kLowerIsBetter, 1}};
  // The reef is harder for everyone: per dataset, each has its own winner.
  table.rows = {{{"room", "surfel"}, {{1.0}}},
                {{"room", "octomap"}, {{2.0}}},
                {{"reef", "surfel"}, {{4.0}}},
                {{"reef", "octomap"}, {{3.0}}},
                {{"flat", "surfel"}, {{5.0}}}};  // alone in its group: not bold
  table.group_key_count = 1;
  EXPECT_EQ(RenderTable(table, TableFormat::kMarkdown),
            "| dataset | method | accuracy [cm] ↓ |\n"
            "|---|---|---:|\n"
            "| room | surfel | **1.0** |\n"
            "| room | octomap | 2.0 |\n"
            "| reef | surfel | 4.0 |\n"
            "| reef | octomap | **3.0** |\n"
            "| flat | surfel | 5.0 |\n");
  // A row without any value (all dashes) does not make the counts mixed.
  table.rows.push_back({{"flat", "voxel"}, {{kNaN}}});
  EXPECT_EQ(RenderTable(table, TableFormat::kMarkdown).find("seeds"), std::string::npos);
  table.rows.pop_back();
  // One group over the whole table: only the overall best.
  table.group_key_count = 0;
  const std::string whole = RenderTable(table, TableFormat::kMarkdown);
  EXPECT_NE(whole.find("**1.0**"), std::string::npos);
  EXPECT_EQ(whole.find("**3.0**"), std::string::npos);
}

TEST(ResultsTable, LatexUsesBooktabsAndEscapes) {
  const std::string expected =
      "\\begin{tabular}{llrrr}\n"
      "\\toprule\n"
      "dataset & method & accuracy [cm] $\\downarrow$ & completeness [\\%] $\\uparrow$ & seeds \\\\\n"
      "\\midrule\n"
      "room & surfel & \\textbf{1.10 $\\pm$ 0.14} & 91.0 $\\pm$ 1.4 & 2 \\\\\n"
      "room & octomap & 2.00 & \\textbf{96.0 $\\pm$ 1.0} & 3 \\\\\n"
      "room & voxel\\_5cm & -- & 80.0 & 1 \\\\\n"
      "\\bottomrule\n"
      "\\end{tabular}\n";
  EXPECT_EQ(RenderTable(SmallTable(), TableFormat::kLatex), expected);
}

TEST(ResultsTable, LatexSeparatesDatasetGroupsAndNamesEachDatasetOnce) {
  ResultsTable table;
  table.key_headers = {"dataset", "method"};
  table.columns = {{"accuracy", "cm", MetricDirection::kLowerIsBetter, 1}};
  table.rows = {{{"room", "surfel"}, {{1.0}}},
                {{"room", "octomap"}, {{2.0}}},
                {{"reef", "surfel"}, {{4.0}}},
                {{"reef", "octomap"}, {{3.0}}}};
  table.group_key_count = 1;
  EXPECT_EQ(RenderTable(table, TableFormat::kLatex),
            "\\begin{tabular}{llr}\n\\toprule\n"
            "dataset & method & accuracy [cm] $\\downarrow$ \\\\\n\\midrule\n"
            "room & surfel & \\textbf{1.0} \\\\\n"
            " & octomap & 2.0 \\\\\n"
            "\\midrule\n"
            "reef & surfel & 4.0 \\\\\n"
            " & octomap & \\textbf{3.0} \\\\\n"
            "\\bottomrule\n\\end{tabular}\n");
}

TEST(ResultsTable, MacrosDefineEveryCellAsTheTablePrintsIt) {
  const std::string macros = RenderLatexMacros(SmallTable(), "demo");
  const auto has = [&macros](const std::string& line) {
    EXPECT_NE(macros.find(line + "\n"), std::string::npos) << line << "\nin\n" << macros;
  };
  // Means rounded to the column's decimals, the sample std, the seed count, a dash when empty.
  has("\\expandafter\\def\\csname reefmap@v@\\detokenize{demo/room/surfel/accuracy}\\endcsname{1.10}");
  has("\\expandafter\\def\\csname reefmap@s@\\detokenize{demo/room/surfel/accuracy}\\endcsname{0.14}");
  has("\\expandafter\\def\\csname reefmap@n@\\detokenize{demo/room/surfel/accuracy}\\endcsname{2}");
  has("\\expandafter\\def\\csname reefmap@v@\\detokenize{demo/room/octomap/completeness}\\endcsname{96.0}");
  has("\\expandafter\\def\\csname reefmap@v@\\detokenize{demo/room/voxel_5cm/accuracy}\\endcsname{--}");
  has("\\expandafter\\def\\csname reefmap@n@\\detokenize{demo/room/voxel_5cm/completeness}\\endcsname{1}");
  has("\\providecommand{\\reefmapvalue}[3]{\\reefmapcell{v}{#1}{#2}{#3}}");
  std::size_t definitions = 0;
  for (std::size_t at = macros.find("\\expandafter\\def"); at != std::string::npos;
       at = macros.find("\\expandafter\\def", at + 1)) {
    ++definitions;
  }
  EXPECT_EQ(definitions, 3u * 2u * 3u);  // rows × columns × (value, std, seeds)

  ResultsTable bad = SmallTable();
  bad.rows[0].keys[1] = "surfel{2}";
  testing::ExpectInputError([&] { RenderLatexMacros(bad, "demo"); }, {"row key", "surfel{2}"});
  testing::ExpectInputError([&] { RenderLatexMacros(SmallTable(), "50%"); }, {"table name", "50%"});
}

TEST(ResultsTable, CsvKeepsFullPrecisionAndSeedCounts) {
  const std::string expected =
      "dataset,method,accuracy [cm] mean,accuracy [cm] std,accuracy [cm] n,"
      "completeness [%] mean,completeness [%] std,completeness [%] n\n"
      "room,surfel,1.1,0.1414213562,2,91,1.414213562,2\n"
      "room,octomap,2,0,1,96,1,3\n"
      "room,voxel_5cm,,,0,80,0,1\n";
  EXPECT_EQ(RenderTable(SmallTable(), TableFormat::kCsv), expected);
}

TEST(ResultsTable, TiesAfterRoundingAreAllBoldAndASingleRowIsNot) {
  ResultsTable table;
  table.key_headers = {"method"};
  table.columns = {{"iou", "", MetricDirection::kHigherIsBetter, 2}};
  table.rows = {{{"a"}, {{0.801}}}, {{"b"}, {{0.799}}}, {{"c"}, {{0.5}}}};
  EXPECT_EQ(RenderTable(table, TableFormat::kMarkdown),
            "| method | iou ↑ |\n|---|---:|\n| a | **0.80** |\n| b | **0.80** |\n| c | 0.50 |\n");
  table.rows.resize(1);
  EXPECT_EQ(RenderTable(table, TableFormat::kMarkdown), "| method | iou ↑ |\n|---|---:|\n| a | 0.80 |\n");
}

TEST(ResultsTable, MalformedRowNamesTheRow) {
  ResultsTable table = SmallTable();
  table.rows[1].values.pop_back();
  testing::ExpectInputError([&] { RenderTable(table, TableFormat::kCsv); },
                            {"rows[1]", "1 value lists for 2 columns"});
}

TEST(ResultsTable, WriteTableIsAtomic) {
  testing::TempDir dir;
  const auto file = dir / "table.md";
  WriteTable(file, SmallTable(), TableFormat::kMarkdown);
  EXPECT_EQ(testing::ReadTextFile(file), RenderTable(SmallTable(), TableFormat::kMarkdown));
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
}

}  // namespace
}  // namespace reefmap
