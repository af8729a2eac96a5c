// Clump templates (files, analytic shapes) and the free-rotation step.
#include "dem/clumps.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "dem/particles.h"

namespace pavetwin::dem {

double ClumpTemplate::bounding_radius() const {
  double r = 0.0;
  for (std::size_t i = 0; i < radii_m.size(); ++i) r = std::max(r, offsets_m[i].norm() + radii_m[i]);
  return r;
}

double ClumpTemplate::equivalent_diameter() const { return std::cbrt(6.0 * volume_m3 / std::numbers::pi); }

ClumpTemplate ClumpTemplate::scaled(double f) const {
  ClumpTemplate t = *this;
  for (auto& o : t.offsets_m) o *= f;
  for (auto& r : t.radii_m) r *= f;
  t.volume_m3 *= f * f * f;
  t.inertia_per_density_m5 *= std::pow(f, 5);
  return t;
}

ClumpTemplate ClumpTemplate::coated(double lambda) const {
  ClumpTemplate t = *this;
  const double film = coat_thickness_m(lambda);
  for (auto& r : t.radii_m) r += film;
  t.volume_m3 *= lambda * lambda * lambda;
  t.inertia_per_density_m5 *= std::pow(lambda, 5);
  return t;
}

ClumpTemplate load_clump_template(const std::filesystem::path& file) {
  const std::string text = read_file(file);
  const std::string name = file.string();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: not valid JSON: {}", name, e.what()));
  }
  auto need = [&](const char* key) -> const nlohmann::json& {
    if (!j.contains(key)) throw InputError(fmt::format("{}: field '{}' is missing", name, key));
    return j.at(key);
  };
  try {
    if (need("format").get<std::string>() != "pavetwin-clump-template/1") {
      throw InputError(fmt::format("{}: field 'format' must be \"pavetwin-clump-template/1\"", name));
    }
    ClumpTemplate t;
    t.name = j.value("name", file.stem().string());
    t.source = j.value("source", "");
    t.volume_m3 = need("volume_m3").get<double>();
    const auto inertia = need("principal_inertia_per_density_m5").get<std::vector<double>>();
    if (inertia.size() != 3) throw InputError(fmt::format("{}: 'principal_inertia_per_density_m5' needs 3 values", name));
    t.inertia_per_density_m5 = Vec3(inertia[0], inertia[1], inertia[2]);
    for (const auto& s : need("spheres")) {
      const Vec3 c(s.at("x_m").get<double>(), s.at("y_m").get<double>(), s.at("z_m").get<double>());
      const double r = s.at("radius_m").get<double>();
      if (!(r > 0.0) || !c.allFinite()) throw InputError(fmt::format("{}: sphere {} has radius {} or a non-finite centre", name, t.radii_m.size(), r));
      t.offsets_m.push_back(c);
      t.radii_m.push_back(r);
    }
    if (t.radii_m.empty()) throw InputError(fmt::format("{}: 'spheres' is empty", name));
    if (!(t.volume_m3 > 0.0)) throw InputError(fmt::format("{}: 'volume_m3' must be positive", name));
    if (!(t.inertia_per_density_m5.minCoeff() > 0.0)) {
      throw InputError(fmt::format("{}: principal moments must be positive", name));
    }
    return t;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: {}", name, e.what()));
  }
}

std::vector<ClumpTemplate> load_clump_templates(const std::filesystem::path& file) {
  const std::string text = read_file(file);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: not valid JSON: {}", file.string(), e.what()));
  }
  if (j.value("format", "") != "pavetwin-clump-library/1") return {load_clump_template(file)};
  if (!j.contains("templates") || !j["templates"].is_array() || j["templates"].empty()) {
    throw InputError(fmt::format("{}: a clump library needs a non-empty 'templates' list of files", file.string()));
  }
  std::vector<ClumpTemplate> out;
  for (const auto& t : j["templates"]) {
    if (!t.is_string()) throw InputError(fmt::format("{}: 'templates' must list file names", file.string()));
    std::filesystem::path f = t.get<std::string>();
    if (f.is_relative()) f = file.parent_path() / f;
    out.push_back(load_clump_template(f));
  }
  return out;
}

