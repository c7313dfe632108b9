#include "study/reference_case.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <charconv>
#include <cmath>
#include <ctime>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/sha256.hpp"
#include "model/common/errors.hpp"
#include "model/system/vehicle_track_system.hpp"
#include "run/system_factory.hpp"

namespace railflex::study {

namespace fs = std::filesystem;

namespace {

std::string number(double v) { return fmt::format("{}", v); }

// The values of a resolved case, canonical: its comments (which record where each value came
// from, a default or a --set) dropped and every number printed as the double it is, so that
// two levels with the same values are the same run ("480" and "480.0" alike).
void canonical(const toml::node& n, const std::string& path, std::string& out) {
  if (const auto* t = n.as_table()) {
    for (const auto& [k, v] : *t) canonical(v, path + "." + std::string(k.str()), out);
    return;
  }
  if (const auto* a = n.as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i)
      canonical(*a->get(i), path + "[" + std::to_string(i) + "]", out);
    return;
  }
  out += path + "=";
  if (const auto i = n.value<std::int64_t>(); i && n.is_integer())
    out += fmt::format("{:.17g}", static_cast<double>(*i));
  else if (const auto d = n.value<double>(); d && n.is_floating_point())
    out += fmt::format("{:.17g}", *d);
  else if (const auto b = n.value<bool>())
    out += *b ? "true" : "false";
  else if (const auto str = n.value<std::string>())
    out += "\"" + *str + "\"";
  out += "\n";
}
std::string values_only(const std::string& resolved_toml) {
  std::string out;
  try {
    canonical(toml::parse(resolved_toml), "", out);
  } catch (const toml::parse_error&) {
    return resolved_toml;  // as written: only a byte-identical case is reused
  }
  return out;
}

// A ladder level of the case with the given overrides, at rtol (atol scaled by the case's
// atol / rtol, and the velocity atol likewise).
struct CaseLevels {
  fs::path file;
  std::vector<std::string> base;
  double t_end = 0.0;

