#pragma once
// What `jointsim report` regenerates: a list of sections, each one simulation config whose
// tables (and figures) go into one markdown document. config/report.yaml is the list; adding a
// study to the docs is one entry there. Start-up only; throws ConfigError.

#include <string>
#include <vector>

namespace jointd {

/// One curve of an overlay figure: a run ("<scenario>-<controller>") and its legend.
struct OverlayCurve {
  std::string run;
  std::string label;
};

/// One figure with a signal of several runs of a section on one axis.
struct OverlayFigure {
  std::string name;  ///< file stem of the PNG
  std::string title;
  std::string signal = "error";  ///< error | abs_error (log scale) | torque (as sent) | command (before limits)
  std::vector<OverlayCurve> curves;
};

struct ReportSection {
  std::string document;  ///< the markdown file (without .md) the section goes into
  std::string title;
  std::string config;  ///< the simulation config it runs (a relative path in the list is relative to the list's file)
  std::string text;    ///< a paragraph put above the table (optional)
  bool run_figures = false;  ///< a paper-style figure per run (position, error, inputs)
  std::vector<OverlayFigure> overlays;
};

/// Reads config/report.yaml-style files: {sections: [{document, title, config, text, run_figures, overlays}]}.
std::vector<ReportSection> load_report_config(const std::string& path);

}  // namespace jointd
