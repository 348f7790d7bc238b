#include "twin/added_mass.hpp"

namespace wavetank::twin {

AddedMassModel make_added_mass_model(const HydroSpec& hydro) {
  AddedMassModel m;
  m.coefficient =
      Eigen::Vector3d(hydro.added_mass_surge, hydro.added_mass_sway, hydro.added_mass_heave);
  m.water_density_kg_m3 = hydro.water_density_kg_m3;
  return m;
}

}  // namespace wavetank::twin
