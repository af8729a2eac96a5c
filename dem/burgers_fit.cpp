// Levenberg-Marquardt fits of Burgers constants to DSR curves, and master-curve shift factors.
#include "dem/burgers_fit.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include "common/csv_table.h"
#include "common/errors.h"

namespace pavetwin::dem {
namespace dims = units::dims;

std::vector<DsrPoint> read_dsr(const std::filesystem::path& file) {
  const CsvTable t = CsvTable::load(file);
  std::vector<DsrPoint> out;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    DsrPoint p;
    p.temperature_K = t.number(i, "temperature", dims::temperature);
    p.omega_rad_s = 2.0 * std::numbers::pi * t.number(i, "frequency", dims::frequency);
    p.G_star_Pa = t.number(i, "G_star", dims::pressure);
    p.phase_rad = t.number(i, "phase_angle", dims::angle);
    if (!(p.omega_rad_s > 0.0)) throw InputError(fmt::format("{}: frequency must be positive", t.where(i)));
    if (!(p.G_star_Pa > 0.0)) throw InputError(fmt::format("{}: G_star must be positive", t.where(i)));
    if (!(p.phase_rad > 0.0 && p.phase_rad < 0.5 * std::numbers::pi)) {
      throw InputError(fmt::format("{}: phase_angle must lie in (0, 90) deg for a viscoelastic solid", t.where(i)));
    }
    out.push_back(p);
  }
  return out;
}

std::complex<double> burgers_complex_modulus(const ShearBurgers& b, double w) {
  const std::complex<double> i(0.0, 1.0);
  const std::complex<double> J = 1.0 / b.G1 + 1.0 / (i * w * b.eta1) + 1.0 / (b.G2 + i * w * b.eta2);
  return 1.0 / J;
}

namespace {

ShearBurgers from_log(const Eigen::VectorXd& p) { return {std::exp(p[0]), std::exp(p[1]), std::exp(p[2]), std::exp(p[3])}; }

// Residuals of one temperature's curve: log10 |G*| and the phase [rad], per point.
struct CurveResiduals {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  const std::vector<DsrPoint>* points;
  int inputs() const { return 4; }
  int values() const { return static_cast<int>(2 * points->size()); }
  int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& r) const {
    const ShearBurgers b = from_log(p);
    for (std::size_t j = 0; j < points->size(); ++j) {
      const auto& d = (*points)[j];
      const std::complex<double> G = burgers_complex_modulus(b, d.omega_rad_s);
      r[static_cast<Eigen::Index>(2 * j)] = std::log10(std::abs(G)) - std::log10(d.G_star_Pa);
      r[static_cast<Eigen::Index>(2 * j + 1)] = std::arg(G) - d.phase_rad;
    }
    return 0;
  }
};

struct CurveFit {
  Eigen::VectorXd p;
  double ssr;
  Eigen::MatrixXd jacobian;
};

CurveFit fit_curve(const std::vector<DsrPoint>& pts) {
  CurveResiduals f{&pts};
  Eigen::NumericalDiff<CurveResiduals> nd(f);
  // Starting point: the low-frequency viscosity |G*|/omega and a stiff spring; several starts.
  double eta_lo = 0.0, g_max = 0.0;
  for (const auto& d : pts) {
    eta_lo = std::max(eta_lo, d.G_star_Pa / d.omega_rad_s);
    g_max = std::max(g_max, d.G_star_Pa);
  }
  CurveFit best{Eigen::VectorXd(), std::numeric_limits<double>::infinity(), Eigen::MatrixXd()};
  for (const double sg : {1.0, 10.0, 100.0}) {
    for (const double sk : {0.1, 1.0, 10.0}) {
      for (const double se : {1e-3, 1e-2, 1e-1}) {
        Eigen::VectorXd p(4);
        p << std::log(sg * g_max), std::log(eta_lo), std::log(sk * sg * g_max), std::log(se * eta_lo);
        Eigen::LevenbergMarquardt<Eigen::NumericalDiff<CurveResiduals>> lm(nd);
        lm.parameters.maxfev = 4000;
        lm.parameters.xtol = 1e-14;
        lm.parameters.ftol = 1e-14;
        lm.minimize(p);
        Eigen::VectorXd r(f.values());
        f(p, r);
        const double ssr = r.squaredNorm();
        if (std::isfinite(ssr) && ssr < best.ssr) best = {p, ssr, Eigen::MatrixXd()};
      }
    }
  }
  best.jacobian.resize(f.values(), 4);
  nd.df(best.p, best.jacobian);
  return best;
}

