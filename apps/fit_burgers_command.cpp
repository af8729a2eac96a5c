// `pavetwin fit-burgers DSR.csv`: Burgers constants of a mortar from DSR curves (dem/burgers_fit.h),
// printed with their uncertainty and written as CSV (constants, fitted curves, shift factors) and JSON.
#include <array>
#include <cmath>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "apps/commands.h"
#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/units.h"
#include "dem/burgers_fit.h"

namespace pavetwin::app {
namespace {

struct FitOptions {
  std::string file;
  std::string out = "out/fit_burgers";
  std::string shift = "free";
  std::string reference;
  double poisson = 0.35;
};

int run_fit(const FitOptions& opt) {
  const auto points = dem::read_dsr(opt.file);
  const dem::ShiftModel model = opt.shift == "wlf" ? dem::ShiftModel::wlf
                                : opt.shift == "arrhenius" ? dem::ShiftModel::arrhenius
                                                           : dem::ShiftModel::free;
  double reference = 0.0;
  if (!opt.reference.empty()) {
    try {
      reference = units::parse_quantity(opt.reference, units::dims::temperature);
    } catch (const InputError& e) {
      throw InputError(fmt::format("--reference: {}", e.what()));
    }
  }
  const dem::DsrFitResult r = dem::fit_dsr(points, opt.poisson, model, reference);
  fmt::print("Burgers constants (tensile, E = 2 (1 + {}) G) with one standard error:\n", opt.poisson);
  fmt::print("  T [C]   E1 [MPa]          eta1 [MPa.s]       E2 [MPa]          eta2 [MPa.s]      points\n");
  std::string csv =
      "temperature [C],E1 [MPa],E1_rel_std,eta1 [MPa.s],eta1_rel_std,E2 [MPa],E2_rel_std,eta2 [MPa.s],eta2_rel_std,"
      "rms_log10_G,rms_phase [deg],points\n";
  std::string curves = "temperature [C],frequency [Hz],G_star_measured [Pa],G_star_fitted [Pa],phase_measured [deg],phase_fitted [deg]\n";
  nlohmann::json j;
  for (const auto& f : r.fits) {
    const auto& t = f.tensile;
    const auto& s = f.relative_std;
    fmt::print("  {:6.1f}  {:8.4g} +- {:5.2g}%  {:8.4g} +- {:5.2g}%  {:8.4g} +- {:5.2g}%  {:8.4g} +- {:5.2g}%  {}\n",
               t.temperature_K - 273.15, t.E1_Pa / 1e6, 100 * s[0], t.eta1_Pa_s / 1e6, 100 * s[1], t.E2_Pa / 1e6, 100 * s[2],
               t.eta2_Pa_s / 1e6, 100 * s[3], f.points);
    csv += fmt::format("{:.6g},{:.8g},{:.4g},{:.8g},{:.4g},{:.8g},{:.4g},{:.8g},{:.4g},{:.4g},{:.4g},{}\n", t.temperature_K - 273.15,
                       t.E1_Pa / 1e6, s[0], t.eta1_Pa_s / 1e6, s[1], t.E2_Pa / 1e6, s[2], t.eta2_Pa_s / 1e6, s[3],
                       f.rms_log_modulus, f.rms_phase_rad * 180 / M_PI, f.points);
    const double to_shear = 1.0 / (2.0 * (1.0 + opt.poisson));
    const dem::ShearBurgers b{t.E1_Pa * to_shear, t.eta1_Pa_s * to_shear, t.E2_Pa * to_shear, t.eta2_Pa_s * to_shear};
    for (const auto& p : points) {
      if (p.temperature_K != t.temperature_K) continue;
      const auto G = dem::burgers_complex_modulus(b, p.omega_rad_s);
      curves += fmt::format("{:.6g},{:.8g},{:.8g},{:.8g},{:.6g},{:.6g}\n", p.temperature_K - 273.15, p.omega_rad_s / (2 * M_PI),
                            p.G_star_Pa, std::abs(G), p.phase_rad * 180 / M_PI, std::arg(G) * 180 / M_PI);
    }
    j["fits"].push_back({{"temperature_C", t.temperature_K - 273.15},
                         {"E1_Pa", t.E1_Pa},
                         {"eta1_Pa_s", t.eta1_Pa_s},
                         {"E2_Pa", t.E2_Pa},
                         {"eta2_Pa_s", t.eta2_Pa_s},
                         {"relative_std", {s[0], s[1], s[2], s[3]}},
                         {"rms_log10_G", f.rms_log_modulus},
                         {"points", f.points}});
  }
  std::string shifts = "temperature [C],log10_aT,at_search_bound\n";
  for (const auto& s : r.shifts) shifts += fmt::format("{:.6g},{:.6g},{}\n", s.temperature_K - 273.15, s.log10_aT, s.at_search_bound ? 1 : 0);
  fmt::print("master curve at {:.1f} C, shift model {}: ", r.reference_K - 273.15, opt.shift);
  for (const auto& s : r.shifts) fmt::print("log aT({:.0f} C) = {:.3f}  ", s.temperature_K - 273.15, s.log10_aT);
  fmt::print("\n");
  j["poisson_ratio"] = opt.poisson;
  j["reference_temperature_C"] = r.reference_K - 273.15;
  j["shift_model"] = opt.shift;
  j["warnings"] = r.warnings;
  for (const auto& w : r.warnings) spdlog::warn("{}", w);
  j["shift_model_parameters"] = r.model_params;
  const std::filesystem::path out = opt.out;
  write_file_atomically(out / "burgers_constants.csv", csv);
  write_file_atomically(out / "fitted_curves.csv", curves);
  write_file_atomically(out / "shift_factors.csv", shifts);
  write_file_atomically(out / "fit.json", j.dump(2) + "\n");
  spdlog::info("wrote {}", out.string());
  return 0;
}

}  // namespace

void add_fit_burgers_command(CLI::App& app, Outcome& outcome) {
  auto opt = std::make_shared<FitOptions>();
  CLI::App* sub = app.add_subcommand("fit-burgers", "Burgers constants of a mortar from DSR curves (|G*|, phase over frequency)");
  sub->add_option("dsr", opt->file, "CSV: temperature [C], frequency [Hz], G_star [Pa], phase_angle [deg]")->required();
  sub->add_option("--out", opt->out, "output folder")->capture_default_str();
  sub->add_option("--shift", opt->shift, "shift factors of the master curve")->check(CLI::IsMember({"free", "wlf", "arrhenius"}))->capture_default_str();
  sub->add_option("--reference", opt->reference, "reference temperature of the master curve, e.g. \"150 C\" (default: the hottest)");
  sub->add_option("--nu", opt->poisson, "Poisson ratio of the mortar for E = 2 (1 + nu) G")->check(CLI::Range(0.0, 0.5))->capture_default_str();
  sub->callback([opt, &outcome] { outcome.exit_code = run_fit(*opt); });
}

}  // namespace pavetwin::app
