#include "tools/common/plot.h"

#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace vigil::plot {

Panel& Figure::AddPanel(Panel panel) {
  panels_.push_back(std::move(panel));
  return panels_.back();
}

namespace {

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string Extension(const std::string& path) {
  auto ext = std::filesystem::path(path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void WriteBlock(std::ostringstream& s, const std::string& name, const Series& se) {
  s << "$" << name << " << EOD\n";
  s.precision(12);
  for (std::size_t i = 0; i < se.x.size() && i < se.y.size(); ++i) {
    s << se.x[i] << ' ' << se.y[i];
    if (se.style == Style::kErrorBars) s << ' ' << (i < se.err.size() ? se.err[i] : 0.0);
    if (se.style == Style::kVectors) {
      s << ' ' << (i < se.dx.size() ? se.dx[i] : 0.0) << ' ' << (i < se.dy.size() ? se.dy[i] : 0.0);
    }
    if (se.style == Style::kLabels) s << ' ' << Quote(i < se.labels.size() ? se.labels[i] : "");
    s << '\n';
  }
  // gnuplot cannot plot an empty block; a lone NaN point keeps the legend entry and draws nothing.
  if (se.x.empty() || se.y.empty()) s << "NaN NaN 0 0 0\n";
  s << "EOD\n";
}

}  // namespace

std::string Figure::Script(const std::string& output) const {
  std::ostringstream s;
  const std::string ext = Extension(output);
  const int panels = panels_.empty() ? 1 : static_cast<int>(panels_.size());
  if (ext == ".svg") {
    s << "set terminal svg size " << width_ << "," << height_ * panels
      << " dynamic enhanced font 'Sans,12' background rgb 'white'\n";
  } else {
    s << "set terminal pngcairo size " << width_ << "," << height_ * panels
      << " enhanced font 'Sans,11' background rgb 'white'\n";
  }
  s << "set output " << Quote(output) << "\n";
  s << "set encoding utf8\nset grid lc rgb '#dddddd'\nset border lc rgb '#555555'\n";
  int block = 0;
  for (const auto& p : panels_) {
    for (const auto& se : p.series) WriteBlock(s, "d" + std::to_string(block++), se);
  }
  if (panels > 1 || !title_.empty()) {
    s << "set multiplot layout " << panels << ",1";
    if (!title_.empty()) s << " title " << Quote(title_);
    s << "\n";
  }
  block = 0;
  for (const auto& p : panels_) {
    s << "set title " << Quote(p.title) << "\n";
    s << "set xlabel " << Quote(p.xlabel) << "\nset ylabel " << Quote(p.ylabel) << "\n";
    s << (p.equal_axes ? "set size ratio -1\n" : "set size noratio\n");
    s << (p.log_y ? "set logscale y\n" : "unset logscale y\n");
    s << (p.legend == "off" ? std::string("unset key\n") : "set key " + p.legend + "\n");
    if (p.xmin != p.xmax)
      s << "set xrange [" << p.xmin << ":" << p.xmax << "]\n";
    else
      s << "set autoscale x\n";
    if (p.ymin != p.ymax)
      s << "set yrange [" << p.ymin << ":" << p.ymax << "]\n";
    else
      s << "set autoscale y\n";
    s << "plot ";
    if (p.series.empty()) s << "NaN notitle";
    for (std::size_t i = 0; i < p.series.size(); ++i) {
      const auto& se = p.series[i];
      const std::string data = "$d" + std::to_string(block++);
      std::ostringstream st;
      if (!se.color.empty()) st << " lc rgb " << Quote(se.color);
      std::string lw = " lw " + std::to_string(se.width);
      std::string dash = se.dashed ? " dt 2" : "";
      std::string pt =
          " pt " + std::to_string(se.point_type) + " ps " + std::to_string(se.point_size);
      s << (i ? ", " : "") << data;
      switch (se.style) {
        case Style::kLines:
          s << " using 1:2 with lines" << lw << dash;
          break;
        case Style::kPoints:
          s << " using 1:2 with points" << pt;
          break;
        case Style::kLinesPoints:
          s << " using 1:2 with linespoints" << lw << dash << pt;
          break;
        case Style::kSteps:
          s << " using 1:2 with steps" << lw << dash;
          break;
        case Style::kErrorBars:
          s << " using 1:2:3 with yerrorlines" << lw << dash << pt;
          break;
        case Style::kLabels:
          s << " using 1:2:3 with labels offset 0.8,0.8 left";
          break;
        case Style::kVectors:
          s << " using 1:2:3:4 with vectors head filled" << lw << dash;
          break;
      }
      s << st.str();
      s << (se.title.empty() ? " notitle" : " title " + Quote(se.title));
    }
    s << "\n";
  }
  if (panels > 1 || !title_.empty()) s << "unset multiplot\n";
  s << "set output\n";
  return s.str();
}

void Figure::Save(const std::string& path) const {
  const std::string ext = Extension(path);
  if (ext != ".png" && ext != ".svg") {
    throw std::runtime_error(path + ": plot files must end in .png or .svg");
  }
  const std::string tmp_out = path + ".tmp." + std::to_string(::getpid()) + ext;
  const std::string script_path = path + ".tmp." + std::to_string(::getpid()) + ".gp";
  {
    std::ofstream f(script_path);
    if (!f) throw std::runtime_error(path + ": cannot write the plot script next to it");
    f << Script(tmp_out);
  }
  const std::string cmd = "gnuplot " + Quote(script_path) + " 2>&1";
  std::string said;
  int rc = -1;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) said += buf;
    rc = ::pclose(p);
  }
  std::remove(script_path.c_str());
  if (rc != 0 || !std::filesystem::exists(tmp_out)) {
    std::remove(tmp_out.c_str());
    if (rc == 127 * 256 || said.find("not found") != std::string::npos) {
      throw std::runtime_error(
          path +
          ": gnuplot is not installed (run deploy/setup.sh, or apt-get install gnuplot-nox)");
    }
    throw std::runtime_error(path + ": gnuplot failed: " + said);
  }
  std::filesystem::rename(tmp_out, path);
}

}  // namespace vigil::plot
