#include "study/sweep_runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/run_case.hpp"
#include "io/sha256.hpp"
#include "model/common/errors.hpp"
#include "study/sweep.hpp"
#include "study/sweep_analysis.hpp"

namespace railflex::study {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// --- planning ----------------------------------------------------------------------------------

enum class Status { kPending, kOk, kFailed, kInvalid, kError };

const char* status_name(Status s) {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kFailed:
      return "failed";
    case Status::kInvalid:
      return "invalid";
    case Status::kError:
      return "error";
    default:
      return "pending";
  }
}

struct PointState {
  SweepPoint point;
  fs::path dir;
  bool valid = false;  // the case loads (else: invalid before anything runs)
  std::string resolved_sha256;
  std::string cost_class;  // "fe" or "rigid": measured costs refine the estimates per class
  double estimate_s = 0.0;
  json markers = json::object();
  double speed = 0.0, t_end = 0.0, transient = 0.0, sample_rate = 0.0;

  Status status = Status::kPending;
  bool running = false, reused = false;
  int exit_code = 0;
  std::string message;
  json failure;  // failure.json "failure" of a solver failure
  double wall_s = kNaN;
  Clock::time_point started;
  std::optional<PointAnalysis> analysis;
};

// Wall seconds of a run (docs/sweep.md, "Cost model"): start-up plus t_end times a rate per
// simulated second, by track kind; rough figures of this code on one core: FE track with 240
// sleepers ~35 s/s (the track's unknowns dominate, each modal coordinate adds ~1.5 %), rigid
// rails ~1.5 s/s for the 31 vehicle coordinates, in proportion to the coordinates with the modes
// (4 per mode: one per wheelset), the built-in wheelset FE ~0.5 s. Measured costs of finished
// points refine these during the sweep.
void estimate_cost(const io::RunCase& c, PointState& p) {
  const auto& w = c.system.wheelset;
  const bool fe = c.system.track.kind == model::TrackKind::kFlexible;
  std::size_t modes = w.modes.size();
  if (modes == 0)
    modes = w.model == model::WheelsetModel::kUmbrella  ? 2
            : w.model == model::WheelsetModel::kBending ? 6
            : w.model == model::WheelsetModel::kFull    ? 8
                                                        : 0;
  const double m = static_cast<double>(modes);
  double startup = 0.1, rate = 1.5 * (31.0 + 4.0 * m) / 31.0;
  if (fe) {
    const double scale = std::max(1, c.system.track.params.sleeper_count) / 240.0;
    startup += 0.3 * scale;
    rate = 35.0 * scale * (1.0 + 0.015 * m);
  }
  if (modes > 0 && c.wheelset_fe && !w.modal) startup += 0.5;
  p.cost_class = fe ? "fe" : "rigid";
  p.estimate_s = startup + c.run.t_end * rate;
}

// Frequency markers of a point (docs/sweep.md, "Figures"): the case's sleeper spacing and
// harmonic irregularity wavelengths and the modal file's frequencies where the case has them,
// else the sweep file's markers.
json point_markers(const io::RunCase& c, const Markers& m) {
  json j = json::object();
  j["speed"] = c.system.speed;
  if (c.system.track.params.sleeper_spacing > 0.0)
    j["sleeper_spacing"] = c.system.track.params.sleeper_spacing;
  else if (m.sleeper_spacing)
    j["sleeper_spacing"] = *m.sleeper_spacing;
  json waves = json::array();
  try {
    const toml::table t = toml::parse(c.resolved_toml);
    if (const auto* irr = t["irregularity"].as_table())
      for (const auto& [name, node] : *irr)
        if (const auto* e = node.as_table();
            e && e->get("type") && e->get("type")->value_or(std::string()) == "harmonic")
          if (auto w = (*e)["wavelength"].value<double>()) waves.push_back(*w);
  } catch (const std::exception&) {
  }
  if (waves.empty())
    for (double w : m.wavelengths) waves.push_back(w);
  j["wavelengths"] = waves;
  json f = json::object();
  const auto& w = c.system.wheelset;
  if (w.modal && w.model != model::WheelsetModel::kRigid) {
    int nb = 0, nu = 0;
    for (const auto& mode : w.modal->modes) {
      if (w.max_frequency_hz > 0.0 && mode.frequency_hz > w.max_frequency_hz) continue;
      namespace mw = model::wheelset;
      if (mode.kind == mw::ModeKind::bending && mode.plane != mw::BendingPlane::horizontal)
        f[fmt::format("fb{}", ++nb)] = mode.frequency_hz;
      else if (mode.kind == mw::ModeKind::umbrella)
        f[fmt::format("fu{}", ++nu)] = mode.frequency_hz;
    }
  }
  if (f.empty())
    for (const auto& [name, hz] : m.frequencies) f[name] = hz;
  j["frequencies"] = f;
  return j;
}

