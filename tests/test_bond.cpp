// EVCM bond geometry, stiffness (eq. 9-26 with the errata), strength (eq. 31-32) and the mortar's
// Burgers constants over temperature (Table 2, log-linear).
#include <cmath>
#include <numbers>

#include <catch2/catch.hpp>

#include "common/errors.h"
#include "common/paper_tables.h"
#include "dem/laws/bond.h"
#include "dem/laws/evcm.h"
#include "dem/mortar_temperature.h"

using namespace pavetwin;
using namespace pavetwin::dem;
using Catch::Matchers::Contains;

TEST_CASE("bond: geometry and stiffness follow the bond's cylinder", "[bond]") {
  const double L = 0.02, pi = std::numbers::pi;
  const BondGeometry g = bond_geometry(L);
  CHECK(g.area_m2 == Approx(pi * L * L / 4));
  CHECK(g.I_m4 == Approx(pi * std::pow(L, 4) / 64));
  CHECK(g.J_m4 == Approx(pi * std::pow(L, 4) / 32));
  const ElasticBondStiffness k = elastic_bond_stiffness(g, 30e9, 12e9);
  CHECK(k.normal_N_m == Approx(pi * 30e9 * L / 4));        // eq. 9
  CHECK(k.shear_N_m == Approx(pi * 12e9 * L / 4));         // eq. 10
  CHECK(k.torsion_Nm_rad == Approx(pi * 12e9 * L * L * L / 32));  // eq. 15
  CHECK(k.bending_Nm_rad == Approx(pi * 30e9 * L * L * L / 64));  // eq. 16
}

TEST_CASE("bond: Burgers constants per mode (eq. 17-26, geometry instead of the misprints)", "[bond]") {
  const double L = 0.01, pi = std::numbers::pi, nu = 0.35;
  const BondGeometry g = bond_geometry(L);
  const BurgersMaterial m{15.12e6, 530.09e6, 10.52e6, 2.05e6, nu};
  const BurgersModes mm = burgers_modes(g, m, m.E1_Pa);
  CHECK(mm.normal.K_m == Approx(m.E1_Pa * pi * L / 4));
  CHECK(mm.normal.C_m == Approx(m.eta1_Pa_s * pi * L / 4));
  CHECK(mm.normal.K_k == Approx(m.E2_Pa * pi * L / 4));
  CHECK(mm.normal.C_k == Approx(m.eta2_Pa_s * pi * L / 4));
  CHECK(mm.shear.K_m == Approx(mm.normal.K_m / (2 * (1 + nu))));
  CHECK(mm.shear.C_k == Approx(mm.normal.C_k / (2 * (1 + nu))));
  CHECK(mm.bending.K_m == Approx(m.E1_Pa * pi * L * L * L / 64));
  CHECK(mm.torsion.C_m == Approx(m.eta1_Pa_s * pi * L * L * L / 64 / (1 + nu)));
  // Mortar-aggregate (eq. 25-26): only the Maxwell springs change, to E_eq.
  const BurgersModes ma = burgers_modes(g, m, 2.0 * m.E1_Pa);
  CHECK(ma.normal.K_m == Approx(2 * mm.normal.K_m));
  CHECK(ma.normal.C_m == Approx(mm.normal.C_m));
  CHECK(ma.bending.K_k == Approx(mm.bending.K_k));
}

