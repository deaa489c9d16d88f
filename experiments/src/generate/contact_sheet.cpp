#include "reefmap/experiments/generate/contact_sheet.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace reefmap {
namespace {

const cv::Scalar kTextColour(255, 255, 255);
const cv::Scalar kStripColour(32, 32, 32);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.4;

struct Panel {
  cv::Mat image;  // CV_8UC3 RGB
  std::string caption;
};

cv::Mat ColourDepth(const cv::Mat& depth_m, double lo, double hi) {
  cv::Mat scaled(depth_m.size(), CV_8UC1);
  const double span = std::max(hi - lo, 1e-6);
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* in = depth_m.ptr<float>(v);
    std::uint8_t* out = scaled.ptr<std::uint8_t>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      const double t = std::clamp((in[u] - lo) / span, 0.0, 1.0);
      out[u] = static_cast<std::uint8_t>(std::lround(t * 255.0));
    }
  }
  cv::Mat bgr, rgb;
  cv::applyColorMap(scaled, bgr, cv::COLORMAP_TURBO);
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* in = depth_m.ptr<float>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      if (!IsValidDepth(in[u])) rgb.at<cv::Vec3b>(v, u) = cv::Vec3b(0, 0, 0);
    }
  }
  return rgb;
}

std::string Format(const char* format, double a, double b = 0.0) {
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), format, a, b);
  return buffer;
}

// Class swatches and names in rows that fit `width`.
cv::Mat Legend(const ClassList& classes, int width, int row_px) {
  std::vector<cv::Point> origins;
  int x = 4, rows = 1;
  for (const ClassInfo& c : classes.classes()) {
    const int w = row_px + 4 + cv::getTextSize(c.name, kFont, kFontScale, 1, nullptr).width + 12;
    if (x + w > width && x > 4) {
      x = 4;
      ++rows;
    }
    origins.emplace_back(x, (rows - 1) * row_px);
    x += w;
  }
  cv::Mat legend(rows * row_px, width, CV_8UC3, kStripColour);
  for (std::size_t k = 0; k < classes.size(); ++k) {
    const ClassInfo& c = classes[k];
    const cv::Point o = origins[k];
    cv::rectangle(legend, cv::Rect(o.x, o.y + 3, row_px - 6, row_px - 6), cv::Scalar(c.r, c.g, c.b),
                  cv::FILLED);
    cv::putText(legend, c.name, cv::Point(o.x + row_px, o.y + row_px - 5), kFont, kFontScale,
                kTextColour, 1, cv::LINE_AA);
  }
  return legend;
}

}  // namespace

Status ContactSheetOptions::Validate() const {
  if (!std::isfinite(min_depth_m) || !std::isfinite(max_depth_m) || min_depth_m < 0.0) {
    return Status::Error("min_depth_m and max_depth_m must be finite and ≥ 0");
  }
  if (max_depth_m < min_depth_m) return Status::Error("max_depth_m must be ≥ min_depth_m");
  if (caption_px < 12) return Status::Error("caption_px must be ≥ 12");
  if (legend_row_px < 12) return Status::Error("legend_row_px must be ≥ 12");
  return Status::Ok();
}

cv::Mat ColourLabels(const cv::Mat& labels, const ClassList& classes) {
  std::vector<cv::Vec3b> lut(static_cast<std::size_t>(kUnknownClassId) + 1, cv::Vec3b(128, 128, 128));
  lut[kUnknownClassId] = cv::Vec3b(0, 0, 0);
  for (const ClassInfo& c : classes.classes()) lut[c.id] = cv::Vec3b(c.r, c.g, c.b);
  cv::Mat out(labels.size(), CV_8UC3);
  for (int v = 0; v < labels.rows; ++v) {
    const std::uint16_t* in = labels.ptr<std::uint16_t>(v);
    cv::Vec3b* row = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < labels.cols; ++u) row[u] = lut[in[u]];
  }
  return out;
}

cv::Mat MakeContactSheet(const Frame& frame, const ClassList& classes,
                         const ContactSheetOptions& options) {
  options.Validate().WithContext("contact sheet: ").ThrowIfError();
  if (frame.rgb.empty() || frame.depth_m.empty()) {
    throw InputError("frame " + std::to_string(frame.index) + " has no rgb or depth image");
  }
  double lo = options.min_depth_m, hi = options.max_depth_m;
  if (lo == 0.0 && hi == 0.0) {
    lo = std::numeric_limits<double>::infinity();
    hi = 0.0;
    for (int v = 0; v < frame.depth_m.rows; ++v) {
      const float* row = frame.depth_m.ptr<float>(v);
      for (int u = 0; u < frame.depth_m.cols; ++u) {
        if (!IsValidDepth(row[u])) continue;
        lo = std::min(lo, static_cast<double>(row[u]));
        hi = std::max(hi, static_cast<double>(row[u]));
      }
    }
    if (hi == 0.0) lo = 0.0;
  }

  std::vector<Panel> panels;
  panels.push_back({frame.rgb, "rgb"});
  panels.push_back({ColourDepth(frame.depth_m, lo, hi), Format("depth %.2f - %.2f m", lo, hi)});
  const bool has_gt = !frame.gt_labels.empty();
  const bool has_labels = !frame.labels.empty();
  if (has_gt) panels.push_back({ColourLabels(frame.gt_labels, classes), "gt labels"});
  if (has_labels) {
    cv::Mat noisy = ColourLabels(frame.labels, classes);
    std::string caption = "labels";
    if (has_gt) {
      std::size_t differ = 0;
      for (int v = 0; v < noisy.rows; ++v) {
        const std::uint16_t* a = frame.labels.ptr<std::uint16_t>(v);
        const std::uint16_t* b = frame.gt_labels.ptr<std::uint16_t>(v);
        for (int u = 0; u < noisy.cols; ++u) {
          if (a[u] == b[u]) continue;
          noisy.at<cv::Vec3b>(v, u) = cv::Vec3b(255, 255, 255);
          ++differ;
        }
      }
      caption = Format("labels: %.1f %% differ (white)", 100.0 * differ / frame.labels.total());
    }
    panels.push_back({noisy, caption});
  }

  const int w = frame.rgb.cols, h = frame.rgb.rows;
  const int width = w * static_cast<int>(panels.size());
  const cv::Mat legend = Legend(classes, width, options.legend_row_px);
  cv::Mat sheet(options.caption_px + h + (classes.empty() ? 0 : legend.rows), width, CV_8UC3,
                kStripColour);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const int x = static_cast<int>(k) * w;
    panels[k].image.copyTo(sheet(cv::Rect(x, options.caption_px, w, h)));
    cv::putText(sheet, panels[k].caption, cv::Point(x + 4, options.caption_px - 5), kFont,
                kFontScale, kTextColour, 1, cv::LINE_AA);
  }
  if (!classes.empty()) legend.copyTo(sheet(cv::Rect(0, options.caption_px + h, width, legend.rows)));
  return sheet;
}

}  // namespace reefmap
