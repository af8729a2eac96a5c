// Scene-reading helpers shared by dem/scene.cpp and dem/scene_particles.cpp (not a public interface:
// scenes are read through dem/scene.h's read_scene).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>

#include "common/config.h"
#include "dem/scene.h"

namespace pavetwin::dem {

Vec3 read_vec3(const config::Section& s, std::string_view key, const units::Dimension& dim);
std::optional<Vec3> read_optional_vec3(const config::Section& s, std::string_view key, const units::Dimension& dim);
// The index of the material a key names; the scene's materials listed on a bad name.
std::uint16_t material_at(const ContactModel& model, const config::Section& s, std::string_view key);

// The scene's `particles` section: a file, a list, a Table 5 sample, a mix's sample or groups of
// sizes, inserted at random in its region (spheres, or clumps of templates). Sets sc.particles,
// sc.clumps, sc.fines_cutoff_m and sc.sample; a sample's grains come from overrides.sample_grains when set.
void read_particles(const config::Section& root, const std::filesystem::path& base, const SceneOverrides& overrides, Scene& sc);

}  // namespace pavetwin::dem
