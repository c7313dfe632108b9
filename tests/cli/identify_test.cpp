// `railflex identify` end to end: a twin experiment on the rigid-rail example case, where the
// "measurement" is a railflex run at the preset's primary damping, and its bad-input errors.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli_runner.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;
using railflex::testing::read_csv;
using railflex::testing::run_cli;
using railflex::testing::scratch_file;

namespace {
// The example's step cap restored (it runs uncapped for speed at rtol 1e-6): at rtol 1e-8 the
// uncapped steps leave the accelerations' integration error at 5e-4 of the estimate.
const std::string kCase = std::string(RAILFLEX_SOURCE_DIR) +
                          "/cases/examples/rigid-irr1-300-model4.toml --set wheelset.model=1"
                          " --set solver.max_step=1e-4";

// The measured file: 0.06 s of the example case (Model I) at IDA rtol 1e-8, atol 1e-11 (the
// tolerances the fit runs at: identify --rtol 1e-8 scales the case's atol with it).
std::filesystem::path truth(const std::string& name) {
  const auto dir = scratch_file(name);
  const auto r = run_cli("run " + kCase +
                         " --set solver.rtol=1e-8 --set solver.atol=1e-11 --set run.transient=0.01"
                         " --t-end 0.06 --quiet "
                         "--out " +
                         dir.string());
  REQUIRE(r.code == 0);
  return dir / "timeseries.csv";
}
}  // namespace

TEST_CASE("railflex identify recovers the primary damping from bogie accelerations") {
  const auto measured = truth("identify_truth_fit");
  const auto out = scratch_file("identify_fit");
  const auto r = run_cli("identify " + kCase + " --measured " + measured.string() +
                         " --channel bogie1_acc_z --channel bogie2_acc_z"
                         " --param vehicle.primary.cz=9e3:1e3:1e5 --t-begin 0.01 --rtol 1e-8"
                         " --out " +
                         out.string());
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  std::ifstream in(out / "fit.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["converged"].get<bool>());
  const auto& p = j["parameters"][0];
  CHECK(p["name"] == "vehicle.primary.cz");
  // Noise-free data from the same model: the fit lands on the preset's 13.0 kN s/m up to the
  // integration error of the accelerations in both runs (reduced chi-square 2.7e-8 with
  // sigma = channel RMS: an RMS misfit of 1.7e-4), which biases it by 3.6e-5 (measured): 1e-4.
  CHECK_THAT(p["estimate"].get<double>(), WithinRel(13.0e3, 1e-4));
  CHECK(p["std_error"].get<double>() > 0.0);
  // Failed simulations by kind: an object whose counts add up to failed_simulations.
  REQUIRE(j["failures"].is_object());
  long failed = 0;
  for (const auto& f : j["failures"]) failed += f["count"].get<long>();
  CHECK(failed == j["failed_simulations"].get<long>());
  CHECK(j["fitted_simulation_failure"].is_null());
  const auto rows = read_csv(out / "fit_timeseries.csv");
  REQUIRE(rows.size() > 400);
  CHECK(rows[0].size() == 6);  // experiment, t, then measured and fitted per channel
  // The iterations' costs, the identifiability and the solver-error check are reported.
  CHECK(j["cost_history"].size() == j["iterations"].get<std::size_t>() + 1);
  CHECK(j["identifiability"]["singular_values"].size() == 1);
  CHECK(j["solver_check"]["done"].get<bool>());
  CHECK(j["solver_check"]["rtol"].get<double>() == 1e-9);
  std::ifstream rc(out / "case.resolved.toml");
  std::stringstream ss;
  ss << rc.rdbuf();
  // The estimate (13.0e3 within 1e-4, above), written into the case.
  CHECK_THAT(ss.str(), Contains("cz = 1300") || Contains("cz = 12999"));
  // The tolerances the simulations used, exactly (--rtol 1e-8, --atol default 1e-10).
  CHECK_THAT(ss.str(), Contains("rtol = 1e-08") && Contains("atol = 1e-10"));
  CHECK(j["rtol"].get<double>() == 1e-8);
  CHECK(j["atol"].get<double>() == 1e-10);
}

TEST_CASE("railflex identify rejects bad input before fitting") {
  const auto measured = truth("identify_truth_bad");
  const std::string base = "identify " + kCase + " --measured " + measured.string() + " ";
  auto r = run_cli(base + "--channel bogie1_acc_z --param vehicle.primary.cz");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("NAME=INITIAL"));
  r = run_cli(base + "--channel bogie1_acc_z --param vehicle.primary.czz=9e3");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("czz"));
  r = run_cli(base + "--channel bogie9_acc_z --param vehicle.primary.cz=9e3");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("bogie9_acc_z"));
  r = run_cli(base + "--channel bogie1_acc_z --param vehicle.primary.cz=9e3:1e4:2e4");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("outside"));
  // Each of the following fails in well under a second: before any simulation.
  const std::string cz = "--channel bogie1_acc_z --param vehicle.primary.cz=9e3 ";
  r = run_cli(base + "--channel bogie1_acc_z --param contact.creep=1");  // a choice key
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("contact.creep") && Contains("not a real number"));
  r = run_cli(base + "--channel bogie1_acc_z --param solver.max_order=3");  // an integer key
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("not a real number"));
  r = run_cli(base + cz + "--param vehicle.primary.cz=1e4");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("twice"));
  r = run_cli(base + cz + "--sigma 0");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--sigma"));
  r = run_cli(base + cz + "--sigma -1");
  CHECK(r.code == 2);
  r = run_cli(base + cz + "--residual psd --noise-floor 3x");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--noise-floor 3x") && Contains("percentage"));
  r = run_cli(base + cz + "--noise-floor 3%");  // time residuals carry their noise in --sigma
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--noise-floor") && Contains("spectral"));
  r = run_cli(base + cz + "--max-iterations 0");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--max-iterations"));
  r = run_cli(base + cz + "--jobs 0");
  CHECK(r.code == 2);
  r = run_cli(base + cz + "--prior vehicle.primary.kz=1e6:0.3");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("not a fitted parameter"));
  // A NaN in the record.
  const auto nan_file = scratch_file("identify_nan.csv");
  {
    std::ofstream f(nan_file);
    f << "t,bogie1_acc_z\n0.01,0.1\n0.02,nan\n0.03,0.2\n";
  }
  r = run_cli("identify " + kCase + " --measured " + nan_file.string() + " " + cz);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("identify_nan.csv") && Contains("not a finite number"));
}

