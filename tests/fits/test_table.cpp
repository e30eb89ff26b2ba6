// Table: CSV parsing (quotes, CRLF, empty cells), numeric where, numbers(), and skipping
// rows whose y the run did not measure.
#include <gtest/gtest.h>

#include <sstream>

#include "fits/fits.hpp"

using namespace jamflow::fits;

namespace {
Table parse(const std::string& text) {
  std::istringstream in(text);
  return Table::read_csv(in);
}
}  // namespace

TEST(Table, ParsesQuotesAndCrlf) {
  const Table t = parse("id,measure,phi\r\nab,\"stress;contacts\",0.8\r\ncd,\"a,\"\"b\"\"\",0.81\r\n");
  ASSERT_EQ(t.columns.size(), 3u);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0][1], "stress;contacts");
  EXPECT_EQ(t.rows[1][1], "a,\"b\"");
  EXPECT_EQ(t.numbers("phi"), (std::vector<double>{0.8, 0.81}));
  EXPECT_TRUE(t.has("measure"));
  EXPECT_FALSE(t.has("P_star"));
}

TEST(Table, RaggedRowIsAnError) {
  EXPECT_THROW(parse("a,b\n1,2,3\n"), std::runtime_error);
  EXPECT_THROW(parse(""), std::runtime_error);
  EXPECT_THROW(Table::read_csv_file("/nonexistent/table.csv"), std::runtime_error);
}

TEST(Table, WhereComparesNumbersNumerically) {
  const Table t = parse("e,dispersity\n0.9,bi\n0.90,mono\n0.99,bi\n");
  EXPECT_EQ(t.where("e", "0.9").rows.size(), 2u);
  EXPECT_EQ(t.where("e", "9e-1").rows.size(), 2u);
  EXPECT_EQ(t.where("dispersity", "bi").rows.size(), 2u);
  EXPECT_EQ(t.where("e", "0.5").rows.size(), 0u);
  EXPECT_THROW(t.where("f", "1"), FitInputError);
}

TEST(Table, NumbersRejectsTextAndMissingColumns) {
  const Table t = parse("phi,P_star\n0.8,12\n0.81,\n");
  EXPECT_THROW(t.numbers("P_star"), FitInputError);  // empty cell is not a number
  EXPECT_THROW(t.numbers("eta_star"), FitInputError);
}

TEST(Table, RowsWithoutTheYValueAreSkipped) {
  std::string csv = "phi,P_star,P_star_err\n";
  // P_J* = 0.07/(0.8525 − φ)² exactly, 1% error bars; one unmeasured row.
  for (double phi : {0.80, 0.81, 0.82, 0.83, 0.84, 0.845}) {
    const double y = 0.07 / ((0.8525 - phi) * (0.8525 - phi));
    csv += std::to_string(phi) + "," + std::to_string(y) + "," + std::to_string(0.01 * y) + "\n";
  }
  csv += "0.835,,\n";
  FitRequest r;
  r.model = "P_J";
  r.window = {0.79, 0.85};
  const auto j = fit(parse(csv), r);
  EXPECT_EQ(j["n_points"], 6);
  EXPECT_EQ(j["rows_skipped"], 1);
  EXPECT_NEAR(j["phi_J"]["value"].get<double>(), 0.8525, 1e-5);  // exact data (6-digit cells)
}
