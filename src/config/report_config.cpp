#include "config/report_config.hpp"

#include "config/config_kind.hpp"
#include "config/config_paths.hpp"
#include "config/yaml_reader.hpp"

namespace jointd {

namespace {

OverlayFigure read_overlay(YamlMap m) {
  OverlayFigure f;
  f.name = m.string("name");
  f.title = m.string_or("title", f.name);
  f.signal = m.choice_or("signal", "error", {"error", "abs_error", "torque", "command"});
  YamlList curves = m.list("curves");
  if (curves.size() == 0) curves.fail("list at least one curve");
  for (std::size_t i = 0; i < curves.size(); ++i) {
    YamlMap c = curves.map(i);
    OverlayCurve curve;
    curve.run = c.string("run");
    curve.label = c.string_or("label", curve.run);
    c.finish();
    f.curves.push_back(curve);
  }
  m.finish();
  return f;
}

}  // namespace

std::vector<ReportSection> load_report_config(const std::string& path) {
  expect_config_kind(path, ConfigKind::report);  // a jointd, jointsim or simdrive config says so
  YamlMap root = load_yaml_file(path);
  YamlList sections = root.list("sections");
  if (sections.size() == 0) sections.fail("list at least one section");
  std::vector<ReportSection> out;
  for (std::size_t i = 0; i < sections.size(); ++i) {
    YamlMap s = sections.map(i);
    ReportSection r;
    r.document = s.string("document");
    r.title = s.string("title");
    // Relative to the list's own file, not the working directory (config/config_paths.hpp).
    r.config = resolve_config_path(path, s.string("config"));
    r.text = s.string_or("text", "");
    r.run_figures = s.boolean_or("run_figures", false);
    if (s.has("overlays")) {
      YamlList overlays = s.list("overlays");
      for (std::size_t k = 0; k < overlays.size(); ++k) r.overlays.push_back(read_overlay(overlays.map(k)));
    }
    s.finish();
    out.push_back(std::move(r));
  }
  root.finish();
  return out;
}

}  // namespace jointd
