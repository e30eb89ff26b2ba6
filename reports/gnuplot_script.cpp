#include "reports/gnuplot_script.hpp"

#include <fmt/core.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <optional>

namespace jamflow::reports {
namespace {

std::string quote(const std::string& s) {
  std::string q;
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return "\"" + q + "\"";
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string kind_of(const FigureTable& t, const std::string& panel, const std::string& series) {
  for (const auto& r : t.rows)
    if (r.panel == panel && r.series == series) return r.kind;
  return "data";
}

// The paper's Fig. "phase" names its two regions: "-1" (Eqs. Pd, etad) at low φ, left of the
// crossover φ_×(e), and "OH" (Eqs. scaling:P, scaling:eta) between φ_× and φ_J. "-1" sits at
// the left edge; "OH" midway between φ_× and φ_J at the most dissipative e, where OH is widest.
std::string phase_region_labels(const FigureTable& t) {
  std::optional<FigureRow> widest_cross;
  for (const auto& r : t.rows)
    if (r.series.rfind("crossover", 0) == 0 && (!widest_cross || r.y > widest_cross->y)) widest_cross = r;
  std::string s = "unset label\n";
  if (!widest_cross) return s;
  const double y = widest_cross->y;
  s += fmt::format("set label 11 \"-1\" at graph 0.04, first {} font ',14'\n", y * 0.7);
  for (const auto& r : t.rows)
    if (r.series.rfind("phi_J", 0) == 0 && r.e && widest_cross->e && *r.e == *widest_cross->e &&
        r.x > widest_cross->x) {
      s += fmt::format("set label 12 \"OH\" at first {}, first {} center font ',14'\n",
                       0.5 * (widest_cross->x + r.x), y * 0.7);
      break;
    }
  return s;
}

std::string panel_body(const FigureSpec& spec, const PanelSpec& p, const FigureTable& t,
                       const std::string& stem, size_t n_panels) {
  std::string s;
  s += fmt::format("set title {}\n", quote(n_panels > 1 ? "(" + p.id + ")" : ""));
  s += fmt::format("set xlabel {}\nset ylabel {}\n", quote(p.xlabel), quote(p.ylabel));
  // The phase diagram's points fill the plot: its legend goes below it.
  s += spec.kind == FigureKind::phase ? "set key below font ',9' maxrows 3\n"
                                      : "set key inside top left\n";
  if (spec.kind == FigureKind::phase) s += phase_region_labels(t);
  s += p.log_x ? "set logscale x\n" : "unset logscale x\n";
  s += p.log_y ? "set logscale y\n" : "unset logscale y\n";
  s += spec.kind == FigureKind::profile_snapshot && p.id == "b" ? "set size ratio -1\n"
                                                                  : "set size noratio\n";
  const auto series = t.series_of(p.id);
  if (series.empty()) {
    return s + "unset logscale\nset label 1 \"no data yet\" at graph 0.4, 0.5\n"
               "plot [0:1][0:1] -1 notitle\nunset label 1\n";
  }
  std::vector<std::string> items;
  for (const auto& name : series) {
    const int k = t.block_index(p.id, name);
    const std::string kind = kind_of(t, p.id, name);
    const std::string src = fmt::format("'{}.dat' index {} ", stem, k);
    std::string style;
    if (kind == "data" && spec.kind == FigureKind::phase)
      // The crossover points are the boundary between the regions: join them.
      style = name.rfind("crossover", 0) == 0 ? "using 1:2:4 with xerrorlines lw 1.5 pt 7 ps 0.8"
                                              : "using 1:2:4 with xerrorbars pt 7 ps 0.8";
    else if (kind == "data")
      style = "using 1:2:3 with yerrorbars pt 7 ps 0.6";
    else if (kind == "particle")
      style = "using 1:2:($5/2) with circles fs transparent solid 0.4 noborder";
    else if (kind == "contour")
      style = "using 1:2 with linespoints lw 2 pt 5";
    else if (kind == "paper")
      style = spec.kind == FigureKind::phase ? "using 1:2 with points pt 6 ps 1.2"
                                             : "using 1:2 with lines lw 1.5 dt 2";
    else
      style = "using 1:2 with lines lw 1.5";
    items.push_back(src + style + " title " + quote(name));
  }
  s += "plot ";
  for (size_t i = 0; i < items.size(); ++i) s += (i ? ", \\\n     " : "") + items[i];
  return s + "\n";
}

}  // namespace

std::string gnuplot_script(const FigureSpec& spec, const FigureTable& table,
                           const std::string& title) {
  const size_t n = spec.panels.size();
  std::string body = fmt::format("set multiplot layout 1,{} title {}\n", n, quote(title));
  for (const auto& p : spec.panels) body += panel_body(spec, p, table, spec.stem, n);
  body += "unset multiplot\n";
  // The phase diagram's legend sits below the plot: give it the room.
  const bool phase = spec.kind == FigureKind::phase;
  const int w = phase ? 720 : 620 * static_cast<int>(n), h = phase ? 600 : 480;
  std::string s = fmt::format(
      "# Figure {} of Otsuki, Hayakawa, Luding (2010), written by `jamflow report`.\n"
      "# Data: {}.dat (the points of {}.csv, one index block per series). Run: gnuplot {}.gp\n"
      "set datafile missing 'nan'\nset key top left font ',8' noenhanced\nset grid\n",
      spec.label, spec.stem, spec.stem, spec.stem);
  s += fmt::format("set terminal pngcairo size {},{} noenhanced\nset output '{}.png.tmp'\n", w, h,
                   spec.stem);
  s += body;
  s += fmt::format("set terminal svg size {},{} noenhanced\nset output '{}.svg.tmp'\n", w, h,
                   spec.stem);
  s += body;
  return s + "set output\n";
}

std::string gnuplot_version() {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) return "";
  FILE* p = popen("gnuplot --version 2>/dev/null", "r");
  if (!p) return "";
  std::array<char, 256> buf{};
  std::string v;
  while (fgets(buf.data(), buf.size(), p)) v += buf.data();
  pclose(p);
  while (!v.empty() && (v.back() == '\n' || v.back() == '\r')) v.pop_back();
  return v;
}

std::string render_figure(const std::filesystem::path& dir, const std::string& stem) {
  namespace fs = std::filesystem;
  const std::string cmd = fmt::format("cd {} && gnuplot {} >{} 2>&1", shell_quote(dir.string()),
                                      shell_quote(stem + ".gp"), shell_quote(stem + ".gp.log"));
  const int rc = std::system(cmd.c_str());
  std::error_code ec;
  if (rc != 0) {
    for (const char* ext : {".png.tmp", ".svg.tmp"}) fs::remove(dir / (stem + ext), ec);
    return fmt::format("gnuplot failed (see {}.gp.log)", stem);
  }
  for (const char* ext : {".png", ".svg"}) {
    fs::rename(dir / (stem + ext + ".tmp"), dir / (stem + ext), ec);
    if (ec) return fmt::format("gnuplot wrote no {}{}", stem, ext);
  }
  fs::remove(dir / (stem + ".gp.log"), ec);
  return "";
}

}  // namespace jamflow::reports
