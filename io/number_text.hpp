#pragma once
// A double as text: exact (17 significant digits, reads back to the same bits) for files that are
// read again (calibration caches, regression references, XDMF times), short (6) for tables.

#include <cstdio>
#include <string>

namespace ballast::io {

inline std::string exact_number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

inline std::string short_number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace ballast::io
