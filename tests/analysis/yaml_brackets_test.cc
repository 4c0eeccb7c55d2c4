// Where a malformed YAML text went wrong, against hand-placed mistakes: the unclosed bracket or
// quote is found at its own line and column, not where yaml-cpp gave up; text whose brackets
// and quotes pair up (plain scalars with ' and [, comments, escapes) reports nothing.
#include "analysis/yaml_brackets.h"

#include <catch2/catch.hpp>

#include "analysis/spec.h"

using Catch::Contains;
using handsim::batch::FindUnclosedYamlBracket;

TEST_CASE("an unclosed bracket or quote is found where it opens") {
  // The '[' of line 3 is never closed; yaml-cpp notices only at the end of the file.
  const auto bracket = FindUnclosedYamlBracket(
      "diagram: x\ngrid:\n  a.b: [1, 2\n  c.d: [3]\nduration: 1\nseed: 4\nmetrics: []\n");
  REQUIRE(bracket);
  CHECK(bracket->line == 3);
  CHECK(bracket->column == 8);
  CHECK(bracket->what == "'[' is never closed");
  const auto quote = FindUnclosedYamlBracket("a: 1\nb: \"open\nc: 2\nd: 3\n");
  REQUIRE(quote);
  CHECK(quote->line == 2);
  CHECK(quote->column == 4);
  CHECK_THAT(quote->what, Contains("quote \" is never closed"));
  const auto brace = FindUnclosedYamlBracket("p: {x: [1, 2}\n");
  REQUIRE(brace);
  CHECK(brace->line == 1);
  CHECK(brace->column == 13);
  CHECK(brace->what == "'}' does not close the '[' of line 1, column 8");
  const auto single = FindUnclosedYamlBracket("- 'it''s\n- b\n");
  REQUIRE(single);
  CHECK(single->line == 1);
  CHECK(single->column == 3);
}

TEST_CASE("brackets and quotes that pair up report nothing") {
  CHECK_FALSE(FindUnclosedYamlBracket("name: don't\nx[0]: 1\nurl: a:b[c\n"));
  CHECK_FALSE(FindUnclosedYamlBracket("a: [1, {b: [2, 3]}, \"c]\", 'd''}']  # [ unclosed? no\n"));
  CHECK_FALSE(FindUnclosedYamlBracket("s: \"a \\\" b [\"\nt: 'x'\n"));
  CHECK_FALSE(FindUnclosedYamlBracket("# ' [ {\nmulti: [1,\n  2]\n"));
  CHECK_FALSE(FindUnclosedYamlBracket(""));
}

TEST_CASE("a batch spec with an unclosed bracket names the bracket's line") {
  try {
    handsim::batch::ParseSpec(
        "diagram: x\ngrid:\n  a.b: [1, 2\n  c.d: [3]\nduration: 1\nseed: 4\nmetrics: []\n",
        "spec.yaml");
    FAIL("the spec was accepted");
  } catch (const std::exception& e) {
    CHECK_THAT(e.what(), Contains("spec.yaml, line 3: column 8: '[' is never closed") &&
                             Contains("malformed YAML"));
  }
}
