#include "study/reference.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ctime>

#include "model/common/errors.hpp"
#include "run/run_driver.hpp"
#include "solvers/integrator_factory.hpp"
#include "study/work_precision.hpp"

namespace railflex::study {

namespace {
double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }
}  // namespace

LevelRun run_level(const LadderLevel& level, const std::vector<std::string>& channels,
                   const std::vector<double>& output_times, double t_end) {
  LevelRun r;
  r.label = level.label;
  r.h = level.h;
  const double c0 = cpu_seconds();
  try {
    auto system = level.make_system();
    std::vector<std::size_t> idx;
    const auto units = system->output_units();
    for (const auto& c : channels) {
      idx.push_back(find_channel(*system, c));
      r.samples.channels.push_back(run::split_channel_name(c).first);
      r.samples.units.push_back(units[idx.back()]);
    }
    r.samples.values.assign(channels.size(), {});
    std::vector<double> out(system->output_names().size());
    solvers::SolveRequest req;
    req.t_end = t_end;
    req.output_times = output_times;
    req.observer = [&](double t, std::span<const double> y, std::span<const double> yp) {
      system->outputs(t, y, yp, out);
      r.samples.t.push_back(t);
      for (std::size_t j = 0; j < idx.size(); ++j) r.samples.values[j].push_back(out[idx[j]]);
      return true;
    };
    auto integrator = solvers::make_integrator(level.integrator, level.options);
    const auto result = integrator->solve(*system, req);
    r.steps = result.stats.steps;
    r.ok = r.samples.t.size() == output_times.size();
    if (!r.ok) r.message = "stopped before the last output time";
  } catch (const InputError&) {
    throw;  // a bad case or option is not a failed level
  } catch (const std::exception& e) {
    r.ok = false;
    r.message = e.what();
  }
  r.cpu_s = cpu_seconds() - c0;
  return r;
}

std::vector<ChannelEstimate> estimate_errors(const std::vector<LevelRun>& runs,
                                             const LadderOptions& o) {
  std::vector<const LevelRun*> ok;
  for (const auto& r : runs)
    if (r.ok) ok.push_back(&r);
  std::vector<ChannelEstimate> out;
  if (ok.empty()) return out;
  const Samples& finest = ok.back()->samples;
  for (std::size_t c = 0; c < finest.channels.size(); ++c) {
    ChannelEstimate e;
    e.channel = finest.channels[c];
    e.unit = finest.units[c];
    // Scale: the finest channel's standard deviation over the window.
    double mean = 0.0, n = 0.0;
    for (std::size_t k = 0; k < finest.t.size(); ++k)
      if (finest.t[k] >= o.window_begin) mean += finest.values[c][k], n += 1.0;
    mean /= std::max(n, 1.0);
    double var = 0.0;
    for (std::size_t k = 0; k < finest.t.size(); ++k)
      if (finest.t[k] >= o.window_begin) var += std::pow(finest.values[c][k] - mean, 2);
    e.scale = std::sqrt(var / std::max(n, 1.0));
    for (std::size_t l = 0; l + 1 < ok.size(); ++l) {
      const auto& a = ok[l]->samples.values[c];
      const auto& b = ok[l + 1]->samples.values[c];
      double s2 = 0.0, mx = 0.0, m = 0.0;
      for (std::size_t k = 0; k < finest.t.size(); ++k) {
        if (finest.t[k] < o.window_begin) continue;
        const double d = a[k] - b[k];
        s2 += d * d, mx = std::max(mx, std::abs(d)), m += 1.0;
      }
      e.change_rms.push_back(std::sqrt(s2 / std::max(m, 1.0)));
      e.change_max.push_back(mx);
    }
    // Observed orders from consecutive changes: d_{k+1} / d_k = rho^q.
    for (std::size_t l = 0; l + 1 < e.change_rms.size(); ++l) {
      const double rho = ok[l + 2]->h / ok[l + 1]->h;
      const double d0 = e.change_rms[l], d1 = e.change_rms[l + 1];
      e.orders.push_back(d0 > 0.0 && d1 > 0.0 && rho > 0.0 && rho < 1.0
                             ? std::log(d1 / d0) / std::log(rho)
                             : kNoEstimate);
    }
    if (e.change_rms.empty()) {
      out.push_back(e);
      continue;
    }
    const double d_rms = e.change_rms.back(), d_max = e.change_max.back();
    // The observed order: the least-squares slope of log d_k against log h_k over the ladder
    // (one change per level pair; with three levels, the single observed order). Confirmed when
    // it exceeds kMinOrder and the last change is the smallest.
    if (!e.orders.empty()) {
      double sx = 0, sy = 0, sxx = 0, sxy = 0, m = 0;
      bool positive = true;
      for (std::size_t l = 0; l < e.change_rms.size(); ++l) {
        positive = positive && e.change_rms[l] > 0.0;
        if (!positive) break;
        const double x = std::log(ok[l + 1]->h), y = std::log(e.change_rms[l]);
        sx += x, sy += y, sxx += x * x, sxy += x * y, m += 1.0;
      }
      if (positive && m >= 2.0) e.order = (m * sxy - sx * sy) / (m * sxx - sx * sx);
      const double smallest = *std::min_element(e.change_rms.begin(), e.change_rms.end());
      e.order_confirmed = std::isfinite(e.order) && e.order > kMinOrder && d_rms == smallest;
    }
    if (e.order_confirmed) {
      const double rho = ok.back()->h / ok[ok.size() - 2]->h;
      const double q = std::min(e.order, o.max_order_used);
      const double tail = std::pow(rho, q) / (1.0 - std::pow(rho, q));
      e.error_rms = o.safety * d_rms * tail;
      e.error_max = o.safety * d_max * tail;
    } else {
      e.error_rms = o.safety * d_rms;
      e.error_max = o.safety * d_max;
    }
    // A channel identically constant over the window (scale 0) converges when it no longer
    // changes at all.
    e.converged = e.order_confirmed && e.error_rms <= o.target * e.scale;
    if (e.scale == 0.0 && d_rms == 0.0) e.converged = true;
    out.push_back(e);
  }
  return out;
}

