#include "artifacts.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "external_tools.h"

namespace handsim::cli {

namespace fs = std::filesystem;

std::string UnitOf(const DiagramEntry& entry, const std::string& signal) {
  const auto it = entry.units.find(signal);
  return it == entry.units.end() ? "1" : it->second;
}

// A file name for a signal: letters, digits, '-', '_' and '.' kept, anything else '_'.
std::string SignalFileName(const std::string& signal) {
  std::string name = signal;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  if (name.empty() || name[0] == '.') name = "_" + name;
  return name + ".png";
}

// A gnuplot single-quoted string: only the quote itself needs doubling.
std::string GnuplotQuoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  return quoted + "'";
}

// One PNG per logged signal, all drawn by a single gnuplot process from signals.csv. The script
// stays in the output folder as plots.gp so the plots can be redrawn or restyled.
std::vector<std::string> PlotFileNames(const DiagramEntry& entry, const SignalLog& log) {
  std::vector<std::string> files;
  if (entry.figures.empty())
    for (const std::string& signal : log.columns) files.push_back(SignalFileName(signal));
  for (const FigureSpec& figure : entry.figures) files.push_back(SignalFileName(figure.name));
  return files;
}

bool IsCompletePng(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The signature, and the IEND chunk (length 0, type, CRC) that ends every PNG.
  static const std::string signature = "\x89PNG\r\n\x1a\n";
  static const std::string end("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  return bytes.size() >= signature.size() + end.size() &&
         bytes.compare(0, signature.size(), signature) == 0 &&
         bytes.compare(bytes.size() - end.size(), end.size(), end) == 0;
}

bool WritePlots(const DiagramEntry& entry, const SignalLog& log, const fs::path& dir,
                const std::string& command, std::ostream& err) {
  if (!FindExecutable("gnuplot")) {
    err << command
        << ": warning: gnuplot is not installed (not found in PATH): no plots; "
           "signals.csv and run.json are complete\n";
    return false;
  }
  std::string script =
      "# Plots of signals.csv, one PNG per signal. Redraw with: cd <this folder>; gnuplot "
      "plots.gp\n"
      "# handsim draws into temporary files first (prefix), checks them and renames them.\n"
      "if (!exists('prefix')) prefix = ''\n"
      "set datafile separator ','\n"
      "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
      "  set terminal pngcairo noenhanced size 800,500\n"
      "} else {\n"
      "  set terminal png noenhanced size 800,500\n"
      "}\n"
      "set key autotitle columnhead\n"
      "unset key\n"
      "set grid\n"
      "set xlabel 'time [s]'\n";
  if (entry.figures.empty()) {
    for (int c = 0; c < log.cols(); ++c) {
      const std::string& signal = log.columns[static_cast<size_t>(c)];
      script += "set output prefix." + GnuplotQuoted(SignalFileName(signal)) + "\n";
      script += "set title " + GnuplotQuoted(entry.name + ": " + signal) + "\n";
      script += "set ylabel " + GnuplotQuoted(signal + " [" + UnitOf(entry, signal) + "]") + "\n";
      script += "plot 'signals.csv' using 1:" + std::to_string(c + 2) + " with lines lw 1.5\n";
    }
  } else {
    script += "set key top right\n";
    for (const FigureSpec& figure : entry.figures) {
      std::string plot;
      for (const std::string& signal : figure.signals) {
        const auto it = std::find(log.columns.begin(), log.columns.end(), signal);
        if (it == log.columns.end())
          throw std::runtime_error("figure '" + figure.name + "' of " + entry.name +
                                   " names the signal '" + signal + "', which is not logged");
        plot += (plot.empty() ? "plot " : ", ") + std::string("'signals.csv' using 1:") +
                std::to_string(it - log.columns.begin() + 2) + " with lines lw 1.5 title " +
                GnuplotQuoted(signal);
      }
      script += "set output prefix." + GnuplotQuoted(SignalFileName(figure.name)) + "\n";
      script += "set title " + GnuplotQuoted(entry.name + ": " + figure.title) + "\n";
      script += "set ylabel " + GnuplotQuoted("[" + figure.unit + "]") + "\n";
      script += plot + "\n";
    }
  }
  script += "unset output\n";
  const fs::path script_path = fs::absolute(dir / "plots.gp");
  WriteFileAtomically(script_path.string(), script);
  const std::string prefix = ".tmp-" + std::to_string(getpid()) + "-";
  const std::vector<std::string> files = PlotFileNames(entry, log);
  std::error_code ignored;
  auto remove_temporaries = [&] {
    for (const std::string& f : files) fs::remove(dir / (prefix + f), ignored);
  };
  const ToolResult r = RunTool({"gnuplot", "-e",
                                "prefix = " + GnuplotQuoted(prefix) + "; cd " +
                                    GnuplotQuoted(fs::absolute(dir).string()),
                                script_path.string()});
  if (!r.started || r.exit_code != 0) {
    remove_temporaries();
    throw std::runtime_error("gnuplot failed (exit status " + std::to_string(r.exit_code) +
                             ") on " + script_path.string() + ": " + r.output);
  }
  // gnuplot exits 0 even when the disk is full: every plot must be a whole PNG before it replaces
  // the old one.
  for (const std::string& f : files) {
    const fs::path temp = dir / (prefix + f);
    if (!IsCompletePng(temp)) {
      remove_temporaries();
      throw std::runtime_error("cannot write the plot " + (dir / f).string() +
                               ": gnuplot's output is missing or incomplete (is the disk full?)");
    }
  }
  for (const std::string& f : files) {
    std::error_code ec;
    fs::rename(dir / (prefix + f), dir / f, ec);
    if (ec) {
      remove_temporaries();
      throw std::runtime_error("cannot write the plot " + (dir / f).string() + ": " +
                               ec.message());
    }
  }
  return true;
}

void WriteDrawing(const Diagram& diagram, const std::string& output) {
  const std::string dot_text = diagram.ToGraphviz();
  if (fs::path(output).extension() == ".dot") {
    WriteFileAtomically(output, dot_text);
    return;
  }
  if (!FindExecutable("dot"))
    throw std::runtime_error(
        "Graphviz 'dot' is not installed (not found in PATH); install graphviz or write a .dot "
        "file instead");
  const std::string temp = output + ".tmp-" + std::to_string(getpid());
  const std::string temp_dot = temp + ".dot";
  WriteFileAtomically(temp_dot, dot_text);
  const ToolResult r = RunTool({"dot", "-Tsvg", temp_dot, "-o", temp});
  std::error_code ignored;
  fs::remove(temp_dot, ignored);
  if (!r.started || r.exit_code != 0) {
    fs::remove(temp, ignored);
    throw std::runtime_error("dot -Tsvg failed (exit status " + std::to_string(r.exit_code) +
                             "): " + r.output);
  }
  std::error_code ec;
  fs::rename(temp, output, ec);
  if (ec) {
    fs::remove(temp, ignored);
    throw std::runtime_error("cannot write '" + output + "': " + ec.message());
  }
}

}  // namespace handsim::cli