namespace {
// A synthetic record of the example case (railflex synth: rtol 1e-9, atol 1e-12).
std::filesystem::path synth(const std::string& name, const std::string& args) {
  const auto file = scratch_file(name);
  const auto r = run_cli("synth " + kCase + " " + args + " --out " + file.string());
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  return file;
}

nlohmann::json fit_json(const std::filesystem::path& out) {
  std::ifstream in(out / "fit.json");
  return nlohmann::json::parse(in);
}
}  // namespace

TEST_CASE("identify twins: noise-free within the solver-error check, 3 % noise within 3 sigma") {
  const std::string cz = " --channel bogie1_acc_z --param vehicle.primary.cz=9e3:1e3:1e5 ";
  const double truth = 13.0e3;  // the preset's primary damping (cases/vehicles/crh380a.toml)
  // Noise-free: the estimate's error is the integration error's (of the record at rtol 1e-9 and
  // of the fit at 1e-7), which the check measures by rerunning at 1e-8.
  const auto clean = synth("twin_clean.csv", "--channel bogie1_acc_z --t-begin 0.01 --t-end 0.06");
  const auto out_clean = scratch_file("twin_clean");
  auto r = run_cli("identify " + kCase + " --measured " + clean.string() + cz + "--out " +
                   out_clean.string());
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  const auto jc = fit_json(out_clean);
  const double est = jc["parameters"][0]["estimate"].get<double>();
  const double shift = jc["solver_check"]["shift"][0].get<double>();
  INFO("noise-free: estimate " << est << ", check's shift " << shift);
  // The check sees the fit's share of the error only (measured: error 1.3 N s/m, shift 0.40; the
  // step-limited BDF error (max_step 1e-4) does not shrink tenfold with rtol): 5 shifts.
  CHECK(std::abs(est - truth) <= 5.0 * std::abs(shift));
  // 3 % white noise (seeded), fitted on 1 and 2 threads.
  const auto noisy = synth(
      "twin_noisy.csv", "--channel bogie1_acc_z --t-begin 0.01 --t-end 0.06 --noise 3% --seed 5");
  const auto out1 = scratch_file("twin_noisy_1"), out2 = scratch_file("twin_noisy_2");
  r = run_cli("identify " + kCase + " --measured " + noisy.string() + cz + "--jobs 1 --out " +
              out1.string());
  REQUIRE(r.code == 0);
  r = run_cli("identify " + kCase + " --measured " + noisy.string() + cz + "--jobs 2 --out " +
              out2.string());
  REQUIRE(r.code == 0);
  const auto j1 = fit_json(out1), j2 = fit_json(out2);
  const auto& p1 = j1["parameters"][0];
  INFO("3 % noise: " << p1["estimate"] << " +- " << p1["std_error"]);
  // Gaussian noise, a locally linear model: within 3 standard errors with 99.7 % probability
  // (measured 0.5 of them).
  CHECK(std::abs(p1["estimate"].get<double>() - truth) < 3.0 * p1["std_error"].get<double>());
  // The central differences run in parallel, each into its own buffer: the same bits.
  CHECK(p1["estimate"].get<double>() == j2["parameters"][0]["estimate"].get<double>());
  CHECK(p1["std_error"].get<double>() == j2["parameters"][0]["std_error"].get<double>());
  CHECK(j1["simulations"] == j2["simulations"]);
}

