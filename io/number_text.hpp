#pragma once
// A double as text that reads back to the same bits (17 significant digits), for files that are
// read again: calibration caches, regression references, XDMF times.

#include <cstdio>
#include <string>

namespace ballast::io {

inline std::string exact_number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace ballast::io
