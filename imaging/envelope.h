// The specimen's envelope in 3D: the air connected to the outside of the specimen (above a free
// surface, below it, around a core, inside a container), which is not air void of the specimen.
// Defined as a rolling ball: the outer air is every void voxel within `radius` of the centre of a
// void ball of that radius that is connected (6-connected centres) to an open face of the volume.
// Pores of the specimen too narrow for the ball stay pores even where they open to the surface;
// air wider than the ball that reaches an open face is outside. A face (the bottom slice, the top
// slice, the lateral rim of the specimen's cross-section, judged slice by slice) is open when at
// least `open_fraction` of its voxels are void at the preliminary threshold: a crop inside the
// material has none and nothing is removed. Beyond an open face the air is taken to go on (a layer
// as thick as the ball), so balls centred outside the frame reach the specimen's surface. Two exact
// Euclidean distance transforms and a labelling over the (padded) volume.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pavetwin::imaging {

struct EnvelopeOptions {
  double radius_px = 8.0;
  double open_fraction = 0.8;
  bool force_open = false;  // every face open (the user says the specimen is in air)
  std::uint64_t max_bytes = 8ull << 30;  // the distance transforms' memory, checked once a face is open
  std::string name;                      // the stack, for messages
};

struct Envelope {
  std::vector<std::uint8_t> outside;       // 1: outer air; x fastest, nx * ny * nz (empty: none found)
  long outside_voxels = 0;
  std::array<double, 3> face_void{};       // void fraction of the bottom, top and lateral faces
  std::array<bool, 3> open{};              // which faces were open (the rim: in any slice)
};

// `phase`: 0 void, 1 solid, 255 outside the specimen's cross-section (never air to remove: it is
// out already), nx * ny * nz, x fastest.
Envelope outer_air(const std::vector<std::uint8_t>& phase, int nx, int ny, int nz, const EnvelopeOptions& options);

}  // namespace pavetwin::imaging
