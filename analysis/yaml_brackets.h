// Where a malformed YAML text really went wrong. yaml-cpp reports an unclosed '[', '{' or quote
// where it gave up -- often several lines later, or past the end of the file. When it fails,
// this scan of the text finds the opener that is never closed (or the closer that does not match
// it), so that the message can point at the line to fix.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace handsim::batch {

struct YamlBracketProblem {
  int line = 0;      ///< 1-based, of the opener (or of the mismatched closer)
  int column = 0;    ///< 1-based
  std::string what;  ///< "'[' is never closed", "']' closes the '{' of line 2, column 5", ...
};

/// The first unclosed flow bracket or quoted scalar of `text`, or a closer that does not match
/// its opener; nothing when the brackets and quotes pair up. Follows YAML's rules where they
/// matter for pairing: a bracket or quote opens only where a value can start (so "don't" and
/// "x[0]" in a plain scalar open nothing), '#' after a space starts a comment, "\\" escapes in
/// double quotes and '' is a quote in single quotes.
std::optional<YamlBracketProblem> FindUnclosedYamlBracket(std::string_view text);

}  // namespace handsim::batch
