#pragma once
// Records a tensile curve from two sphere groups during one stage: stress = load-group force along
// z / area, strain = prescribed displacement of the load group relative to the grip / gauge length.
// Used by the geocell calibration tests (fast and slow).

#include "engine/scenario/builder.hpp"
#include "engine/scenario/runner.hpp"
#include "io/scenario_yaml.hpp"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace ballast::test {

/// Stress-strain curve of a group-pulled specimen.
class GroupTensileProbe final : public RunObserver {
 public:
  GroupTensileProbe(std::string stage, double area, double length) : stage_(std::move(stage)), area_(area), length_(length) {}

  void stage_started(const System& sys, const StageProgress& prog) override {
    active_ = prog.stage->name == stage_;
    if (!active_) return;
    d0_ = sys.find_group("load")->displacement.z() - sys.find_group("grip")->displacement.z();
    bonds_at_start = static_cast<std::int64_t>(sys.bonds.intact());
    spheres = sys.stats().spheres;
  }
  void step_done(const System& sys, const StageProgress&) override {
    if (!active_) return;
    const SphereGroup* load = sys.find_group("load");
    const SphereGroup* grip = sys.find_group("grip");
    strain.push_back((load->displacement.z() - grip->displacement.z() - d0_) / length_);
    // The bonds pull the load group down (-z) while it moves up: tension is -F_z.
    stress.push_back(-load->force.z() / area_);
    grip_stress.push_back(grip->force.z() / area_);
    broken.push_back(static_cast<std::int64_t>(sys.bonds.broken_total()));
  }
  void stage_finished(const System&, const StageProgress&, bool) override { active_ = false; }

  [[nodiscard]] std::size_t peak() const {
    return static_cast<std::size_t>(std::max_element(stress.begin(), stress.end()) - stress.begin());
  }
  /// Least-squares slope through the origin-free points with stress in [lo, hi] x peak, before it.
  [[nodiscard]] double slope(double lo, double hi) const {
    const std::size_t k = peak();
    const double smax = stress[k];
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < k; ++i) {
      if (stress[i] < lo * smax || stress[i] > hi * smax) continue;
      n += 1;
      sx += strain[i];
      sy += stress[i];
      sxx += strain[i] * strain[i];
      sxy += strain[i] * stress[i];
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
  }

  std::vector<double> strain, stress, grip_stress;
  std::vector<std::int64_t> broken;
  std::int64_t bonds_at_start = 0;
  std::int64_t spheres = 0;

 private:
  std::string stage_;
  double area_, length_;
  bool active_ = false;
  double d0_ = 0.0;
};

}  // namespace ballast::test
