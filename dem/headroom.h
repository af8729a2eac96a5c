// Vector assignment with headroom, for the tables whose size changes at every neighbour-list
// rebuild (pairs, grid cells): std::vector::assign reallocates to the exact size whenever it must
// grow, so a packing reaching a new largest count would allocate in the time loop each time. These
// grow by a quarter beyond the count instead, and then assign within the capacity.
#pragma once

#include <cstddef>
#include <type_traits>
#include <vector>

namespace pavetwin::dem {

// Room for at least n elements, a quarter more when v must grow.
template <class T>
void reserve_grown(std::vector<T>& v, std::size_t n) {
  if (v.capacity() < n) v.reserve(n + n / 4);
}

// v = n copies of value.
template <class T>
void assign_grown(std::vector<T>& v, std::size_t n, const std::type_identity_t<T>& value) {
  reserve_grown(v, n);
  v.assign(n, value);
}

// v = the elements of [first, last).
template <class T, class It>
void assign_grown(std::vector<T>& v, It first, It last) {
  reserve_grown(v, static_cast<std::size_t>(last - first));
  v.assign(first, last);
}

// v resized to n (after a clear() a plain resize also grows to the exact size).
template <class T>
void resize_grown(std::vector<T>& v, std::size_t n) {
  reserve_grown(v, n);
  v.resize(n);
}

}  // namespace pavetwin::dem
