// Rigid clumps of overlapping spheres (grains reconstructed from CT, or analytic shapes).
//
// A clump template holds the spheres in the body frame (the grain's principal axes, its centre of
// mass at the origin) and the grain's own volume and principal moments per unit density, taken from
// the grain itself, never from summing the overlapping spheres (PHYSICS.md §1). Clump instances are
// rigid bodies in structure-of-arrays form: centre, velocity, orientation quaternion (body to world)
// and angular momentum; their member spheres live in Particles with a clump index and a body-frame
// offset, and follow the body. Rotation is integrated with the symplectic splitting of Dullweber,
// Leimkuhler and McLachlan (1997): exact free rotations about the principal axes in the sequence
// x, y, z, y, x, so torque-free precession keeps |L| and the kinetic energy.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "dem/vec.h"

namespace pavetwin::dem {

struct ClumpTemplate {
  std::string name;
  std::string source;              // where it came from (a grain of a scan, an analytic shape)
  std::vector<Vec3> offsets_m;     // sphere centres in the body frame
  std::vector<double> radii_m;
  double volume_m3 = 0.0;          // of the grain
  Vec3 inertia_per_density_m5 = Vec3::Zero();  // principal moments / density
  // Radius of the sphere about the centre that contains every member sphere.
  double bounding_radius() const;
  // Volume-equivalent diameter (6 V / pi)^(1/3).
  double equivalent_diameter() const;
  // The template scaled by a length factor (volume x f^3, inertia x f^5).
  ClumpTemplate scaled(double factor) const;
  // The grain coated with mortar (PHYSICS.md §1): a film of the thickness a sphere of the grain's
  // equivalent diameter gets from lambda, t = (lambda - 1) d_eq / 2, added to every member sphere's
  // radius (the union dilated by t, so small member spheres are not coated less than large ones); the
  // volume and moments those of the grain scaled by lambda (x lambda^3, x lambda^5), the coat taken at
  // the grain's density as for coated spheres. Member cores are the radii less t.
  ClumpTemplate coated(double lambda) const;
  double coat_thickness_m(double lambda) const { return (lambda - 1.0) * 0.5 * equivalent_diameter(); }
};

// Reads a template file (JSON, format "pavetwin-clump-template/1", docs/formats.md); errors name the
// file and the field.
ClumpTemplate load_clump_template(const std::filesystem::path& file);
// Reads a template file, or every template of a library index (JSON, format
// "pavetwin-clump-library/1", written by `pavetwin reconstruct` from a scan: its "templates" list
// holds template files relative to the index).
std::vector<ClumpTemplate> load_clump_templates(const std::filesystem::path& file);
// Writes one (JSON), atomically.
void save_clump_template(const ClumpTemplate& t, const std::filesystem::path& file);

// Analytic templates for tests and demos: a single sphere, and a dumbbell of two spheres of radius r
// with centres 2a apart (a < r; volume and inertia of the union computed exactly).
ClumpTemplate sphere_template(double radius_m);
ClumpTemplate dumbbell_template(double radius_m, double half_distance_m);

struct Clumps {
  std::vector<Vec3> x;            // centre of mass [m]
  std::vector<Vec3> v;            // [m/s]
  std::vector<Quat> q;            // orientation, body to world
  std::vector<Vec3> L;            // angular momentum, world frame [kg m^2/s]
  std::vector<Vec3> force;        // [N]
  std::vector<Vec3> torque;       // about the centre [N m]
  std::vector<double> mass;       // [kg]
  std::vector<Vec3> inertia;      // principal moments [kg m^2]
  std::vector<std::int64_t> id;

  std::size_t size() const { return x.size(); }
  // The stable id of the body a sphere's clump index `c` names (-1: a free sphere).
  std::int64_t id_of(std::int32_t c) const { return c >= 0 ? id[static_cast<std::size_t>(c)] : -1; }
  // Angular velocity in the world frame [rad/s]; the second form with the body's rotation R (body to world).
  Vec3 omega(std::size_t c) const { return omega(c, q[c].toRotationMatrix()); }
  Vec3 omega(std::size_t c, const Mat3& R) const;
  // Appends body c of `src` (a domain's hand-over between ranks), and empties every array keeping
  // its capacity.
  void append(const Clumps& src, std::size_t c);
  void clear();
  // The index of the body with stable id `id` in a set sorted by id (InputError naming `what` when
  // it is not there).
  std::size_t index_of(std::int64_t id, const char* what) const;
};

struct Particles;

// Appends a clump of template `t` with its centre at `x`, orientation `q` (body to world), density
// and material; its member spheres are appended to `p` (their mass is the clump's, for the contact
// laws' effective mass). Returns the clump's index.
std::size_t add_clump(Particles& p, Clumps& c, const ClumpTemplate& t, const Vec3& x, const Quat& q, double density_kg_m3,
                      std::uint16_t material, const Vec3& velocity = Vec3::Zero());

// One free-rotation step of length h for a body with principal moments `inertia` (DLM splitting):
// updates the orientation and the world angular momentum (which a free rotation leaves unchanged).
void rotate_free(Quat& q, const Vec3& L_world, const Vec3& inertia, double h);

}  // namespace pavetwin::dem
