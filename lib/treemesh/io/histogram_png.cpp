// Histogram plot as PNG, drawn into a pixel buffer (histogram_png.h).
#include "treemesh/io/histogram_png.h"

#include <vtkFreeTypeTools.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "treemesh/core/error.h"
#include "treemesh/io/atomic_file.h"

namespace treemesh::io {

namespace {

using Rgb = std::array<unsigned char, 3>;

/// RGB pixels, row 0 at the bottom (VTK's image convention).
class Canvas {
 public:
  Canvas(int w, int h) : w_(w), h_(h), px_(std::size_t(w) * h * 3, 255) {}
  int width() const { return w_; }
  int height() const { return h_; }
  void blend(int x, int y, const Rgb& c, double a) {
    if (x < 0 || y < 0 || x >= w_ || y >= h_ || a <= 0) return;
    unsigned char* p = &px_[(std::size_t(y) * w_ + x) * 3];
    for (int k = 0; k < 3; ++k)
      p[k] = static_cast<unsigned char>(std::lround(p[k] * (1 - a) + c[k] * a));
  }
  void box(int x0, int y0, int x1, int y1, const Rgb& c) {
    for (int y = std::min(y0, y1); y <= std::max(y0, y1); ++y)
      for (int x = std::min(x0, x1); x <= std::max(x0, x1); ++x) blend(x, y, c, 1);
  }
  /// Horizontal or vertical segments only (all this plot needs), `t` pixels thick.
  void hline(int x0, int x1, int y, const Rgb& c, int t = 1) { box(x0, y, x1, y + t - 1, c); }
  void vline(int x, int y0, int y1, const Rgb& c, int t = 1) { box(x, y0, x + t - 1, y1, c); }
  /// Text with its anchor at (x, y): h_align/v_align 0 = left/bottom, 1 = centre, 2 = right/top.
  void text(const std::string& s, int x, int y, int size, int h_align, int v_align,
            bool bold = false, double angle = 0) {
    vtkNew<vtkTextProperty> tp;
    tp->SetFontFamilyToArial();
    tp->SetFontSize(size);
    tp->SetBold(bold);
    tp->SetOrientation(angle);
    tp->SetColor(0, 0, 0);
    vtkNew<vtkImageData> img;
    int dims[2] = {0, 0};
    if (s.empty() || !vtkFreeTypeTools::GetInstance()->RenderString(tp, s, 72, img, dims)) return;
    int ext[6];
    img->GetExtent(ext);
    const int iw = ext[1] - ext[0] + 1;
    const int tw = std::min(dims[0], iw), th = std::min(dims[1], ext[3] - ext[2] + 1);
    const int x0 = x - tw * h_align / 2, y0 = y - th * v_align / 2;
    const auto* data = static_cast<const unsigned char*>(img->GetScalarPointer());
    for (int j = 0; j < th; ++j)
      for (int i = 0; i < tw; ++i) {
        const unsigned char* p = data + (std::size_t(j) * iw + i) * 4;
        blend(x0 + i, y0 + j, {p[0], p[1], p[2]}, p[3] / 255.0);
      }
  }
  const std::vector<unsigned char>& pixels() const { return px_; }