LadderResult run_ladder(const std::vector<LadderLevel>& levels,
                        const std::vector<std::string>& channels,
                        const std::vector<double>& output_times, double t_end,
                        const LadderOptions& o,
                        const std::function<void(const LevelRun&)>& progress) {
  LadderResult res;
  double spent = 0.0;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    if (l > 0 && !(levels[l].h < levels[l - 1].h))
      throw std::invalid_argument("run_ladder: the levels must refine (h decreasing)");
    const LadderLevel& lv = levels[l];
    auto* cache = lv.reuse_key.empty() ? nullptr : o.runs_by_key;
    const auto hit = cache ? cache->find(lv.reuse_key) : decltype(cache->end()){};
    if (cache && hit != cache->end()) {
      LevelRun again = hit->second;
      again.label = lv.label, again.h = lv.h, again.cpu_s = 0.0, again.reused = true;
      res.runs.push_back(std::move(again));
    } else {
      res.runs.push_back(run_level(lv, channels, output_times, t_end));
      if (cache && res.runs.back().ok) cache->emplace(lv.reuse_key, res.runs.back());
    }
    const LevelRun& r = res.runs.back();
    spent += r.cpu_s;
    if (progress) progress(r);
    if (!r.ok) {
      res.message = fmt::format("level '{}' failed: {}", r.label, r.message);
      break;
    }
    res.channels = estimate_errors(res.runs, o);
    res.converged =
        res.runs.size() >= 3 && std::all_of(res.channels.begin(), res.channels.end(),
                                            [](const ChannelEstimate& e) { return e.converged; });
    if (res.converged && o.stop_when_converged) break;
    if (o.max_cpu_s > 0.0 && spent > o.max_cpu_s && l + 1 < levels.size()) {
      res.message =
          fmt::format("CPU budget of {:g} s spent after level '{}'", o.max_cpu_s, r.label);
      break;
    }
  }
  res.channels = estimate_errors(res.runs, o);
  res.converged = std::count_if(res.runs.begin(), res.runs.end(),
                                [](const LevelRun& r) { return r.ok; }) >= 3 &&
                  std::all_of(res.channels.begin(), res.channels.end(),
                              [](const ChannelEstimate& e) { return e.converged; });
  if (!res.converged && res.message.empty()) {
    for (const auto& e : res.channels)
      if (!e.converged) {
        res.message = fmt::format(
            "not converged: {} {} (estimated error {:.3g} {} = {:.3g} of its dynamic scale, "
            "target {:.3g}; observed order {:.3g}{})",
            e.channel, res.runs.empty() ? "" : "after '" + res.runs.back().label + "'", e.error_rms,
            e.unit, e.scale > 0 ? e.error_rms / e.scale : kNoEstimate, o.target, e.order,
            e.order_confirmed ? "" : ", not confirmed");
        break;
      }
    if (res.message.empty()) res.message = "not converged: fewer than three levels";
  }
  return res;
}

}  // namespace railflex::study