  LadderLevel level(const std::string& label, double h, const std::vector<std::string>& sets,
                    double rtol) const {
    std::vector<std::string> all = base;
    all.insert(all.end(), sets.begin(), sets.end());
    const io::RunCase probe = io::load_run_case(file, all, t_end);
    const double ratio = rtol / probe.solver.rtol;
    all.push_back("solver.rtol=" + number(rtol));
    all.push_back("solver.atol=" + number(probe.solver.atol * ratio));
    if (probe.solver.atol_velocity > 0.0)
      all.push_back("solver.atol_velocity=" + number(probe.solver.atol_velocity * ratio));
    auto rc = std::make_shared<const io::RunCase>(io::load_run_case(file, all, t_end));
    auto cfg = std::make_shared<const model::SystemConfig>(run::system_config(*rc));
    LadderLevel l;
    l.label = label;
    l.h = h;
    l.make_system = [cfg] { return std::make_unique<model::VehicleTrackSystem>(*cfg); };
    {
      const model::VehicleTrackSystem probe_system(*cfg);
      l.options = run::integrator_options(rc->solver, probe_system);
    }
    l.integrator = rc->solver.name;
    l.reuse_key = values_only(rc->resolved_toml);  // the same values: the same run
    return l;
  }
};

std::vector<double> output_times(const io::RunCase& c) {
  std::vector<double> t;
  const double dt = 1.0 / c.run.sample_rate;
  for (long k = 1;; ++k) {
    const double tk = static_cast<double>(k) * dt;
    if (tk > c.run.t_end * (1.0 + 1e-12)) break;
    t.push_back(std::min(tk, c.run.t_end));
  }
  return t;
}

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace

ReferencePlan default_plan(const io::RunCase& c) {
  ReferencePlan p;
  p.tolerances = {1e-6, 1e-7, 1e-8, 1e-9};
  p.channels = {"w1l_normal_force", "w1l_lateral_force", "ab1l_acc_z"};
  p.window_begin = c.run.transient;
  const model::SystemConfig& s = c.system;
  if (s.track.kind == model::TrackKind::kFlexible) {
    Refinement r;
    r.name = "rail elements per bay";
    const int n = s.track.params.elements_per_bay;
    for (int f : {1, 2, 4}) {
      r.sets.push_back({"track.rail.elements_per_bay=" + std::to_string(n * f)});
      r.h.push_back(1.0 / (n * f));
    }
    p.refinements.push_back(r);
    if (s.track.window == model::TrackWindow::kMoving) {
      Refinement w;
      w.name = "track window";
      w.asymptotic = false;  // the truncation of the track is not a power of a length
      for (double f : {1.0, 2.0, 4.0}) {
        w.sets.push_back({"track.window_ahead=" + number(s.track.window_ahead * f),
                          "track.window_behind=" + number(s.track.window_behind * f),
                          "track.window_end_zone=" + number(s.track.window_end_zone * f)});
        w.h.push_back(1.0 / f);
      }
      p.refinements.push_back(w);
    }
  }
  if (s.wheelset.model != model::WheelsetModel::kRigid && s.wheelset.max_frequency_hz > 0) {
    Refinement m;
    m.name = "wheelset modes";
    m.asymptotic = false;
    for (double f : {1.0, 1.5, 2.0}) {
      m.sets.push_back({"wheelset.fmax=" + number(s.wheelset.max_frequency_hz * f)});
      m.h.push_back(1.0 / f);
    }
    p.refinements.push_back(m);
  }
  if (s.contact.creep_law == model::CreepLaw::kFastsim) {
    Refinement g;
    g.name = "FASTSIM grid";
    for (int f : {1, 2, 4}) {
      g.sets.push_back({"contact.fastsim.nx=" + std::to_string(s.contact.fastsim.nx * f),
                        "contact.fastsim.ny=" + std::to_string(s.contact.fastsim.ny * f)});
      g.h.push_back(1.0 / f);
    }
    p.refinements.push_back(g);
  }
  return p;
}

std::vector<std::string> describe_plan(const fs::path& file,
                                       const std::vector<std::string>& overrides,
                                       const ReferencePlan& plan, double t_end) {
  std::vector<std::string> lines;
  const io::RunCase c = io::load_run_case(file, overrides, t_end);
  // Calibration: the coarsest level over min(t_end, 0.02 s).
  const CaseLevels cal{file, overrides, std::min(c.run.t_end, 0.02)};
  const double t_cal = std::min(c.run.t_end, 0.02);
  const LadderLevel l0 =
      cal.level("calibration", 1.0, {"run.transient=0"}, plan.tolerances.front());
  const double c0 = cpu_seconds();
  run_level(l0, {}, {t_cal}, t_cal);
  const double rate = (cpu_seconds() - c0) / t_cal;  // CPU s per simulated s (start included)
  // Steps grow about as tol^(-1/3) for these cases (docs/reference-solutions.md).
  auto cost = [&](double rtol, double refine) {
    return rate * c.run.t_end * std::pow(plan.tolerances.front() / rtol, 1.0 / 3.0) * refine;
  };
  double total = 0.0;
  for (double tol : plan.tolerances) {
    const double s = cost(tol, 1.0);
    total += s;
    lines.push_back(fmt::format("tolerance ladder: rtol = {:g}: ~{:.0f} CPU s", tol, s));
  }
  for (const auto& r : plan.refinements)
    for (std::size_t k = 0; k < r.sets.size(); ++k) {
      // A refinement by h0 / h_k multiplies the unknowns (rail elements, window length) or the
      // modes (about linear in cost).
      const double s = cost(plan.tolerances.back(), r.h.front() / r.h[k]);
      total += s;
      lines.push_back(fmt::format("{}: {}: ~{:.0f} CPU s", r.name, fmt::join(r.sets[k], " "), s));
    }
  lines.push_back(fmt::format(
      "total ~{:.0f} CPU s (calibration: {:.1f} CPU s per simulated s at rtol {:g}, {} s "
      "simulated per run)",
      total, rate, plan.tolerances.front(), c.run.t_end));
  return lines;
}

ReferenceSolution compute_reference_solution(
    const fs::path& file, const std::vector<std::string>& overrides, const ReferencePlan& plan,
    double t_end, const std::function<void(const std::string&, const LevelRun&)>& progress) {
  ReferenceSolution out;
  const double c0 = cpu_seconds();
  const io::RunCase c = io::load_run_case(file, overrides, t_end);
  const CaseLevels levels{file, overrides, t_end};
  const auto times = output_times(c);
  LadderOptions o;
  o.target = plan.target;
  o.window_begin = plan.window_begin;
  o.max_cpu_s = plan.max_cpu_s;
  std::map<std::string, LevelRun> runs_by_case;
  o.runs_by_key = &runs_by_case;
  // 1. Tolerances, at the case's discretisation.
  {
    std::vector<LadderLevel> ladder;
    for (double tol : plan.tolerances)
      ladder.push_back(levels.level(fmt::format("rtol = {:g}", tol), tol, {}, tol));
    LadderOptions ot = o;
    ot.max_order_used = 1.0;  // tolerance proportionality (study/reference.hpp)
    out.tolerance =
        run_ladder(ladder, plan.channels, times, c.run.t_end, ot, [&](const LevelRun& r) {
          if (progress) progress("tolerance", r);
        });
  }
  double rtol = plan.tolerances.front();
  for (const auto& r : out.tolerance.runs)
    if (r.ok) rtol = r.h;
  // 2. Each discretisation, at that tolerance, the earlier ones at their finest values.
  std::vector<std::string> finest_sets;
  for (const auto& ref : plan.refinements) {
    std::vector<LadderLevel> ladder;
    for (std::size_t k = 0; k < ref.sets.size(); ++k) {
      std::vector<std::string> sets = finest_sets;
      sets.insert(sets.end(), ref.sets[k].begin(), ref.sets[k].end());
      ladder.push_back(levels.level(fmt::format("{}: {}", ref.name, fmt::join(ref.sets[k], " ")),
                                    ref.h[k], sets, rtol));
    }
    LadderOptions od = o;
    od.stop_when_converged = false;  // all levels: the finest is the reference
    if (o.max_cpu_s > 0.0) od.max_cpu_s = std::max(0.0, o.max_cpu_s - (cpu_seconds() - c0));
    LadderResult lr =
        run_ladder(ladder, plan.channels, times, c.run.t_end, od, [&](const LevelRun& r) {
          if (progress) progress(ref.name, r);
        });
    if (!ref.asymptotic)
      for (auto& e : lr.channels) {
        // No convergence order for a truncation: the last change, times the safety factor.
        e.order = kNoEstimate, e.order_confirmed = !e.change_rms.empty();
        e.error_rms = e.change_rms.empty() ? kNoEstimate : o.safety * e.change_rms.back();
        e.error_max = e.change_max.empty() ? kNoEstimate : o.safety * e.change_max.back();
        e.converged = e.error_rms <= o.target * e.scale;
      }
    finest_sets.insert(finest_sets.end(), ref.sets.back().begin(), ref.sets.back().end());
    out.refinements.push_back(std::move(lr));
    out.refinement_names.push_back(ref.name);
  }
  // 3. The reference: the finest run, and the error parts.
  const LevelRun* finest = nullptr;
  for (const auto& r : out.tolerance.runs)
    if (r.ok) finest = &r;
  for (const auto& l : out.refinements)
    for (const auto& r : l.runs)
      if (r.ok) finest = &r;
  if (!finest) throw ModelError("reference: no run of the ladder succeeded");
  out.reference = finest->samples;
  out.finest_label = finest->label;
  out.converged = out.tolerance.converged;
  out.message = out.tolerance.message;
  for (std::size_t ch = 0; ch < plan.channels.size(); ++ch) {
    ChannelError e;
    const auto& te = out.tolerance.channels.at(ch);
    e.channel = te.channel, e.unit = te.unit;
    e.time_rms = te.error_rms, e.time_max = te.error_max;
    bool ok = te.converged;
    e.scale = te.scale;
    for (std::size_t k = 0; k < out.refinements.size(); ++k) {
      const LadderResult& lr = out.refinements[k];
      if (ch >= lr.channels.size()) {  // no level of this ladder ran: no estimate
        e.discretisation.push_back(
            {out.refinement_names[k], kNoEstimate, kNoEstimate, kNoEstimate, false});
        ok = false;
        if (out.message.empty())
          out.message = fmt::format("not converged: the refinement '{}' failed: {}",
                                    out.refinement_names[k], lr.message);
        continue;
      }
      const auto& de = lr.channels[ch];
      e.scale = de.scale;
      e.discretisation.push_back(
          {out.refinement_names[k], de.error_rms, de.error_max, de.order, de.order_confirmed});
      ok = ok && de.converged;
      if (!de.converged && out.message.empty())
        out.message =
            fmt::format("not converged: {} under the refinement '{}' (estimated {:.3g} {})",
                        de.channel, out.refinement_names[k], de.error_rms, de.unit);
    }
    e.total_rms = e.time_rms, e.total_max = e.time_max;
    for (const auto& p : e.discretisation) e.total_rms += p.rms, e.total_max += p.max;
    e.converged = ok;
    out.converged = out.converged && ok;
    out.errors.push_back(e);
  }
  out.cpu_s = cpu_seconds() - c0;
  return out;
}

namespace {

std::string full(double v) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v);  // shortest round-trip form
  return std::string(b, r.ptr);
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json ladder_json(const LadderResult& l) {
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& r : l.runs)
    runs.push_back({{"label", r.label},
                    {"h", r.h},
                    {"ok", r.ok},
                    {"message", r.message},
                    {"cpu_s", r.cpu_s},
                    {"steps", r.steps}});
  nlohmann::json ch = nlohmann::json::array();
  for (const auto& e : l.channels)
    ch.push_back({{"channel", e.channel},
                  {"unit", e.unit},
                  {"scale", e.scale},
                  {"change_rms", e.change_rms},
                  {"change_max", e.change_max},
                  {"order", num(e.order)},
                  {"order_confirmed", e.order_confirmed},
                  {"error_rms", num(e.error_rms)},
                  {"error_max", num(e.error_max)},
                  {"converged", e.converged}});
  return {{"runs", runs}, {"channels", ch}, {"converged", l.converged}, {"message", l.message}};
}

}  // namespace