void save_clump_template(const ClumpTemplate& t, const std::filesystem::path& file) {
  nlohmann::json j;
  j["format"] = "pavetwin-clump-template/1";
  j["name"] = t.name;
  j["source"] = t.source;
  j["volume_m3"] = t.volume_m3;
  j["principal_inertia_per_density_m5"] = {t.inertia_per_density_m5.x(), t.inertia_per_density_m5.y(),
                                           t.inertia_per_density_m5.z()};
  for (std::size_t i = 0; i < t.radii_m.size(); ++i) {
    j["spheres"].push_back({{"x_m", t.offsets_m[i].x()}, {"y_m", t.offsets_m[i].y()}, {"z_m", t.offsets_m[i].z()},
                            {"radius_m", t.radii_m[i]}});
  }
  write_file_atomically(file, j.dump(2) + "\n");
}

ClumpTemplate sphere_template(double radius_m) {
  ClumpTemplate t;
  t.name = "sphere";
  t.source = "analytic";
  t.offsets_m = {Vec3::Zero()};
  t.radii_m = {radius_m};
  t.volume_m3 = 4.0 / 3.0 * std::numbers::pi * std::pow(radius_m, 3);
  t.inertia_per_density_m5 = Vec3::Constant(0.4 * t.volume_m3 * radius_m * radius_m);
  return t;
}

ClumpTemplate dumbbell_template(double r, double a) {
  if (!(a >= 0.0 && a < r)) throw InputError("dumbbell: the half distance must be below the radius");
  ClumpTemplate t;
  t.name = "dumbbell";
  t.source = "analytic";
  t.offsets_m = {Vec3(0, 0, -a), Vec3(0, 0, a)};
  t.radii_m = {r, r};
  const double pi = std::numbers::pi;
  // Union of two balls of radius r at z = +-a. By symmetry it is twice the half z >= 0, where the
  // union's disc is that of the ball at +a (the other ball's disc is smaller there):
  // rho^2 = r^2 - (z - a)^2 for 0 <= z <= a + r. V = 2 int pi rho^2 dz, I_z = 2 int (pi/2) rho^4 dz,
  // I_x = 2 int pi (rho^4 / 4 + z^2 rho^2) dz; midpoint rule on 20 000 slices.
  const int n = 20000;
  const double h = (a + r) / n;
  double vol = 0.0, iz = 0.0, ix = 0.0;
  for (int i = 0; i < n; ++i) {
    const double z = (i + 0.5) * h;
    const double rho2 = r * r - (z - a) * (z - a);
    if (rho2 <= 0.0) continue;
    vol += pi * rho2 * h;
    iz += 0.5 * pi * rho2 * rho2 * h;
    ix += pi * (0.25 * rho2 * rho2 + z * z * rho2) * h;
  }
  t.volume_m3 = 2.0 * vol;
  t.inertia_per_density_m5 = Vec3(2.0 * ix, 2.0 * ix, 2.0 * iz);
  return t;
}