TEST_CASE("the solver-error check fires when the fit's tolerance is the case's loose one") {
  // The primary stiffness from the normal force, noise-free (weights: the channel's RMS), fitted
  // at the case's rtol 1e-5 / atol 1e-8: the integration error moves the estimate by many of its
  // (chi-square-scaled) standard errors (measured 12), and identify says so.
  const auto rec =
      synth("check_fires.csv", "--channel w1l_normal_force --t-begin 0.01 --t-end 0.1");
  const auto out = scratch_file("check_fires");
  const auto r = run_cli("identify " + kCase + " --measured " + rec.string() +
                         " --channel w1l_normal_force --param vehicle.primary.kz=1e6 --rtol 1e-5 "
                         "--atol 1e-8 --out " +
                         out.string());
  INFO(r.out << r.err);
  const auto j = fit_json(out);
  CHECK(j["solver_check"]["done"].get<bool>());
  CHECK(j["solver_check"]["warning"].get<bool>());
  CHECK(j["solver_check"]["max_shift_sigma"].get<double>() > 0.1);
  CHECK_THAT(r.err, Contains("WARNING") && Contains("tighten"));
}

TEST_CASE("identify fits band levels jointly over two measured runs and writes their spectra") {
  // Two speeds of the example case under a random vertical irregularity (synth's own, seed 11);
  // the fit knows its spectrum but not its phases (--random-irregularity with seed 12). Checked:
  // the pipeline (joint residuals, 1/3-octave bands, fit_spectra.csv), not the estimate.
  const std::string rigid = std::string(RAILFLEX_SOURCE_DIR) +
                            "/cases/examples/rigid-irr1-300-model4.toml --set wheelset.model=1 "
                            "--set run.sample_rate=2000";
  std::vector<std::filesystem::path> recs;
  for (const char* v : {"83.333", "69.444"}) {
    recs.push_back(scratch_file(std::string("joint_") + v + ".csv"));
    const auto r = run_cli("synth " + rigid + " --set run.speed=" + v +
                           " --random-irregularity german_low --irregularity-seed 11"
                           " --set irregularity.synth.components=vertical --channel "
                           "ab1l_acc_z --t-begin 0.05 --t-end 0.35 --noise 3% --out " +
                           recs.back().string());
    INFO(r.out << r.err);
    REQUIRE(r.code == 0);
    CHECK_THAT(r.out, Contains("random irregularity german_low (seed 11)"));
  }
  const auto out = scratch_file("joint_fit");
  const auto r =
      run_cli("identify " + rigid +
              " --set irregularity.synth.type=psd --set irregularity.synth.spectrum=german_low"
              " --set irregularity.synth.components=vertical --set irregularity.synth.seed=12"
              " --set irregularity.synth.tabulate_step=0.0125 --set irregularity.synth.x_begin=0"
              " --set irregularity.synth.x_end=200 --measured " +
              recs[0].string() + " --measured \"" + recs[1].string() +
              ";run.speed=69.444\" --channel ab1l_acc_z --residual third-octave"
              " --f-min 20 --f-max 800 --param vehicle.primary.kz=1.5e6 --max-iterations 1"
              " --solver-check false --jobs 2 --out " +
              out.string());
  INFO(r.out << r.err);
  REQUIRE((r.code == 0 || r.code == 4));
  std::ifstream in(out / "fit.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["residual"] == "third-octave");
  CHECK(j["measured"].size() == 2);
  // 1/3-octave bands 25 ... 630 Hz inside [20, 800] Hz: 15 per run.
  CHECK(j["num_residuals"].get<long>() == 2 * j["spectral"]["bands"].get<long>());
  const auto rows = read_csv(out / "fit_spectra.csv");
  REQUIRE(rows.size() == 1 + static_cast<std::size_t>(j["num_residuals"].get<long>()));
  CHECK(rows[0][0] == "experiment");
  CHECK(rows.back()[0] == "2");
  CHECK(std::filesystem::exists(out / "case.resolved.2.toml"));
}
