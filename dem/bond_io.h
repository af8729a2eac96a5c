// An EVCM bond state field by field through the binary writer and reader (checkpoints and a
// domain's hand-over between ranks): no padding bytes travel.
#pragma once

#include "dem/binary_io.h"
#include "dem/laws/evcm.h"

namespace pavetwin::dem {

inline void put_bond(BinaryWriter& w, const BondState& b) {
  w.put(b.bonded);
  w.put(b.broken);
  for (const double v : {b.length_m, b.Fn, b.ukn, b.Mt, b.ukt, b.core_twist}) w.put(v);
  for (const Vec3& v : {b.normal, b.Fs, b.uks, b.Mb, b.ukb, b.core_shear, b.core_bend}) w.put(v);
}

inline BondState get_bond(BinaryReader& r) {
  BondState b;
  b.bonded = r.get<std::uint8_t>();
  b.broken = r.get<std::uint8_t>();
  for (double* v : {&b.length_m, &b.Fn, &b.ukn, &b.Mt, &b.ukt, &b.core_twist}) *v = r.get<double>();
  for (Vec3* v : {&b.normal, &b.Fs, &b.uks, &b.Mb, &b.ukb, &b.core_shear, &b.core_bend}) *v = r.get<Vec3>();
  return b;
}

}  // namespace pavetwin::dem