void write_reference(const fs::path& dir, const ReferenceSolution& ref, const ReferencePlan& plan,
                     const io::RunCase& run_case) {
  fs::create_directories(dir);
  {
    std::ostringstream s;
    s << "t";
    for (const auto& c : ref.reference.channels) s << ',' << c;
    s << '\n';
    for (std::size_t k = 0; k < ref.reference.t.size(); ++k) {
      s << full(ref.reference.t[k]);
      for (const auto& v : ref.reference.values) s << ',' << full(v[k]);
      s << '\n';
    }
    io::write_file_atomically(dir / "reference.csv", s.str());
  }
  nlohmann::json j;
  j["format"] = "railflex-reference";
  j["format_version"] = 1;
  j["case"] = {{"file", run_case.file.string()},
               {"resolved_sha256", io::sha256_hex(run_case.resolved_toml)},
               {"resolved", run_case.resolved_toml}};
  j["plan"] = {{"tolerances", plan.tolerances},
               {"channels", plan.channels},
               {"target", plan.target},
               {"window_begin_s", plan.window_begin}};
  j["finest"] = ref.finest_label;
  j["converged"] = ref.converged;
  j["message"] = ref.message;
  j["cpu_s"] = ref.cpu_s;
  nlohmann::json ch = nlohmann::json::array();
  for (const auto& e : ref.errors) {
    nlohmann::json parts = nlohmann::json::array();
    for (const auto& p : e.discretisation)
      parts.push_back({{"refinement", p.refinement},
                       {"rms", num(p.rms)},
                       {"max", num(p.max)},
                       {"order", num(p.order)},
                       {"order_confirmed", p.order_confirmed}});
    ch.push_back({{"channel", e.channel},
                  {"unit", e.unit},
                  {"scale", e.scale},
                  {"time", {{"rms", num(e.time_rms)}, {"max", num(e.time_max)}}},
                  {"discretisation", parts},
                  {"total", {{"rms", num(e.total_rms)}, {"max", num(e.total_max)}}},
                  {"total_over_scale", num(e.scale > 0 ? e.total_rms / e.scale : kNoEstimate)},
                  {"converged", e.converged}});
  }
  j["channels"] = ch;
  j["ladders"] = {{"tolerance", ladder_json(ref.tolerance)}};
  for (std::size_t k = 0; k < ref.refinements.size(); ++k)
    j["ladders"][ref.refinement_names[k]] = ladder_json(ref.refinements[k]);
  io::write_file_atomically(dir / "reference.json", j.dump(2) + "\n");
  // One row per run.
  std::ostringstream s;
  s << "ladder,label,h,ok,cpu_s,steps\n";
  auto rows = [&](const std::string& name, const LadderResult& l) {
    for (const auto& r : l.runs)
      s << name << ",\"" << r.label << "\"," << full(r.h) << ',' << (r.ok ? 1 : 0) << ','
        << fmt::format("{:.3f}", r.cpu_s) << ',' << r.steps << '\n';
  };
  rows("tolerance", ref.tolerance);
  for (std::size_t k = 0; k < ref.refinements.size(); ++k)
    rows(ref.refinement_names[k], ref.refinements[k]);
  io::write_file_atomically(dir / "ladder.csv", s.str());
}

