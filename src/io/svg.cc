#include "tetrabot/io/svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tetrabot/io/escape.h"

namespace tetrabot::io {
namespace {

const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
                          "#e377c2", "#17becf"};

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// a "nice" tick step for a span, about `count` ticks
double TickStep(double span, int count) {
  const double raw = span / count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (raw <= m * mag) return m * mag;
  }
  return 10 * mag;
}

// enough decimals to tell ticks `step` apart (2.5 needs one, 0.25 two)
std::string TickLabel(double v, double step) {
  int decimals = 0;
  while (decimals < 6 && std::abs(step * std::pow(10.0, decimals) -
                                  std::round(step * std::pow(10.0, decimals))) > 1e-6) {
    ++decimals;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

}  // namespace

std::string ToSvg(const Plot& p) {
  // data range
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const PlotSeries& s : p.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  for (const PlotMarker& m : p.markers) {
    if (std::isfinite(m.x)) {
      x0 = std::min(x0, m.x);
      x1 = std::max(x1, m.x);
    }
  }
  if (!(x0 <= x1)) x0 = 0, x1 = 1;
  if (!(y0 <= y1)) y0 = 0, y1 = 1;
  if (x1 - x0 < 1e-12) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
  const double left = 70, right = 20, top = 40, bottom = 55;
  const double pw = p.width - left - right, ph = p.height - top - bottom;
  if (p.equal_axes) {
    // widen the narrower axis so one metre is as long on both
    const double sx = (x1 - x0) / pw, sy = (y1 - y0) / ph;
    if (sx > sy) {
      const double mid = 0.5 * (y0 + y1), half = 0.5 * sx * ph;
      y0 = mid - half, y1 = mid + half;
    } else {
      const double mid = 0.5 * (x0 + x1), half = 0.5 * sy * pw;
      x0 = mid - half, x1 = mid + half;
    }
  }
  // a margin of 4 % around the data
  const double mx = 0.04 * (x1 - x0), my = 0.04 * (y1 - y0);
  x0 -= mx, x1 += mx, y0 -= my, y1 += my;
  auto X = [&](double v) { return left + (v - x0) / (x1 - x0) * pw; };
  auto Y = [&](double v) { return top + (y1 - v) / (y1 - y0) * ph; };

  std::string out;
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(p.width) +
         "\" height=\"" + std::to_string(p.height) + "\" viewBox=\"0 0 " +
         std::to_string(p.width) + " " + std::to_string(p.height) +
         "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  out += "<text x=\"" + Num(p.width / 2.0) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" +
         EscapeXml(p.title) + "</text>\n";
  // ticks and grid
  const double xs = TickStep(x1 - x0, 8), ys = TickStep(y1 - y0, 6);
  for (double v = std::ceil(x0 / xs) * xs; v <= x1 + 1e-12; v += xs) {
    out += "<line x1=\"" + Num(X(v)) + "\" y1=\"" + Num(top) + "\" x2=\"" + Num(X(v)) + "\" y2=\"" +
           Num(top + ph) + "\" stroke=\"#eeeeee\"/>\n";
    out += "<text x=\"" + Num(X(v)) + "\" y=\"" + Num(top + ph + 16) +
           "\" text-anchor=\"middle\">" + TickLabel(v, xs) + "</text>\n";
  }
  for (double v = std::ceil(y0 / ys) * ys; v <= y1 + 1e-12; v += ys) {
    out += "<line x1=\"" + Num(left) + "\" y1=\"" + Num(Y(v)) + "\" x2=\"" + Num(left + pw) +
           "\" y2=\"" + Num(Y(v)) + "\" stroke=\"#eeeeee\"/>\n";
    out += "<text x=\"" + Num(left - 6) + "\" y=\"" + Num(Y(v) + 4) + "\" text-anchor=\"end\">" +
           TickLabel(v, ys) + "</text>\n";
  }
  out += "<rect x=\"" + Num(left) + "\" y=\"" + Num(top) + "\" width=\"" + Num(pw) + "\" height=\"" +
         Num(ph) + "\" fill=\"none\" stroke=\"#333333\"/>\n";
  out += "<text x=\"" + Num(left + pw / 2) + "\" y=\"" + Num(p.height - 12.0) +
         "\" text-anchor=\"middle\">" + EscapeXml(p.x_label) + "</text>\n";
  out += "<text transform=\"translate(16 " + Num(top + ph / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">" + EscapeXml(p.y_label) + "</text>\n";
  // markers
  for (const PlotMarker& m : p.markers) {
    if (!std::isfinite(m.x)) continue;
    out += "<line x1=\"" + Num(X(m.x)) + "\" y1=\"" + Num(top) + "\" x2=\"" + Num(X(m.x)) +
           "\" y2=\"" + Num(top + ph) + "\" stroke=\"" + EscapeXml(m.color) +
           "\" stroke-dasharray=\"5,4\"/>\n";
    out += "<text x=\"" + Num(X(m.x) + 3) + "\" y=\"" + Num(top + 12) + "\" fill=\"" + EscapeXml(m.color) +
           "\" font-size=\"10\">" + EscapeXml(m.label) + "</text>\n";
  }
  // series, with a legend at the top right sized to its longest label
  size_t longest = 0;
  for (const PlotSeries& s : p.series) longest = std::max(longest, s.label.size());
  const double legend_x = left + pw - 30 - 6.6 * static_cast<double>(longest);
  int k = 0;
  for (const PlotSeries& s : p.series) {
    // colours too are escaped: every attribute value is, wherever it comes from
    const std::string color = EscapeXml(s.color.empty() ? kPalette[k % 8] : s.color);
    if (s.points) {
      for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        out += "<circle cx=\"" + Num(X(s.x[i])) + "\" cy=\"" + Num(Y(s.y[i])) +
               "\" r=\"3.5\" fill=\"" + color + "\"/>\n";
      }
    } else {
      std::string d;
      bool pen = false;
      for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
          pen = false;
          continue;
        }
        d += pen ? 'L' : 'M';
        d += Num(X(s.x[i]));
        d += ' ';
        d += Num(Y(s.y[i]));
        d += ' ';
        pen = true;
      }
      out += "<path d=\"" + d + "\" fill=\"none\" stroke=\"" + color + "\" stroke-width=\"1.5\"/>\n";
    }
    // legend entry
    const double ly = top + 14 + 16.0 * k;
    out += "<line x1=\"" + Num(legend_x) + "\" y1=\"" + Num(ly - 4) + "\" x2=\"" +
           Num(legend_x + 20) + "\" y2=\"" + Num(ly - 4) + "\" stroke=\"" + color +
           "\" stroke-width=\"3\"/>\n";
    out += "<text x=\"" + Num(legend_x + 25) + "\" y=\"" + Num(ly) + "\">" + EscapeXml(s.label) +
           "</text>\n";
    ++k;
  }
  out += "</svg>\n";
  return out;
}

}  // namespace tetrabot::io
