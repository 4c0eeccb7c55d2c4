// The CSV splitter against hand-split lines: quoting, doubled quotes, empty fields, CRLF and a
// spreadsheet's byte-order mark.
#include "framework/csv.h"

#include <catch2/catch.hpp>

using handsim::SplitCsvLine;
using handsim::WithoutByteOrderMark;
using Fields = std::vector<std::string>;

TEST_CASE("CSV lines split into their fields") {
  CHECK(SplitCsvLine("time,x,y") == Fields{"time", "x", "y"});
  CHECK(SplitCsvLine("") == Fields{""});
  CHECK(SplitCsvLine("a,,b,") == Fields{"a", "", "b", ""});
  CHECK(SplitCsvLine(" a , b") == Fields{" a ", " b"});  // not trimmed
  CHECK(SplitCsvLine("1,2\r") == Fields{"1", "2"});      // a CRLF line read by lines
  CHECK(SplitCsvLine(R"(3,"failed: a, b",7)") == Fields{"3", "failed: a, b", "7"});
  CHECK(SplitCsvLine(R"("say ""hi""",x)") == Fields{R"(say "hi")", "x"});
  CHECK(SplitCsvLine(R"("")") == Fields{""});
}

TEST_CASE("a leading UTF-8 byte-order mark is removed, nothing else") {
  CHECK(WithoutByteOrderMark("\xEF\xBB\xBFtime,x") == "time,x");
  CHECK(WithoutByteOrderMark("time,x") == "time,x");
  CHECK(WithoutByteOrderMark("\xEF\xBB") == "\xEF\xBB");  // a partial mark is data
  CHECK(WithoutByteOrderMark("") == "");
  CHECK(SplitCsvLine(WithoutByteOrderMark("\xEF\xBB\xBFtime,x")).front() == "time");
}