std::vector<std::string> run_args(const PointState& p) {
  std::vector<std::string> a{"run", p.point.case_file.string(), "--out", p.dir.string(), "--quiet"};
  for (const auto& s : p.point.sets) {
    a.push_back("--set");
    a.push_back(s);
  }
  return a;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::optional<json> read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return std::nullopt;
  try {
    return json::parse(in);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// The markers fb1.., fu1.. of a finished point from its own run (summary.json model.wheelset.
// mode<j>: frequency_hz, kind 0 bending / 1 umbrella, plane 2 = the horizontal twin of a
// vertical bending mode, which is not a separate line): the frequencies the run resolved, so
// the figures mark the modes of the wheelset as modelled (attachments, tuning) rather than
// numbers written in the sweep file. A run without modes keeps the planned markers.
void markers_from_summary(const fs::path& summary_file, json& markers) {
  const auto s = read_json(summary_file);
  if (!s || !s->contains("model") || !(*s)["model"].contains("wheelset")) return;
  const json& w = (*s)["model"]["wheelset"];
  json f = json::object();
  int nb = 0, nu = 0;
  for (int j = 1; w.contains(fmt::format("mode{}", j)); ++j) {
    const json& m = w[fmt::format("mode{}", j)];
    if (!m.contains("frequency_hz") || !m["frequency_hz"].is_number()) continue;
    const int kind = m.value("kind", -1), plane = m.value("plane", 0);
    if (kind == 0 && plane != 2)
      f[fmt::format("fb{}", ++nb)] = m["frequency_hz"];
    else if (kind == 1)
      f[fmt::format("fu{}", ++nu)] = m["frequency_hz"];
  }
  if (!f.empty()) markers["frequencies"] = f;
}

// The message of a run that exited without a result: its "error:" line, else its last line.
std::string log_message(const fs::path& log) {
  std::istringstream in(read_text(log));
  std::string line, last, error;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    if (const auto k = line.find("error: "); k != std::string::npos && error.empty())
      error = line.substr(k + 7);
  }
  return !error.empty() ? error : last;
}

// --- the sweep -----------------------------------------------------------------------------------

class Sweep {
 public:
  explicit Sweep(const SweepOptions& o) : o_(o), def_(load_sweep(o.sweep_file)) {
    out_ =
        fs::absolute(o.out.empty() ? fs::path("out/sweeps") / def_.name : o.out).lexically_normal();
    for (const auto& name : {"point", "dir", "status", "channel", "samples"})
      for (const auto& a : def_.axes)
        if (a.name == name)
          throw InputError(fmt::format("{}: an axis may not be named '{}' (a column of sweep.csv)",
                                       def_.file.string(), name));
    for (auto& p : expand_points(def_)) plan_point(std::move(p));
    make_grid();
  }

  std::size_t run(Executor* given) {
    check_out_dir();
    given_slots_ = given ? given->slots() : 0;
    if (o_.dry_run) {
      list();
      return 0;
    }
    std::unique_ptr<Executor> local;
    if (!given) local = make_local_executor(o_.jobs ? o_.jobs : available_cores());
    Executor& ex = given ? *given : *local;
    jobs_ = ex.slots();
    if (jobs_ == 0) throw InputError("no worker slots (--jobs 0 without MPI workers)");
    fs::create_directories(out_ / "points");
    lock_out_dir();
    io::write_file_atomically(out_ / "sweep.toml", read_text(def_.file));
    for (auto& p : points_) reuse(p);
    wall0_ = Clock::now();
    write_outputs();

    std::vector<std::size_t> queue;
    for (const auto& p : points_)
      if (p.valid && p.status == Status::kPending) queue.push_back(p.point.index);
    std::size_t running = 0;
    auto last_progress = Clock::now() - std::chrono::seconds(10);
    while (!queue.empty() || running > 0) {
      sort_queue(queue);
      while (!queue.empty() && ex.free_slots() > 0) {
        PointState& p = points_[queue.front()];
        queue.erase(queue.begin());
        fs::remove_all(p.dir);
        fs::create_directories(p.dir);
        p.running = true;
        p.started = Clock::now();
        ex.start({p.point.index, run_args(p), p.dir});
        ++running;
      }
      const auto done = ex.wait(0.25);
      for (const auto& d : done) {
        finish(points_.at(d.index), d);
        --running;
      }
      if (!done.empty()) write_outputs();
      const bool last = queue.empty() && running == 0;  // the final line follows
      if (!last && (seconds_since(last_progress) >= 0.5 || !done.empty())) {
        progress(false);
        last_progress = Clock::now();
      }
    }
    write_outputs();
    progress(true);
    return summary();
  }

 private:
  void plan_point(SweepPoint&& sp) {
    PointState p;
    p.point = std::move(sp);
    p.dir = out_ / "points" / p.point.dir_name;
    try {
      const io::RunCase c = io::load_run_case(p.point.case_file, p.point.sets);
      p.valid = true;
      p.resolved_sha256 = io::sha256_hex(c.resolved_toml);
      estimate_cost(c, p);
      p.markers = point_markers(c, def_.markers);
      p.speed = c.system.speed;
      p.t_end = c.run.t_end;
      p.transient = c.run.transient;
      p.sample_rate = c.run.sample_rate;
    } catch (const InputError& e) {
      p.status = Status::kInvalid;
      p.exit_code = 2;
      p.message = e.what();
    }
    points_.push_back(std::move(p));
  }

  // The common frequency grid, from the first valid point's case (docs/sweep.md, "Spectra").
  void make_grid() {
    const auto it = std::find_if(points_.begin(), points_.end(), [](auto& p) { return p.valid; });
    if (it == points_.end()) return;
    const double fs = it->sample_rate;
    const double transient = def_.analysis.transient.value_or(it->transient);
    // Output samples t0 + k/fs up to t_end; the window starts at the first k with k/fs >=
    // transient.
    const auto last_k = static_cast<long>(std::floor(it->t_end * fs * (1.0 + 1e-12)));
    const auto first_k = static_cast<long>(std::ceil(transient * fs * (1.0 - 1e-12)));
    long end_k = last_k;
    if (def_.analysis.duration)
      end_k = std::min(last_k, static_cast<long>(std::floor((transient + *def_.analysis.duration) *
                                                            fs * (1.0 + 1e-12))));
    const auto n = static_cast<std::size_t>(std::max(1L, end_k - first_k + 1));
    double df = def_.analysis.spectrum.resolution;
    if (!(df > 0.0)) df = fft_bin_spacing(n, fs);
    const double fmax = def_.analysis.spectrum.fmax > 0.0 ? def_.analysis.spectrum.fmax : 0.5 * fs;
    grid_ = frequency_grid(df, fmax);
  }

  void check_out_dir() const {
    if (!fs::exists(out_)) return;
    if (!fs::is_directory(out_))
      throw InputError(fmt::format("--out {} is not a directory", out_.string()));
    if (!o_.resume && !o_.dry_run && !fs::is_empty(out_))
      throw InputError(fmt::format(
          "the output directory {} is not empty; use --resume to finish the sweep "
          "there (complete points with the same resolved case are kept), or choose another --out",
          out_.string()));
  }

  // One sweep at a time in a directory: an exclusive lock on OUT/sweep.lock for the life of this
  // process (released by the kernel however it ends, kill -9 included).
  void lock_out_dir() {
    const fs::path lock = out_ / "sweep.lock";
    lock_fd_ = open(lock.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    if (lock_fd_ < 0)
      throw InputError(fmt::format("cannot create {}: {}", lock.string(), std::strerror(errno)));
    if (flock(lock_fd_, LOCK_EX | LOCK_NB) != 0)
      throw InputError(fmt::format("another sweep is running in {} (it holds {})", out_.string(),
                                   lock.string()));
  }

  // A point of an earlier sweep in its directory is kept if its resolved case is this one's
  // (same sha256) and it holds a complete result, or a solver failure (unless --retry-failed).
  void reuse(PointState& p) {
    if (!p.valid || !o_.resume) return;
    const fs::path resolved = p.dir / "case.resolved.toml";
    if (!fs::is_regular_file(resolved) || io::sha256_file(resolved) != p.resolved_sha256) return;
    if (fs::is_regular_file(p.dir / "summary.json") &&
        fs::is_regular_file(p.dir / "timeseries.csv")) {
      try {
        p.analysis = analyse_point(p.dir, def_.analysis, grid_);
        markers_from_summary(p.dir / "summary.json", p.markers);
        p.status = Status::kOk;
        p.reused = true;
        p.wall_s = read_json(p.dir / "summary.json").value_or(json()).value("wall_time_s", kNaN);
      } catch (const InputError&) {
        p.analysis.reset();  // unreadable: run it again
      }
      return;
    }
    // An interrupted run (failure.json "status": "interrupted") is not a result: run it again.
    if (!o_.retry_failed && fs::is_regular_file(p.dir / "failure.json") &&
        read_json(p.dir / "failure.json").value_or(json()).value("status", "") != "interrupted") {
      record_failure(p);
      p.exit_code = 3;
      p.reused = true;
    }
  }

  void record_failure(PointState& p) {
    p.status = Status::kFailed;
    if (const auto f = read_json(p.dir / "failure.json"); f && f->contains("failure")) {
      p.failure = (*f)["failure"];
      p.message = p.failure.value("message", std::string("solver failure"));
    } else {
      p.message = log_message(p.dir / "run.log");
    }
  }

  void finish(PointState& p, const PointDone& d) {
    p.running = false;
    p.wall_s = d.wall_s;
    p.exit_code = d.exit_code;
    if (d.signal != 0) {
      p.status = Status::kError;
      p.message = fmt::format("killed by signal {} ({})", d.signal, strsignal(d.signal));
    } else if (d.exit_code == 0) {
      try {
        p.analysis = analyse_point(p.dir, def_.analysis, grid_);
        markers_from_summary(p.dir / "summary.json", p.markers);
        p.status = Status::kOk;
      } catch (const InputError& e) {
        p.status = Status::kError;
        p.message = fmt::format("the run's outputs cannot be analysed: {}", e.what());
      }
    } else if (d.exit_code == 3) {
      record_failure(p);
    } else {
      p.status = d.exit_code == 2 ? Status::kInvalid : Status::kError;
      p.message = log_message(p.dir / "run.log");
      if (p.message.empty()) p.message = fmt::format("railflex run exited with {}", d.exit_code);
    }
    if (p.status == Status::kOk && !std::isnan(p.wall_s)) measured_[p.cost_class].add(p);
  }

  // Measured over estimated cost of the finished points of a class (1 until one finished).
  struct Ratio {
    double measured = 0.0, estimated = 0.0;
    void add(const PointState& p) {
      measured += p.wall_s;
      estimated += p.estimate_s;
    }
  };
  double factor(const std::string& cost_class) const {
    auto ratio = [](const Ratio& r) { return r.estimated > 0.0 ? r.measured / r.estimated : 1.0; };
    if (const auto it = measured_.find(cost_class); it != measured_.end()) return ratio(it->second);
    Ratio all;
    for (const auto& [k, r] : measured_) all.measured += r.measured, all.estimated += r.estimated;
    return ratio(all);
  }
  double expected(const PointState& p) const { return p.estimate_s * factor(p.cost_class); }

  void sort_queue(std::vector<std::size_t>& q) const {
    std::stable_sort(q.begin(), q.end(), [&](std::size_t a, std::size_t b) {
      return expected(points_[a]) > expected(points_[b]);
    });
  }

  void progress(bool final_line) const {
    if (!o_.progress) return;
    std::size_t done = 0, failed = 0, running = 0, pending = 0;
    double remaining = 0.0, longest = 0.0;
    for (const auto& p : points_) {
      if (p.running) {
        ++running;
        const double left = std::max(0.0, expected(p) - seconds_since(p.started));
        remaining += left;
        longest = std::max(longest, left);
      } else if (p.status == Status::kPending) {
        ++pending;
        remaining += expected(p);
        longest = std::max(longest, expected(p));
      } else {
        ++done;
        if (p.status != Status::kOk) ++failed;
      }
    }
    const double eta =
        std::max(longest, remaining / static_cast<double>(std::max<std::size_t>(1, jobs_)));
    *o_.progress
        << fmt::format(
               "\rsweep: {}/{} done, {} running, {} failed, {} pending  elapsed {}  ETA {}   ",
               done, points_.size(), running, failed, pending, duration_text(seconds_since(wall0_)),
               final_line || (running == 0 && pending == 0) ? "-" : duration_text(eta))
        << (final_line ? "\n" : "") << std::flush;
  }

  static std::string duration_text(double s) {
    if (s < 100.0) return fmt::format("{:.0f} s", s);
    if (s < 6000.0) return fmt::format("{:.0f} min", s / 60.0);
    return fmt::format("{:.1f} h", s / 3600.0);
  }

  void list() const {
    if (!o_.report) return;
    auto& out = *o_.report;
    std::string shape;
    for (const auto& a : def_.axes)
      shape += fmt::format("{}{} {}", shape.empty() ? "" : " x ", a.name, a.values.size());
    out << fmt::format("sweep {}: {} points ({}), output {}\n", def_.name, points_.size(),
                       shape.empty() ? "no axes" : shape, out_.string());
    out << fmt::format("{:>5}  {:<40} {:>10}  {}\n", "point", "directory", "est. cost", "case");
    double total = 0.0, longest = 0.0;
    for (const auto& p : points_) {
      std::string cost = p.valid ? duration_text(p.estimate_s) : "invalid";
      if (p.valid && o_.resume) {
        const fs::path r = p.dir / "case.resolved.toml";
        if (fs::is_regular_file(r) && fs::is_regular_file(p.dir / "summary.json") &&
            io::sha256_file(r) == p.resolved_sha256)
          cost = "reused";
      }
      if (p.valid && cost != "reused") {
        total += p.estimate_s;
        longest = std::max(longest, p.estimate_s);
      }
      out << fmt::format("{:>5}  {:<40} {:>10}  {}\n", p.point.index,
                         (fs::path("points") / p.point.dir_name).string(), cost,
                         p.point.case_file.filename().string());
      std::string sets;
      for (const auto& s : p.point.sets) sets += " --set " + s;
      out << fmt::format("{:>5}  {}\n", "", sets.empty() ? "(no overrides)" : sets.substr(1));
      if (!p.valid) out << fmt::format("{:>5}  invalid: {}\n", "", p.message);
    }
    const std::size_t jobs = given_slots_ ? given_slots_ : o_.jobs ? o_.jobs : available_cores();
    out << fmt::format(
        "estimated run time {} in all; with {} job{} about {} (rough: docs/sweep.md, \"Cost "
        "model\")\n",
        duration_text(total), jobs, jobs == 1 ? "" : "s",
        duration_text(std::max(longest, total / static_cast<double>(jobs))));
  }

  std::size_t summary() const {
    std::size_t ok = 0, reused = 0, bad = 0;
    for (const auto& p : points_) {
      if (p.status == Status::kOk)
        ++ok;
      else
        ++bad;
      if (p.reused) ++reused;
    }
    if (o_.report) {
      *o_.report << fmt::format("sweep {}: {} points, {} ok ({} reused), {} without result\n",
                                def_.name, points_.size(), ok, reused, bad);
      for (const auto& p : points_)
        if (p.status != Status::kOk)
          *o_.report << fmt::format("  {} {}: {}\n", p.point.dir_name, status_name(p.status),
                                    p.message);
      *o_.report << fmt::format(
          "outputs in {}: sweep.csv, spectra/, sweep.json, sweep_costs.csv, points/\n",
          out_.string());
    }
    return bad;
  }

  // --- merged outputs --------------------------------------------------------------------------

  // A channel name as a file name: letters, digits, '_', '-', '.' kept, anything else '-'.
  static std::string file_name(std::string s) {
    for (char& c : s)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
        c = '-';
    return s;
  }

  static std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }

  std::string point_columns(const PointState& p) const {
    std::string s = fmt::format("{},{}", p.point.index, p.point.dir_name);
    for (std::size_t k = 0; k < def_.axes.size(); ++k)
      (s += ',') += csv_field(def_.axes[k].values[p.point.value_of[k]].column);
    (s += ',') += status_name(p.status);
    return s;
  }

  std::string axis_header() const {
    std::string s = "point,dir";
    for (const auto& a : def_.axes) (s += ',') += a.name;
    return s + ",status";
  }

  // Channel names of the points with results, in point order; the sweep's exact names if none.
  std::vector<std::string> channel_union(bool spectra) const {
    std::vector<std::string> out;
    for (const auto& p : points_)
      if (p.analysis)
        for (const auto& c : spectra ? p.analysis->spectrum_channels : p.analysis->channels)
          if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
    if (out.empty())
      out = select_channels({}, spectra ? def_.analysis.spectrum_channels : def_.analysis.channels);
    return out;
  }

  std::string sweep_csv() const {
    std::string s = axis_header() + ",channel,samples,max,min,mean,rms,half_range,dynamic_rms\n";
    const auto channels = channel_union(false);
    for (const auto& p : points_) {
      const std::string head = point_columns(p);
      if (!p.analysis) {
        for (const auto& c : channels) s += head + "," + c + ",0,,,,,,\n";
        continue;
      }
      for (std::size_t i = 0; i < p.analysis->channels.size(); ++i) {
        const auto& r = p.analysis->stats[i];
        s += fmt::format("{},{},{},{},{},{},{},{},{}\n", head, p.analysis->channels[i], r.samples,
                         number_text(r.max), number_text(r.min), number_text(r.mean),
                         number_text(r.rms), number_text(r.half_range), number_text(r.dynamic_rms));
      }
    }
    return s;
  }

  std::string spectrum_csv(const std::string& channel) const {
    std::string s = axis_header();
    for (double f : grid_) (s += ',') += number_text(f);
    s += "\n";
    for (const auto& p : points_) {
      s += point_columns(p);
      const std::vector<double>* a = nullptr;
      if (p.analysis)
        for (std::size_t i = 0; i < p.analysis->spectrum_channels.size(); ++i)
          if (p.analysis->spectrum_channels[i] == channel && !p.analysis->spectra[i].empty())
            a = &p.analysis->spectra[i];
      for (std::size_t k = 0; k < grid_.size(); ++k) (s += ',') += a ? number_text((*a)[k]) : "";
      s += "\n";
    }
    return s;
  }

  std::string costs_csv() const {
    std::string s = "point,dir,status,reused,cost_class,estimated_s,wall_s\n";
    for (const auto& p : points_)
      s += fmt::format("{},{},{},{},{},{},{}\n", p.point.index, p.point.dir_name,
                       p.running ? "running" : status_name(p.status), p.reused ? 1 : 0,
                       p.cost_class, number_text(p.estimate_s), number_text(p.wall_s));
    return s;
  }

  json sweep_json() const {
    json j;
    j["format"] = "railflex-sweep";
    j["format_version"] = 1;
    j["name"] = def_.name;
    j["sweep_file"] = {{"path", def_.file.string()}, {"sha256", io::sha256_file(def_.file)}};
    j["base_case"] = def_.base_case.string();
    j["common_sets"] = def_.common_sets;
    j["executor"] = {{"kind", o_.executor_note.empty() ? "local" : o_.executor_note},
                     {"slots", jobs_}};
    j["wall_time_s"] = seconds_since(wall0_);
    json axes = json::array();
    for (const auto& a : def_.axes) {
      json values = json::array();
      for (const auto& v : a.values) {
        json jv = {{"label", v.label}, {"column", v.column}, {"sets", v.sets}};
        if (v.case_file) jv["case"] = v.case_file->string();
        values.push_back(jv);
      }
      axes.push_back({{"name", a.name}, {"key", a.key}, {"values", values}});
    }
    j["axes"] = axes;
    const auto& an = def_.analysis;
    j["analysis"] = {{"channels", an.channels},
                     {"spectrum_channels", an.spectrum_channels},
                     {"transient_s", an.transient ? json(*an.transient) : json()},
                     {"duration_s", an.duration ? json(*an.duration) : json()},
                     {"spectrum",
                      {{"window", an.spectrum.window},
                       {"resolution_hz", grid_.size() > 1 ? json(grid_[1]) : json()},
                       {"fmax_hz", grid_.empty() ? json() : json(grid_.back())},
                       {"frequencies", grid_.size()}}}};
    json points = json::array();
    for (const auto& p : points_) {
      json ax = json::object();
      for (std::size_t k = 0; k < def_.axes.size(); ++k)
        ax[def_.axes[k].name] = def_.axes[k].values[p.point.value_of[k]].column;
      json jp = {{"index", p.point.index},
                 {"dir", (fs::path("points") / p.point.dir_name).string()},
                 {"axes", ax},
                 {"case", p.point.case_file.string()},
                 {"sets", p.point.sets},
                 {"status", p.running ? "running" : status_name(p.status)},
                 {"reused", p.reused},
                 {"exit_code", p.exit_code},
                 {"message", p.message},
                 {"resolved_case_sha256", p.resolved_sha256},
                 {"cost_class", p.cost_class},
                 {"estimated_cost_s", p.estimate_s},
                 {"wall_s", std::isnan(p.wall_s) ? json() : json(p.wall_s)},
                 {"markers", p.markers}};
      if (!p.failure.is_null()) jp["failure"] = p.failure;
      if (p.analysis)
        jp["window_s"] = {p.analysis->window_start - p.analysis->t0,
                          std::isfinite(p.analysis->window_end)
                              ? json(p.analysis->window_end - p.analysis->t0)
                              : json()};
      points.push_back(jp);
    }
    j["points"] = points;
    return j;
  }

  void write_outputs() const {
    io::write_file_atomically(out_ / "sweep.csv", sweep_csv());
    for (const auto& c : channel_union(true))
      io::write_file_atomically(out_ / "spectra" / (file_name(c) + ".csv"), spectrum_csv(c));
    io::write_file_atomically(out_ / "sweep_costs.csv", costs_csv());
    io::write_file_atomically(out_ / "sweep.json", sweep_json().dump(2) + "\n");
  }

  const SweepOptions& o_;
  SweepDefinition def_;
  fs::path out_;
  std::vector<PointState> points_;
  std::vector<double> grid_;
  std::map<std::string, Ratio> measured_;
  std::size_t jobs_ = 1;
  std::size_t given_slots_ = 0;
  int lock_fd_ = -1;  // OUT/sweep.lock, held until the process ends  // slots of an executor given
                      // to run() (MPI), for the listing
  Clock::time_point wall0_ = Clock::now();
};

}  // namespace

std::size_t run_sweep(const SweepOptions& options, Executor* executor) {
  Sweep sweep(options);
  return sweep.run(executor);
}

}  // namespace railflex::study
