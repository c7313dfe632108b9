#include "model/system/wheelset_modes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "model/common/errors.hpp"

namespace railflex::model {

namespace {
bool keep_mode(const WheelsetConfig& w, const wheelset::WheelsetMode& m) {
  if (w.max_frequency_hz > 0 && m.frequency_hz > w.max_frequency_hz) return false;
  switch (w.model) {
    case WheelsetModel::kUmbrella:
      return m.kind == wheelset::ModeKind::umbrella;
    case WheelsetModel::kBending:
      return m.kind == wheelset::ModeKind::bending;
    case WheelsetModel::kFull:
      return m.kind == wheelset::ModeKind::umbrella || m.kind == wheelset::ModeKind::bending;
    default:
      return false;
  }
}
}  // namespace

SelectedModes select_modes(const WheelsetConfig& w) {
  SelectedModes s;
  if (w.model == WheelsetModel::kRigid) return s;
  s.data = &*w.modal;
  if (w.model == WheelsetModel::kExplicit) {
    s.ids = w.modes;
  } else {
    for (std::size_t i = 0; i < s.data->modes.size(); ++i)
      if (keep_mode(w, s.data->modes[i])) s.ids.push_back(static_cast<int>(i));
    if (s.ids.empty())
      throw InputError("wheelset.model: the modal data hold no mode of this model");
  }
  for (int j = 0; j < s.count(); ++j) {
    const auto& m = s.mode(j);
    s.mass.push_back(m.modal_mass);
    s.omega.push_back(2 * M_PI * m.frequency_hz);
    s.zeta.push_back(w.damping_ratio >= 0 ? w.damping_ratio : m.damping_ratio);
  }
  for (const auto& o : w.mode_overrides) {
    const auto it = std::find(s.ids.begin(), s.ids.end(), o.mode);
    if (it == s.ids.end())
      throw InputError(fmt::format(
          "wheelset.mode.{}: mode {} of the modal data is not among the modes the wheelset "
          "model keeps (wheelset.model, wheelset.modes, wheelset.fmax)",
          o.mode + 1, o.mode + 1));
    const auto j = static_cast<std::size_t>(it - s.ids.begin());
    if (o.frequency_hz) s.omega[j] = 2 * M_PI * *o.frequency_hz;
    if (o.damping_ratio) s.zeta[j] = *o.damping_ratio;
  }
  return s;
}

}  // namespace railflex::model
