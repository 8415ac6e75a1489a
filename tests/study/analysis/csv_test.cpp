// Issue 31: CSV text cells (study/analysis/csv.h). A comma, quote or newline in a name stays
// inside its cell (RFC 4180), a cell a spreadsheet would read as a formula is neutralised, and
// numbers are left as they are.
#include "study/analysis/csv.h"

#include <gtest/gtest.h>

namespace drumseg::analysis {
namespace {

TEST(Csv, TextCellsAreQuotedAndFormulasNeutralised) {
  EXPECT_EQ(csvText("plain name.png"), "plain name.png");
  EXPECT_EQ(csvText("a,b.png"), "\"a,b.png\"");
  EXPECT_EQ(csvText("say \"x\""), "\"say \"\"x\"\"\"");
  EXPECT_EQ(csvText("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csvText("cr\rhere"), "\"cr\rhere\"");
  EXPECT_EQ(csvText("=HYPERLINK(\"http://x\",\"y\")"), "\"'=HYPERLINK(\"\"http://x\"\",\"\"y\"\")\"");
  for (const char* f : {"+1", "-2", "@SUM(A1)", "\tx", "\rx"}) EXPECT_EQ(csvText(f).find('\''), f[0] == '\r' ? 1u : 0u) << f;
  EXPECT_EQ(csvText(""), "");
  EXPECT_EQ(csvText("rpm=2 ratio=1/3"), "rpm=2 ratio=1/3");  // only a leading = is a formula
}

TEST(Csv, WrittenCellsReadBackAsTheSameCells) {
  const std::vector<std::string> names = {"a,b.png", "two\nlines.png", "=cmd|' /C calc'!A0", "q\"uote", "", "x\r\n"};
  std::string text = "image,value\n";
  for (const auto& n : names) text += csvText(n) + ",-0.05\n";
  const auto rows = parseCsv(text);
  ASSERT_EQ(rows.size(), names.size() + 1);
  for (std::size_t i = 0; i < names.size(); ++i) {
    ASSERT_EQ(rows[i + 1].size(), 2u) << i;
    EXPECT_EQ(rows[i + 1][0], csvTextReadBack(names[i])) << i;
    EXPECT_EQ(rows[i + 1][1], "-0.05");  // a number is not neutralised
  }
  EXPECT_EQ(rows[3][0], "'=cmd|' /C calc'!A0");
}

TEST(Csv, ReaderRefusesMalformedQuoting) {
  EXPECT_THROW(parseCsv("a\"b\n"), std::invalid_argument);
  EXPECT_THROW(parseCsv("\"a\"b\n"), std::invalid_argument);
  EXPECT_THROW(parseCsv("\"open\n"), std::invalid_argument);
  EXPECT_EQ(parseCsv("a,b\r\nc,\n"), (std::vector<std::vector<std::string>>{{"a", "b"}, {"c", ""}}));
  EXPECT_EQ(parseCsv("\"\"\n"), (std::vector<std::vector<std::string>>{{""}}));
}

}  // namespace
}  // namespace drumseg::analysis
