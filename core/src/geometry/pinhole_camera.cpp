#include "reefmap/core/geometry/pinhole_camera.h"

#include <cmath>
#include <sstream>

namespace reefmap {

Status PinholeCamera::Validate() const {
  std::ostringstream msg;
  if (!std::isfinite(fx) || fx == 0.0) {
    msg << "fx must be finite and non-zero (got " << fx << ")";
  } else if (!std::isfinite(fy) || fy == 0.0) {
    msg << "fy must be finite and non-zero (got " << fy << ")";
  } else if (!std::isfinite(cx) || !std::isfinite(cy)) {
    msg << "cx and cy must be finite (got " << cx << ", " << cy << ")";
  } else if (width <= 0 || height <= 0) {
    msg << "width and height must be positive (got " << width << "x" << height << ")";
  } else {
    return Status::Ok();
  }
  return Status::Error(msg.str());
}

PinholeCamera PinholeCamera::Scaled(double factor) const {
  PinholeCamera c = *this;
  c.fx *= factor;
  c.fy *= factor;
  // Pixel centres: continuous coordinate x maps to (x + 0.5)·factor − 0.5.
  c.cx = (cx + 0.5) * factor - 0.5;
  c.cy = (cy + 0.5) * factor - 0.5;
  c.width = static_cast<int>(std::lround(width * factor));
  c.height = static_cast<int>(std::lround(height * factor));
  return c;
}

}  // namespace reefmap