std::size_t add_clump(Particles& p, Clumps& c, const ClumpTemplate& t, const Vec3& x, const Quat& q, double density_kg_m3,
                      std::uint16_t material, const Vec3& velocity) {
  const double mass = density_kg_m3 * t.volume_m3;
  const Vec3 inertia = density_kg_m3 * t.inertia_per_density_m5;
  const std::size_t index = c.size();
  c.x.push_back(x);
  c.v.push_back(velocity);
  c.q.push_back(q.normalized());
  c.L.push_back(Vec3::Zero());
  c.force.push_back(Vec3::Zero());
  c.torque.push_back(Vec3::Zero());
  c.mass.push_back(mass);
  c.inertia.push_back(inertia);
  c.id.push_back(static_cast<std::int64_t>(index));
  // The first clump gives every sphere so far a membership (free: -1).
  p.clump.resize(p.size(), -1);
  p.body_offset.resize(p.size(), Vec3::Zero());
  const Mat3 R = q.normalized().toRotationMatrix();
  for (std::size_t s = 0; s < t.radii_m.size(); ++s) {
    const std::size_t slot = p.add(x + R * t.offsets_m[s], t.radii_m[s], 1.0, material, velocity);
    p.mass[slot] = mass;
    p.inv_mass[slot] = 1.0 / mass;
    p.inv_inertia[slot] = 1.0 / inertia.minCoeff();
    p.clump.resize(p.size(), -1);
    p.body_offset.resize(p.size(), Vec3::Zero());
    p.clump[slot] = static_cast<std::int32_t>(index);
    p.body_offset[slot] = t.offsets_m[s];
  }
  return index;
}

void Clumps::append(const Clumps& src, std::size_t c) {
  x.push_back(src.x[c]);
  v.push_back(src.v[c]);
  q.push_back(src.q[c]);
  L.push_back(src.L[c]);
  force.push_back(src.force[c]);
  torque.push_back(src.torque[c]);
  mass.push_back(src.mass[c]);
  inertia.push_back(src.inertia[c]);
  id.push_back(src.id[c]);
}

void Clumps::clear() {
  for (auto* a : {&x, &v, &L, &force, &torque, &inertia}) a->clear();
  q.clear();
  mass.clear();
  id.clear();
}

std::size_t Clumps::index_of(std::int64_t body, const char* what) const {
  const auto at = std::lower_bound(id.begin(), id.end(), body);
  if (at == id.end() || *at != body) throw InputError(fmt::format("{}: a sphere of clump {}, which is not there", what, body));
  return static_cast<std::size_t>(at - id.begin());
}

Vec3 Clumps::omega(std::size_t c, const Mat3& R) const {
  const Vec3 Lb = R.transpose() * L[c];
  return R * Vec3(Lb.x() / inertia[c].x(), Lb.y() / inertia[c].y(), Lb.z() / inertia[c].z());
}

namespace {
// Exact free rotation about principal axis k for time h: the body-frame momentum turns by -phi about
// e_k and the orientation by +phi, phi = h L_k / I_k. One sine and cosine, of phi / 2: the turn's
// quaternion is (cos phi/2, sin phi/2 e_k), and cos phi = 1 - 2 sin^2 phi/2, sin phi = 2 sin cos phi/2.
void rotate_about(Quat& q, Vec3& Lb, int k, const Vec3& inertia, double h) {
  const double half = 0.5 * h * Lb[k] / inertia[k];
  const double s = std::sin(half), c = std::cos(half);
  const double cos_phi = 1.0 - 2.0 * s * s, sin_phi = 2.0 * s * c;
  const int a = (k + 1) % 3, b = (k + 2) % 3;  // the plane the turn acts in, right-handed about e_k
  const double la = Lb[a], lb = Lb[b];
  Lb[a] = cos_phi * la + sin_phi * lb;
  Lb[b] = cos_phi * lb - sin_phi * la;
  Quat turn(c, 0.0, 0.0, 0.0);
  turn.vec()[k] = s;
  q = q * turn;
}
}  // namespace

void rotate_free(Quat& q, const Vec3& L_world, const Vec3& inertia, double h) {
  Vec3 Lb = q.conjugate() * L_world;
  rotate_about(q, Lb, 0, inertia, 0.5 * h);
  rotate_about(q, Lb, 1, inertia, 0.5 * h);
  rotate_about(q, Lb, 2, inertia, h);
  rotate_about(q, Lb, 1, inertia, 0.5 * h);
  rotate_about(q, Lb, 0, inertia, 0.5 * h);
  q.normalize();
}

}  // namespace pavetwin::dem
