// The CSV dialects of R and European spreadsheets (io/csv.h).
#include <catch2/catch.hpp>

#include "fdaqc/core/errors.h"
#include "fdaqc/io/csv.h"
#include "fdaqc/io/dataset.h"

using namespace fdaqc;
using namespace fdaqc::io;

TEST_CASE("csv: semicolon files with decimal commas read as numbers", "[io][csv]") {
  const CsvTable t = parse_csv("id;x;y\na;1,5;-0,25\nb;2;3e2\n", "eu.csv");
  CHECK(t.delimiter == ';');
  REQUIRE(t.rows.size() == 2);
  CHECK(t.rows[0].fields == std::vector<std::string>{"a", "1.5", "-0.25"});
  CHECK(t.rows[1].fields == std::vector<std::string>{"b", "2", "3e2"});
  // A first data line with decimal commas only: still ';'.
  CHECK(parse_csv("a;1,5;2,5\n", "x").delimiter == ';');
  // Comma-separated files keep commas as separators, and a comma in text is not touched.
  CHECK(parse_csv("id,x\na,1\n", "x").delimiter == ',');
  CHECK(parse_csv("id;name\na;Smith, J\n", "x", CsvHeader::kYes).rows[0].fields[1] == "Smith, J");
  // Tab-separated with decimal commas.
  CHECK(parse_csv("x\ty\n1,5\t2\n", "x").rows[0].fields[0] == "1.5");
}

TEST_CASE("csv: R write.csv row names are dropped but other unnamed columns are kept",
          "[io][csv]") {
  const CsvTable r = parse_csv("\"\",\"id\",\"x\"\n\"1\",\"a\",3\n\"2\",\"b\",4\n", "r.csv");
  CHECK(r.header == std::vector<std::string>{"id", "x"});
  CHECK(r.rows[1].fields == std::vector<std::string>{"b", "4"});
  const CsvTable other = parse_csv(",id,x\n7,a,3\n", "o.csv", CsvHeader::kYes);
  CHECK(other.header.size() == 3);
}

TEST_CASE("index lists with ranges", "[io]") {
  CHECK(expand_index_list({"0", "19-22", "11"}, "k") == std::vector<int>{0, 19, 20, 21, 22, 11});
  CHECK(expand_index_list({" 3 - 4 "}, "k") == std::vector<int>{3, 4});
  CHECK_THROWS_WITH(expand_index_list({"4-3"}, "k"), Catch::Matchers::Contains("backwards"));
  CHECK_THROWS_WITH(expand_index_list({"1", "0-2"}, "k"),
                    Catch::Matchers::Contains("landmark index 1 is listed twice"));
  CHECK_THROWS_WITH(expand_index_list({"x"}, "k.key"),
                    Catch::Matchers::Contains("k.key: 'x' is not a 0-based index"));
  CHECK_THROWS_WITH(expand_index_list({"-1"}, "k"), Catch::Matchers::Contains("not a 0-based"));
}