TEST_CASE("bond: breaks at the tensile, compressive, shear, bending and twisting loads of eq. 31-32", "[bond]") {
  const double L = 0.012, pi = std::numbers::pi;
  const BondGeometry g = bond_geometry(L);
  const BondStrength k{50e3, 400e3, 80e3};
  // The loads at which each stress reaches its strength, from eq. 31-32 directly.
  const double f_tension = k.tensile_Pa * pi * L * L / 4;
  const double f_compression = k.compressive_Pa * pi * L * L / 4;
  const double f_shear = k.shear_Pa * pi * L * L / 4;
  const double m_bend = k.tensile_Pa * pi * L * L * L / 32;
  const double m_twist = k.shear_Pa * pi * L * L * L / 16;
  auto breaks = [&](double ft, double fs, double mb, double mt) { return bond_breaks(bond_stresses(g, ft, fs, mb, mt), k); };
  CHECK_FALSE(breaks(0.99 * f_tension, 0, 0, 0));
  CHECK(breaks(1.01 * f_tension, 0, 0, 0));
  CHECK_FALSE(breaks(-0.99 * f_compression, 0, 0, 0));
  CHECK(breaks(-1.01 * f_compression, 0, 0, 0));
  CHECK_FALSE(breaks(0, 0.99 * f_shear, 0, 0));
  CHECK(breaks(0, 1.01 * f_shear, 0, 0));
  CHECK_FALSE(breaks(0, 0, 0.99 * m_bend, 0));
  CHECK(breaks(0, 0, -1.01 * m_bend, 0));
  CHECK_FALSE(breaks(0, 0, 0, 0.99 * m_twist));
  CHECK(breaks(0, 0, 0, 1.01 * m_twist));
  // Combined: half the tensile load and half the bending moment reach the tensile strength together.
  CHECK(bond_stresses(g, 0.5 * f_tension, 0, 0.5 * m_bend, 0).tensile_Pa == Approx(k.tensile_Pa));
}

TEST_CASE("mortar temperature: Table 2 at its temperatures, log-linear between, refused outside", "[bond]") {
  const auto tables = paper::load_tables(std::filesystem::path(PAVETWIN_TEST_DATA_DIR) / "paper");
  const MortarTable t(tables.burgers);
  CHECK(t.at(423.15).burgers.E1_Pa == Approx(15.12e6));
  CHECK(t.at(373.15).burgers.eta2_Pa_s == Approx(3.33e6));
  CHECK(t.at(398.15).burgers.E2_Pa == Approx(11.63e6));
  // Half way between 125 and 150 C: the geometric mean.
  CHECK(t.at(410.65).burgers.E1_Pa == Approx(std::sqrt(15.12e6 * 23.45e6)));
  CHECK_FALSE(t.at(410.65).extrapolated);
  CHECK_THROWS_WITH(t.at(433.15), Contains("160.00 C") && Contains("100.00 to 150.00 C") && Contains("extrapolation"));
  const auto hot = t.at(433.15, Extrapolation::log_linear);
  CHECK(hot.extrapolated);
  // Log-linear continuation of the 125-150 C segment.
  CHECK(hot.burgers.E1_Pa == Approx(15.12e6 * std::pow(15.12e6 / 23.45e6, 10.0 / 25.0)));
  CHECK(t.at(363.15, Extrapolation::log_linear).burgers.E1_Pa > 40.27e6);
  CHECK_THROWS_WITH(MortarTable({}), Contains("no rows"));
}

TEST_CASE("bond: the tangential states turn with the contact plane as a rigid rotation does", "[bond]") {
  // A pair turning as a rigid body carries its bond's states along: turn_with_normal on the new
  // normal must give the rotated vectors, with their lengths, in the new plane.
  const Vec3 n0 = Vec3(0.3, -0.5, 0.8).normalized();
  const Vec3 axis = n0.cross(Vec3(1.0, 0.2, -0.1)).normalized();  // perpendicular to n0
  for (const double angle : {1e-9, 1e-4, 0.05, 0.5}) {
    const Eigen::AngleAxisd turn(angle, axis);
    BondState b;
    b.normal = n0;
    const Vec3 t1 = axis.cross(n0), t2 = axis;
    b.Fs = 3.0 * t1 + 1.0 * t2;
    b.uks = -2e-6 * t1;
    b.Mb = 0.4 * t2 - 0.1 * t1;
    b.ukb = 1e-3 * (t1 + t2);
    b.core_shear = 5e-7 * t2;
    b.core_bend = -0.2 * t1;
    const BondState before = b;
    const Vec3 n = turn * n0;
    turn_with_normal(b, n);
    CHECK(b.normal == n);
    for (const auto& [now, was] : {std::pair{b.Fs, before.Fs}, {b.uks, before.uks}, {b.Mb, before.Mb}, {b.ukb, before.ukb},
                                   {b.core_shear, before.core_shear}, {b.core_bend, before.core_bend}}) {
      const Vec3 rigid = turn * was;
      CHECK((now - rigid).norm() <= 1e-12 * was.norm());
      CHECK(std::abs(now.dot(n)) <= 1e-12 * was.norm());
    }
  }
}