constexpr double kShiftBound = 8.0;  // decades

// Shift log10(a_T) that lays a curve onto the reference model: golden-section search on [-8, 8].
double best_shift(const std::vector<DsrPoint>& pts, const ShearBurgers& ref) {
  auto cost = [&](double s) {
    double c = 0.0;
    for (const auto& d : pts) {
      const double m = std::log10(std::abs(burgers_complex_modulus(ref, d.omega_rad_s * std::pow(10.0, s))));
      c += (m - std::log10(d.G_star_Pa)) * (m - std::log10(d.G_star_Pa));
    }
    return c;
  };
  double lo = -kShiftBound, hi = kShiftBound;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < 200; ++i) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (cost(a) < cost(b)) {
      hi = b;
    } else {
      lo = a;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

DsrFitResult fit_dsr(const std::vector<DsrPoint>& points, double poisson, ShiftModel model, double reference_K) {
  std::map<double, std::vector<DsrPoint>, std::greater<>> by_t;
  for (const auto& p : points) by_t[p.temperature_K].push_back(p);
  if (by_t.empty()) throw InputError("fit-burgers: no DSR points");
  DsrFitResult out;
  out.model = model;
  out.reference_K = reference_K > 0.0 ? reference_K : by_t.begin()->first;
  if (!by_t.contains(out.reference_K)) {
    throw InputError(fmt::format("fit-burgers: the reference temperature {:.2f} C is not one of the measured ones",
                                 out.reference_K - 273.15));
  }
  const double to_tensile = 2.0 * (1.0 + poisson);
  std::map<double, ShearBurgers> shear;
  for (const auto& [T, pts] : by_t) {
    if (pts.size() < 5) {
      throw InputError(fmt::format("fit-burgers: {} points at {:.2f} C; the four constants need at least 5 (better 10 "
                                   "or more over 2 decades of frequency)",
                                   pts.size(), T - 273.15));
    }
    // Repeated frequencies add no information on the curve's shape: count distinct ones.
    std::vector<double> omegas;
    for (const auto& q : pts) omegas.push_back(q.omega_rad_s);
    std::sort(omegas.begin(), omegas.end());
    std::size_t distinct = omegas.empty() ? 0 : 1;
    for (std::size_t i = 1; i < omegas.size(); ++i) distinct += omegas[i] > omegas[i - 1] * (1.0 + 1e-9);
    if (distinct < 5) {
      throw InputError(fmt::format("fit-burgers: {} points at {:.2f} C but {} distinct frequenc{}; the four constants need at least 5 "
                                   "distinct frequencies (better 10 or more over 2 decades): a frequency sweep, not repeats",
                                   pts.size(), T - 273.15, distinct, distinct == 1 ? "y" : "ies"));
    }
    const CurveFit cf = fit_curve(pts);
    const ShearBurgers b = from_log(cf.p);
    shear[T] = b;
    BurgersFit fit;
    fit.temperature_K = T;
    fit.points = pts.size();
    fit.tensile = {T, to_tensile * b.G1, to_tensile * b.eta1, to_tensile * b.G2, to_tensile * b.eta2};
    const double dof = std::max<double>(1.0, 2.0 * static_cast<double>(pts.size()) - 4.0);
    const Eigen::MatrixXd jtj = cf.jacobian.transpose() * cf.jacobian;
    const Eigen::MatrixXd cov = (cf.ssr / dof) * jtj.completeOrthogonalDecomposition().pseudoInverse();
    for (int k = 0; k < 4; ++k) fit.relative_std[static_cast<std::size_t>(k)] = std::sqrt(std::max(0.0, cov(k, k)));
    double sm = 0.0, sp = 0.0;
    CurveResiduals f{&pts};
    Eigen::VectorXd r(f.values());
    f(cf.p, r);
    for (std::size_t j = 0; j < pts.size(); ++j) {
      sm += r[static_cast<Eigen::Index>(2 * j)] * r[static_cast<Eigen::Index>(2 * j)];
      sp += r[static_cast<Eigen::Index>(2 * j + 1)] * r[static_cast<Eigen::Index>(2 * j + 1)];
    }
    fit.rms_log_modulus = std::sqrt(sm / static_cast<double>(pts.size()));
    fit.rms_phase_rad = std::sqrt(sp / static_cast<double>(pts.size()));
    out.fits.push_back(fit);
  }
  // Master curve: each temperature's curve laid onto the reference temperature's model.
  const ShearBurgers& ref = shear.at(out.reference_K);
  for (const auto& [T, pts] : by_t) {
    const double shift = T == out.reference_K ? 0.0 : best_shift(pts, ref);
    const bool bound = std::abs(shift) > kShiftBound - 1e-3;
    out.shifts.push_back({T, shift, bound});
    if (bound) {
      out.warnings.push_back(fmt::format("fit-burgers: the master-curve shift at {:.2f} C ends at the search bound (log10 aT = {:+.3f}): "
                                         "the curve does not overlap the reference's; measure overlapping frequency ranges or give "
                                         "--shift wlf|arrhenius",
                                         T - 273.15, shift));
    }
  }
  if (model == ShiftModel::arrhenius) {
    // log10 aT = Ea / (R ln 10) (1/T - 1/T_ref): least squares through the origin.
    double sxy = 0.0, sxx = 0.0;
    for (const auto& s : out.shifts) {
      const double x = (1.0 / s.temperature_K - 1.0 / out.reference_K) / (8.314462618 * std::log(10.0));
      sxy += x * s.log10_aT;
      sxx += x * x;
    }
    const double Ea = sxx > 0.0 ? sxy / sxx : 0.0;
    out.model_params = {Ea};
    for (auto& s : out.shifts) s.log10_aT = Ea * (1.0 / s.temperature_K - 1.0 / out.reference_K) / (8.314462618 * std::log(10.0));
  } else if (model == ShiftModel::wlf) {
    if (out.shifts.size() < 3) throw InputError("fit-burgers: WLF shift factors need 3 temperatures or more");
    // log10 aT = -C1 (T - Tr) / (C2 + T - Tr): linear in (C1, C2) after multiplying out:
    // log aT * (T - Tr) = -C1 (T - Tr) - C2 log aT.
    Eigen::MatrixXd A(static_cast<Eigen::Index>(out.shifts.size()), 2);
    Eigen::VectorXd y(static_cast<Eigen::Index>(out.shifts.size()));
    for (std::size_t i = 0; i < out.shifts.size(); ++i) {
      const double dT = out.shifts[i].temperature_K - out.reference_K;
      A(static_cast<Eigen::Index>(i), 0) = -dT;
      A(static_cast<Eigen::Index>(i), 1) = -out.shifts[i].log10_aT;
      y[static_cast<Eigen::Index>(i)] = out.shifts[i].log10_aT * dT;
    }
    const Eigen::VectorXd c = A.completeOrthogonalDecomposition().solve(y);
    out.model_params = {c[0], c[1]};
    for (auto& s : out.shifts) {
      const double dT = s.temperature_K - out.reference_K;
      s.log10_aT = -c[0] * dT / (c[1] + dT);
    }
  }
  return out;
}

std::vector<DsrPoint> synthetic_dsr(const std::vector<paper::BurgersRow>& rows, double poisson, double f_lo_Hz,
                                    double f_hi_Hz, int per_decade) {
  std::vector<DsrPoint> out;
  const double to_shear = 1.0 / (2.0 * (1.0 + poisson));
  const int n = static_cast<int>(std::round(std::log10(f_hi_Hz / f_lo_Hz) * per_decade));
  for (const auto& r : rows) {
    const ShearBurgers b{r.E1_Pa * to_shear, r.eta1_Pa_s * to_shear, r.E2_Pa * to_shear, r.eta2_Pa_s * to_shear};
    for (int i = 0; i <= n; ++i) {
      const double f = f_lo_Hz * std::pow(10.0, static_cast<double>(i) / per_decade);
      const double w = 2.0 * std::numbers::pi * f;
      const std::complex<double> G = burgers_complex_modulus(b, w);
      out.push_back({r.temperature_K, w, std::abs(G), std::arg(G)});
    }
  }
  return out;
}

}  // namespace pavetwin::dem
