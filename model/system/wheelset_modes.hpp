#pragma once
// The wheelset modes a model keeps (Zhong et al. 2016, Table 2: Model I rigid, II umbrella,
// III bending, IV both; or an explicit list) with their modal mass, circular frequency and
// damping ratio. The same modes serve all four wheelsets.

#include <vector>

#include "model/system/system_config.hpp"

namespace railflex::model {

struct SelectedModes {
  const wheelset::WheelsetModalData* data = nullptr;  // null for rigid wheelsets
  std::vector<int> ids;                               // indices into data->modes
  std::vector<double> mass, omega, zeta;              // [kg m^2-ish], [rad/s], [-]
  int count() const { return static_cast<int>(ids.size()); }
  const wheelset::WheelsetMode& mode(int j) const {
    return data->modes[static_cast<std::size_t>(ids[static_cast<std::size_t>(j)])];
  }
};

// The per-mode overrides (WheelsetConfig::mode_overrides) replace omega and zeta of their mode.
// Throws InputError when a flexible model keeps no mode of the modal data, or an override names
// a mode the model does not keep.
SelectedModes select_modes(const WheelsetConfig& config);

}  // namespace railflex::model
