#include "reproduce.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <sstream>
#include <vector>

#include "artifacts.h"
#include "cli.h"
#include "diagrams/run.h"
#include "external_tools.h"

namespace handsim::cli {

namespace {

namespace fs = std::filesystem;

std::string Html(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", x);
  return buffer;
}

// A claim checked by a key figure, with where it was measured.
struct ClaimRow {
  KeyFigure figure;
  std::string source;  ///< the diagram or study
};

// The paper's claims as one table: the claim, the verdict, the measured and the printed value.
std::string ClaimTable(const std::vector<ClaimRow>& claims) {
  std::ostringstream html;
  html << "<table class=\"claims\"><tr><th>claim</th><th>verdict</th><th>handsim</th>"
          "<th>paper</th><th>measured in</th></tr>\n";
  for (const ClaimRow& c : claims) {
    const KeyFigure& k = c.figure;
    const char* css = k.verdict == ClaimVerdict::kHolds         ? "ok"
                      : k.verdict == ClaimVerdict::kDoesNotHold ? "failed"
                                                                : "open";
    html << "<tr><td>" << Html(k.claim) << "</td><td class=\"" << css << "\">"
         << VerdictName(k.verdict) << "</td><td>" << Html(k.name) << ": " << Number(k.value)
         << (k.unit == "1" ? "" : " " + Html(k.unit)) << "</td><td>"
         << (k.paper.empty() ? "&mdash;" : Html(k.paper)) << "</td><td><a href=\"#"
         << Html(c.source) << "\">" << Html(c.source) << "</a></td></tr>\n";
  }
  html << "</table>\n";
  return html.str();
}

// How many of a paper's claims hold, do not hold and cannot be reproduced.
struct ClaimCounts {
  int holds = 0, does_not_hold = 0, not_reproducible = 0;
};

ClaimCounts CountClaims(const std::vector<ClaimRow>& claims) {
  ClaimCounts n;
  for (const ClaimRow& c : claims) {
    if (c.figure.verdict == ClaimVerdict::kHolds) ++n.holds;
    if (c.figure.verdict == ClaimVerdict::kDoesNotHold) ++n.does_not_hold;
    if (c.figure.verdict == ClaimVerdict::kNotReproducible) ++n.not_reproducible;
  }
  return n;
}

// "4 hold, 2 do not hold, 1 not reproducible".
std::string CountsText(const ClaimCounts& n) {
  return std::to_string(n.holds) + (n.holds == 1 ? " holds, " : " hold, ") +
         std::to_string(n.does_not_hold) +
         (n.does_not_hold == 1 ? " does not hold, " : " do not hold, ") +
         std::to_string(n.not_reproducible) + " not reproducible";
}

void CollectClaims(const std::vector<KeyFigure>& figures, const std::string& source,
                   std::vector<ClaimRow>* claims) {
  for (const KeyFigure& k : figures)
    if (k.verdict != ClaimVerdict::kNone) claims->push_back({k, source});
}

std::string KeyFigureTable(const std::vector<KeyFigure>& figures) {
  std::ostringstream html;
  html << "<table><tr><th>key figure</th><th>handsim</th><th>unit</th><th>paper</th>"
          "<th>note</th></tr>\n";
  for (const KeyFigure& k : figures)
    html << "<tr><td>" << Html(k.name) << "</td><td>" << Number(k.value) << "</td><td>"
         << Html(k.unit) << "</td><td>" << (k.paper.empty() ? "&mdash;" : Html(k.paper))
         << "</td><td>" << Html(k.note) << "</td></tr>\n";
  html << "</table>\n";
  return html.str();
}

// One diagram's section of the report; its files go to dir/<name>/.
std::string RunOne(const DiagramEntry& entry, const fs::path& dir, bool* ok,
                   std::vector<ClaimRow>* claims, std::ostream& out, std::ostream& err) {
  const fs::path sub = dir / entry.name;
  fs::create_directories(sub);
  std::ostringstream html;
  html << "<section><h3 id=\"" << Html(entry.name) << "\">" << Html(entry.name) << "</h3>\n<p>"
       << Html(entry.description) << "</p>\n";
  try {
    const PreparedDiagram prepared(entry);
    const RunResult result = prepared.Run(prepared.DefaultRequest());
    result.log.WriteCsv((sub / "signals.csv").string());
    std::string drawing_note;
    try {
      WriteDrawing(prepared.model(), (sub / "diagram.svg").string());
    } catch (const std::exception& e) {
      WriteDrawing(prepared.model(), (sub / "diagram.dot").string());
      drawing_note = std::string("(no SVG: ") + e.what() + "; see diagram.dot)";
    }
    const bool plotted = result.ok && WritePlots(entry, result.log, sub, "handsim reproduce", err);
    const SimulatorStatistics& st = result.statistics;
    html << "<p class=\"" << (result.ok ? "ok" : "failed") << "\">"
         << (result.ok ? "ran to " : "FAILED at ") << Number(result.t_reached) << " s with "
         << Html(entry.simulator.integrator) << ": " << st.steps << " steps, " << st.rhs_evaluations
         << " RHS evaluations, " << st.discrete_updates << " discrete updates, "
         << Number(1e3 * st.wall_time) << " ms. "
         << "<a href=\"" << Html(entry.name) << "/signals.csv\">signals.csv</a></p>\n";
    if (!result.ok) html << "<pre>" << Html(result.error) << "</pre>\n";
    if (drawing_note.empty())
      html << "<figure><img class=\"diagram\" src=\"" << Html(entry.name)
           << "/diagram.svg\" alt=\"block diagram\"><figcaption>block diagram</figcaption>"
              "</figure>\n";
    else
      html << "<p>" << Html(drawing_note) << "</p>\n";
    if (result.ok && entry.key_figures) {
      const std::vector<KeyFigure> figures = entry.key_figures(result.log);
      CollectClaims(figures, entry.name, claims);
      html << KeyFigureTable(figures);
    }
    if (plotted) {
      html << "<div class=\"plots\">\n";
      for (const std::string& file : PlotFileNames(entry, result.log))
        html << "<img src=\"" << Html(entry.name) << "/" << Html(file) << "\" alt=\"" << Html(file)
             << "\">\n";
      html << "</div>\n";
    }
    *ok = result.ok;
    out << entry.name << ": " << (result.ok ? "ok" : "FAILED") << " (" << st.steps << " steps, "
        << Number(1e3 * st.wall_time) << " ms)\n";
  } catch (const std::exception& e) {
    *ok = false;
    html << "<p class=\"failed\">could not run:</p><pre>" << Html(e.what()) << "</pre>\n";
    err << "handsim reproduce: " << entry.name << ": " << e.what() << '\n';
  }
  html << "</section>\n";
  return html.str();
}

// A study's section: its comparison table, or what went wrong.
std::string RunStudy(const StudyEntry& study, bool* ok, std::vector<ClaimRow>* claims,
                     std::ostream& out, std::ostream& err) {
  std::ostringstream html;
  html << "<section><h3 id=\"" << Html(study.name) << "\">study: " << Html(study.name)
       << "</h3>\n<p>" << Html(study.description) << "</p>\n";
  const auto start = std::chrono::steady_clock::now();
  try {
    const std::vector<KeyFigure> figures = study.run();
    CollectClaims(figures, study.name, claims);
    html << KeyFigureTable(figures);
    *ok = true;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out << study.name << ": ok (" << Number(seconds) << " s)\n";
  } catch (const std::exception& e) {
    *ok = false;
    html << "<p class=\"failed\">could not run:</p><pre>" << Html(e.what()) << "</pre>\n";
    err << "handsim reproduce: " << study.name << ": " << e.what() << '\n';
  }
  html << "</section>\n";
  return html.str();
}

}  // namespace

int ReproduceCommand(const std::string& out_dir, const std::string& only, std::ostream& out,
                     std::ostream& err) {
  const fs::path dir(out_dir);
  fs::create_directories(dir);
  std::vector<const DiagramEntry*> entries;
  std::vector<const StudyEntry*> studies;
  for (const DiagramEntry& e : BuiltinDiagrams().entries())
    if (only.empty() || e.name == only) entries.push_back(&e);
  for (const StudyEntry& s : BuiltinDiagrams().studies())
    if (only.empty() || s.name == only) studies.push_back(&s);
  if (entries.empty() && studies.empty()) BuiltinDiagrams().Find(only);  // throws: closest names
  // Papers in order, the examples last.
  std::map<std::string, std::vector<const DiagramEntry*>> by_paper;
  for (const DiagramEntry* e : entries) by_paper[e->paper.empty() ? "~" : e->paper].push_back(e);
  std::map<std::string, std::vector<const StudyEntry*>> studies_by_paper;
  for (const StudyEntry* s : studies) {
    studies_by_paper[s->paper.empty() ? "~" : s->paper].push_back(s);
    by_paper[s->paper.empty() ? "~" : s->paper];  // a paper with studies only still gets a heading
  }

  bool all_ok = true;
  std::ostringstream body;
  std::vector<std::pair<std::string, ClaimCounts>> summary;  // per paper with claims
  // On a terminal, which entry of how many is running (a study may take minutes).
  const std::size_t total = entries.size() + studies.size();
  std::size_t started = 0;
  auto announce = [&](const std::string& name) {
    ++started;
    if (isatty(STDERR_FILENO))
      err << "handsim reproduce: [" << started << "/" << total << "] " << name << " ..."
          << std::endl;
  };
  for (const auto& [paper, group] : by_paper) {
    body << "<h2>" << (paper == "~" ? std::string("Examples") : "Paper " + Html(paper))
         << "</h2>\n";
    // The paper's claims first, as its runs and studies judged them.
    std::ostringstream section;
    std::vector<ClaimRow> claims;
    for (const DiagramEntry* e : group) {
      bool ok = false;
      announce(e->name);
      section << RunOne(*e, dir, &ok, &claims, out, err);
      all_ok = all_ok && ok;
    }
    for (const StudyEntry* s : studies_by_paper[paper]) {
      bool ok = false;
      announce(s->name);
      section << RunStudy(*s, &ok, &claims, out, err);
      all_ok = all_ok && ok;
    }
    if (!claims.empty()) {
      body << "<h3>Claims</h3>\n" << ClaimTable(claims);
      summary.emplace_back(paper, CountClaims(claims));
    }
    body << section.str();
  }
  // The claims at a glance, on the page's top and on the terminal.
  std::ostringstream glance;
  if (!summary.empty()) {
    glance << "<table class=\"summary\"><tr><th>paper</th><th>claims</th></tr>\n";
    for (const auto& [paper, counts] : summary) {
      glance << "<tr><td>" << Html(paper) << "</td><td>" << Html(CountsText(counts))
             << "</td></tr>\n";
      out << "paper " << paper << ": " << CountsText(counts) << '\n';
    }
    glance << "</table>\n";
  }
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
       << "<title>handsim reproductions</title>\n<style>\n"
       << "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em}\n"
       << "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;"
          "padding:.3em .6em;text-align:left}\n"
       << "img{max-width:100%}.plots img{width:48%}.diagram{max-height:400px}\n"
       << ".ok{color:#1a6e1a}.failed{color:#b00020}.open{color:#8a6d00}section{border-top:1px "
          "solid #ddd;"
          "margin-top:2em}\n</style></head><body>\n"
       << "<h1>handsim reproductions</h1>\n<p>handsim " << Version() << ", generated " << date
       << ". Each diagram ran once with its registered defaults; values the papers leave out are "
          "parameters chosen for these runs (<code>handsim params DIAGRAM</code> lists them).</p>\n"
       << glance.str() << body.str() << "</body></html>\n";
  WriteFileAtomically((dir / "index.html").string(), html.str());
  out << "wrote " << (dir / "index.html").string() << '\n';
  return all_ok ? kExitOk : kExitFailure;
}

}  // namespace handsim::cli
