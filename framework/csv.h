// Reading CSV text (RFC 4180): the one splitter every reader of handsim's CSV files uses -- run
// logs, batch summaries and journals, DGama tables, demonstration recordings.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace handsim {

/// The fields of one CSV line. A field in double quotes may hold commas, and "" inside it is
/// one quote; a trailing '\r' (a CRLF file read by lines) is dropped. Fields are not trimmed.
/// An empty line is one empty field.
std::vector<std::string> SplitCsvLine(std::string_view line);

/// `line` without a leading UTF-8 byte-order mark (EF BB BF), which spreadsheet programs write
/// before the header: left in, it would become part of the first column's name.
std::string_view WithoutByteOrderMark(std::string_view line);

}  // namespace handsim
