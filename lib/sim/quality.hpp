// Quality presets (SPEC Sec. 6): the resolution a run uses when the scene does not set it.
// Values are checked against settled seeded dx ladders and a draft/standard comparison on the
// paper net; docs/quality.md records the measured errors (also printed in the report).
#pragma once
#include <string>

namespace bd::sim {

struct QualityPreset {
  std::string name;
  double cells_across = 0;   ///< lattice cells across the channel diameter: dx = D / this
  double dem_dt_factor = 0;  ///< DEM step as a fraction of the Hertz contact time
};

/// draft | standard | fine; throws bd::InputError otherwise.
QualityPreset quality_preset(const std::string& name);

}  // namespace bd::sim