 private:
  int w_, h_;
  std::vector<unsigned char> px_;
};

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

void write_histogram_png(const std::string& path, const HistogramPlot& p,
                         const std::vector<HistogramSeries>& series) {
  if (!(p.x_max > p.x_min) || !(p.bin > 0) || !(p.x_tick > 0))
    throw ParameterError("histogram: empty x range or non-positive bin / tick");
  if (p.width < 200 || p.height < 150) throw ParameterError("histogram: image below 200 x 150");
  const int bins = std::max(1, static_cast<int>(std::ceil((p.x_max - p.x_min) / p.bin - 1e-9)));
  Canvas c(p.width, p.height);
  const int left = 80, right = p.width - 20, bottom = 60,
            top = p.height - (p.title.empty() ? 20 : 45);
  const Rgb black{0, 0, 0}, grid{225, 225, 225};
  const double y_lo = p.log_y ? -6.0 : 0.0, y_hi = p.log_y ? 0.0 : 1.0;
  auto X = [&](double x) {
    return left +
           static_cast<int>(std::lround((x - p.x_min) / (p.x_max - p.x_min) * (right - left)));
  };
  auto Y = [&](double f) {
    double v = p.log_y ? (f > 0 ? std::log10(f) : y_lo) : f;
    v = std::clamp(v, y_lo, y_hi);
    return bottom + static_cast<int>(std::lround((v - y_lo) / (y_hi - y_lo) * (top - bottom)));
  };
  // Grid, ticks and labels.
  for (double x = p.x_min; x <= p.x_max + 1e-9; x += p.x_tick) {
    c.vline(X(x), bottom, top, grid);
    c.vline(X(x), bottom - 5, bottom, black);
    c.text(fmt("%g", x), X(x), bottom - 8, 14, 1, 2);
  }
  if (p.log_y) {
    for (int e = -6; e <= 0; ++e) {
      c.hline(left, right, Y(std::pow(10.0, e)), grid);
      c.hline(left - 5, left, Y(std::pow(10.0, e)), black);
      c.text(e == 0 ? "1" : "1e" + std::to_string(e), left - 8, Y(std::pow(10.0, e)), 14, 2, 1);
    }
  } else {
    for (int k = 0; k <= 5; ++k) {
      c.hline(left, right, Y(k / 5.0), grid);
      c.text(fmt("%.1f", k / 5.0), left - 8, Y(k / 5.0), 14, 2, 1);
    }
  }
  c.hline(left, right, bottom, black, 2);
  c.vline(left, bottom, top, black, 2);
  c.text(p.x_label, (left + right) / 2, 12, 16, 1, 0);
  c.text("fraction per bin", 22, (bottom + top) / 2, 16, 1, 1, false, 90);
  if (!p.title.empty()) c.text(p.title, p.width / 2, p.height - 10, 18, 1, 2, true);
  // One step outline per series; the legend top right.
  int legend_y = top - 12;
  for (const auto& s : series) {
    std::vector<double> counts(static_cast<std::size_t>(bins), 0.0);
    double n = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double v : s.values) {
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v), hi = std::max(hi, v), ++n;
      const int k = std::clamp(static_cast<int>(std::floor((v - p.x_min) / p.bin)), 0, bins - 1);
      counts[static_cast<std::size_t>(k)] += 1;
    }
    int prev = Y(0);
    for (int k = 0; k < bins; ++k) {
      const int y = Y(n > 0 ? counts[static_cast<std::size_t>(k)] / n : 0);
      const int x0 = X(p.x_min + k * p.bin), x1 = X(std::min(p.x_max, p.x_min + (k + 1) * p.bin));
      c.vline(x0, std::min(prev, y), std::max(prev, y), s.rgb, 2);
      c.hline(x0, x1, y, s.rgb, 2);
      prev = y;
    }
    c.vline(X(p.x_max), Y(0), prev, s.rgb, 2);
    c.box(right - 440, legend_y - 2, right - 410, legend_y + 2, s.rgb);
    const std::string text = s.label + (n > 0 ? "  (" + fmt("%.0f", n) + ", " + fmt("%.2f", lo) +
                                                    " to " + fmt("%.2f", hi) + ")"
                                              : "  (empty)");
    c.text(text, right - 402, legend_y, 14, 0, 1);
    legend_y -= 22;
  }

  vtkNew<vtkImageData> img;
  img->SetDimensions(p.width, p.height, 1);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  std::copy(c.pixels().begin(), c.pixels().end(),
            static_cast<unsigned char*>(img->GetScalarPointer()));
  OutputTransaction tx;
  const std::string tmp = tx.add(path);
  vtkNew<vtkPNGWriter> w;
  w->SetInputData(img);
  w->SetFileName(tmp.c_str());
  w->Write();
  if (w->GetErrorCode() != 0) throw IoError(path + ": cannot write the PNG");
  tx.commit();
}

}  // namespace treemesh::io
