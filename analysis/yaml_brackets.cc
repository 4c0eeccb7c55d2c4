#include "analysis/yaml_brackets.h"

#include <vector>

namespace handsim::batch {
namespace {

struct Opener {
  char symbol;
  int line, column;
};

std::string At(const Opener& o) {
  return "line " + std::to_string(o.line) + ", column " + std::to_string(o.column);
}

}  // namespace

std::optional<YamlBracketProblem> FindUnclosedYamlBracket(std::string_view text) {
  std::vector<Opener> open;  // flow brackets; a quote is scanned to its end at once
  int line = 1, column = 0;
  char previous = '\n';  // the last character that is not a space or tab, '\n' at a line start
  char last = '\n';      // the last character, whatever it is
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    ++column;
    if (c == '\n') {
      ++line;
      column = 0;
      previous = last = '\n';
      continue;
    }
    if (c == ' ' || c == '\t') {
      last = c;
      continue;
    }
    // Where a value can start: at a line's start, after an indicator, or inside a flow
    // collection after its separators.
    const bool value_start = previous == '\n' || previous == ':' || previous == '-' ||
                             previous == '?' || previous == '[' || previous == '{' ||
                             previous == ',';
    if (c == '#' && (last == ' ' || last == '\t' || last == '\n')) {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
      continue;
    }
    if ((c == '"' || c == '\'') && value_start) {
      const Opener quote{c, line, column};
      bool closed = false;
      for (++i; i < text.size(); ++i) {
        const char q = text[i];
        ++column;
        if (q == '\n') {
          ++line;
          column = 0;
        } else if (c == '"' && q == '\\' && i + 1 < text.size()) {
          ++i;
          ++column;
        } else if (q == c) {
          if (c == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
            ++i;
            ++column;
          } else {
            closed = true;
            break;
          }
        }
      }
      if (!closed)
        return YamlBracketProblem{quote.line, quote.column,
                                  std::string("the quote ") + c + " is never closed"};
      previous = last = c;
      continue;
    }
    if ((c == '[' || c == '{') && value_start) {
      open.push_back({c, line, column});
    } else if ((c == ']' || c == '}') && !open.empty()) {
      const char expected = open.back().symbol == '[' ? ']' : '}';
      if (c != expected)
        return YamlBracketProblem{line, column,
                                  std::string("'") + c + "' does not close the '" +
                                      open.back().symbol + "' of " + At(open.back())};
      open.pop_back();
    }
    previous = last = c;
  }
  if (!open.empty())
    return YamlBracketProblem{open.front().line, open.front().column,
                              std::string("'") + open.front().symbol + "' is never closed"};
  return std::nullopt;
}

}  // namespace handsim::batch