StoredReference read_reference(const fs::path& json_file) {
  std::ifstream in(json_file);
  if (!in) throw InputError(fmt::format("reference '{}' not found", json_file.string()));
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: not a railflex reference (invalid JSON: {})",
                                 json_file.string(), e.what()));
  }
  if (j.value("format", "") != "railflex-reference")
    throw InputError(fmt::format("{}: not a railflex reference (format '{}')", json_file.string(),
                                 j.value("format", "")));
  StoredReference r;
  r.case_sha256 = j["case"].value("resolved_sha256", "");
  for (const auto& c : j["channels"]) {
    ChannelError e;
    e.channel = c.value("channel", "");
    e.unit = c.value("unit", "");
    e.scale = c.value("scale", 0.0);
    auto val = [](const nlohmann::json& v) {
      return v.is_number() ? v.get<double>() : kNoEstimate;
    };
    e.time_rms = val(c["time"]["rms"]), e.time_max = val(c["time"]["max"]);
    e.total_rms = val(c["total"]["rms"]), e.total_max = val(c["total"]["max"]);
    e.converged = c.value("converged", false);
    r.errors.push_back(e);
    r.samples.channels.push_back(e.channel);
    r.samples.units.push_back(e.unit);
  }
  const fs::path csv = json_file.parent_path() / "reference.csv";
  std::ifstream cs(csv);
  if (!cs) throw InputError(fmt::format("{}: missing beside {}", csv.string(), json_file.string()));
  std::string line;
  std::getline(cs, line);  // header
  r.samples.values.assign(r.samples.channels.size(), {});
  while (std::getline(cs, line)) {
    std::stringstream ls(line);
    std::string f;
    std::getline(ls, f, ',');
    r.samples.t.push_back(std::stod(f));
    for (auto& v : r.samples.values) {
      std::getline(ls, f, ',');
      v.push_back(std::stod(f));
    }
  }
  return r;
}

}  // namespace railflex::study
