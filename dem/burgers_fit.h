// Burgers constants of a mortar from DSR measurements (PHYSICS.md §6).
//
// Input: |G*| and phase angle over frequency at several temperatures (a CSV: temperature [C],
// frequency [Hz], G_star [Pa], phase_angle [deg]). For each temperature the four constants are
// fitted to its own curve by Levenberg-Marquardt (Eigen) on log|G*| and the phase, with the shear
// Burgers compliance J*(w) = 1/G1 + 1/(i w eta1) + 1/(G2 + i w eta2); the results are converted to
// the tensile constants of Table 2 with E = 2 (1 + nu) G (nu of the mortar, 0.35 by default), with a
// standard error from the fit's covariance. A master curve at a reference temperature with shift
// factors (free per temperature, WLF or Arrhenius) is built as well, for reporting and for
// checking thermorheological simplicity. Too few points, non-positive moduli or phases outside
// (0, 90) deg are refused with the row.
#pragma once

#include <complex>
#include <filesystem>
#include <string>
#include <vector>

#include "common/paper_tables.h"

namespace pavetwin::dem {

struct DsrPoint {
  double temperature_K;
  double omega_rad_s;   // angular frequency
  double G_star_Pa;     // |G*|
  double phase_rad;     // delta
};

// Reads the CSV; errors name the file and the row.
std::vector<DsrPoint> read_dsr(const std::filesystem::path& file);

// Shear Burgers constants [Pa, Pa s].
struct ShearBurgers {
  double G1, eta1, G2, eta2;
};
std::complex<double> burgers_complex_modulus(const ShearBurgers& b, double omega_rad_s);

enum class ShiftModel { free, wlf, arrhenius };

struct BurgersFit {
  double temperature_K;
  paper::BurgersRow tensile;          // E = 2 (1 + nu) G
  std::array<double, 4> relative_std; // of E1, eta1, E2, eta2 (from the covariance of the log fit)
  double rms_log_modulus;             // residual RMS of log10 |G*|
  double rms_phase_rad;
  std::size_t points;
};

struct ShiftFactor {
  double temperature_K;
  double log10_aT;
  bool at_search_bound = false;       // the free shift's search ended at +-8 decades: not found
};

struct DsrFitResult {
  std::vector<BurgersFit> fits;       // hottest first, like Table 2
  std::vector<ShiftFactor> shifts;    // of the master curve at the reference temperature
  double reference_K;
  ShiftModel model;
  std::vector<double> model_params;   // WLF: C1, C2 [K]; Arrhenius: Ea [J/mol]; free: none
  std::vector<std::string> warnings;  // said to the user (a shift at its search bound, ...)
};

// Fits every temperature of `points` (at least 5 points each). `reference_K` <= 0 picks the
// hottest temperature.
DsrFitResult fit_dsr(const std::vector<DsrPoint>& points, double poisson, ShiftModel model, double reference_K);

// Synthetic DSR data of a Burgers mortar (tensile constants, converted to shear), for tests and
// for checking the fit: `per_decade` frequencies per decade from f_lo to f_hi [Hz].
std::vector<DsrPoint> synthetic_dsr(const std::vector<paper::BurgersRow>& rows, double poisson, double f_lo_Hz,
                                    double f_hi_Hz, int per_decade);

}  // namespace pavetwin::dem
