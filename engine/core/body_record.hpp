#pragma once
// What the generator knows about each cluster body and the snapshot does not: the template it
// was made from and its sizes (written to bodies.csv by io/, read by `ballast report`).

#include "engine/core/types.hpp"

#include <string>

namespace ballast {

/// One generated cluster body: its template and sizes.
struct BodyRecord {
  BodyId body = -1;
  int template_index = 0;     ///< position of the template in its source's list (0-based)
  std::string template_name;  ///< the template file's stem
  double size = 0.0;          ///< enclosing-sphere diameter, m
  double graded_size = 0.0;   ///< the size drawn from the grading (its measure), m; = size for a single cluster
};

}  // namespace ballast
