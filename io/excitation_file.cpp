#include "io/excitation_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "io/case_file.hpp"
#include "io/irregularity_file.hpp"
#include "model/common/errors.hpp"
#include "model/excitation/harmonic.hpp"
#include "model/excitation/psd_irregularity.hpp"

namespace railflex::io {
namespace {

// Keys, units, defaults and ranges: io/case_keys.cpp.

[[noreturn]] void bad(const CaseTable& t, std::string_view key, std::string_view what) {
  throw InputError(fmt::format("{}: key '{}': {}", t.where(key), t.full_key(key), what));
}

model::Rails rails(const CaseTable& t) {
  const std::string r = t.get<std::string>("rails");
  return r == "left"    ? model::Rails::kLeft
         : r == "right" ? model::Rails::kRight
                        : model::Rails::kBoth;
}

std::unique_ptr<model::Irregularity> harmonic(const CaseTable& t) {
  model::HarmonicParams p;
  p.wavelength = t.get<double>("wavelength");
  p.amplitude = t.get<double>("amplitude");
  p.component = model::parse_component(t.get<std::string>("component"));
  p.rails = rails(t);
  p.x_start = t.get<double>("x_start");
  p.fade_in = t.get<double>("fade_in");
  p.phase = t.get<double>("phase");
  try {
    return std::make_unique<model::HarmonicIrregularity>(p);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: {}", t.where(), e.what()));
  }
}

std::unique_ptr<model::Irregularity> psd(const CaseTable& t) {
  model::PsdParams p;
  p.family = model::parse_spectrum_family(t.get<std::string>("spectrum"));
  p.fra_class = t.get<int>("fra_class");
  const std::string comps = t.get<std::string>("components");
  p.components.clear();
  std::size_t pos = 0;
  while (pos <= comps.size()) {
    const auto comma = comps.find(',', pos);
    std::string name =
        comps.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    name.erase(0, name.find_first_not_of(' '));
    name.erase(name.find_last_not_of(' ') + 1);
    try {
      p.components.push_back(model::parse_component(name));
    } catch (const std::invalid_argument& e) {
      bad(t, "components", fmt::format("{} (a comma-separated list)", e.what()));
    }
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  // FRA alignment, cross-level and gauge are unverified (⚠️, docs/references.md §R6.3): use
  // them only on explicit request.
  const bool allow = t.get<bool>("allow_unverified");
  for (model::Component c : p.components)
    if (!model::spectrum_verified({p.family, c, p.fra_class}) && !allow)
      bad(t, "components",
          fmt::format("the {} {} spectrum is unverified (docs/references.md §R6.3); set "
                      "allow_unverified = true to use it anyway",
                      model::spectrum_family_name(p.family), model::component_name(c)));
  // Default band: the spectrum's validity range.
  const auto valid = model::spectrum_validity(p.family);
  p.lambda_min = t.get<double>("lambda_min", valid.lambda_min);
  p.lambda_max = t.get<double>("lambda_max", valid.lambda_max);
  p.n_waves = t.get<int>("n_waves");
  p.seed = static_cast<std::uint64_t>(t.get<std::int64_t>("seed"));
  p.scale = t.get<double>("scale");
  p.rails = rails(t);
  std::unique_ptr<model::PsdIrregularity> irr;
  try {
    irr = std::make_unique<model::PsdIrregularity>(p);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: {}", t.where(), e.what()));
  }
  // Optional tabulation for speed: cubic Hermite on exact values and slopes.
  const double step = t.get<double>("tabulate_step");
  const auto xb = t.find<double>("x_begin");  // required only when tabulating
  const auto xe = t.find<double>("x_end");
  if (step == 0) return irr;
  if (step > p.lambda_min / 8)
    bad(t, "tabulate_step",
        fmt::format("must be <= lambda_min / 8 = {} m for accuracy", p.lambda_min / 8));
  if (!xb || !xe) {
    const char* missing = xb ? "x_end" : "x_begin";
    throw InputError(
        fmt::format("{}: missing key '{}' (tabulate_step > 0 needs x_begin and x_end, "
                    "the tabulated range in m)",
                    t.where(), t.full_key(missing)));
  }
  if (!(*xe > *xb)) bad(t, "x_end", "must be larger than x_begin");
  // Bounds on the table (memory: 5 numbers a node) and the work to fill it (every node sums
  // n_waves waves per component): 2e7 nodes, 1e11 wave evaluations.
  const double nodes = (*xe - *xb) / step + 1.0;
  if (nodes > 2e7 || nodes * p.n_waves > 1e11)
    bad(t, "tabulate_step",
        fmt::format("gives {:.3g} table nodes over [{}, {}] m ({:.3g} wave evaluations with "
                    "n_waves = {}), above the limits of 2e7 nodes and 1e11 evaluations: use a "
                    "longer step or a shorter range",
                    nodes, *xb, *xe, nodes * p.n_waves, p.n_waves));
  return std::make_unique<model::TabulatedIrregularity>(irr->tabulate(*xb, *xe, step));
}

}  // namespace

std::unique_ptr<model::IrregularitySum> read_irregularities(const CaseTable& section,
                                                            const std::filesystem::path& base_dir) {
  auto sum = std::make_unique<model::IrregularitySum>();
  for (const auto& [key, node] : section.raw()) {
    const std::string name(key.str());
    if (!node.is_table())
      throw InputError(fmt::format("{}: '{}' must be a table [irregularity.{}] with a type",
                                   section.where(name), section.full_key(name), name));
    const CaseTable t = section.table(name);
    const std::string type = t.get<std::string>("type");
    if (type == "harmonic") {
      sum->add(harmonic(t));
    } else if (type == "psd") {
      sum->add(psd(t));
    } else {
      const std::filesystem::path file = t.data_file("file", base_dir, "measured irregularity");
      sum->add(std::make_unique<model::TabulatedIrregularity>(read_irregularity_csv(file)));
    }
  }
  return sum;
}

std::unique_ptr<model::IrregularitySum> read_case_irregularities(
    const CaseTable& root, const std::filesystem::path& base_dir) {
  if (auto s = root.optional_table("irregularity")) return read_irregularities(*s, base_dir);
  return std::make_unique<model::IrregularitySum>();
}

}  // namespace railflex::io
