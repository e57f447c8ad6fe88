#include "sim/lbm/lattice.hpp"

#include <utility>

namespace je::lbm {

// Stagger the 18 arrays' start addresses: array k starts 64*(2k+1) bytes past a 4 KiB
// boundary (mod 4 KiB), the second copy a further 2 KiB. Page-aligned arrays lose 20-25 %
// to 4K aliasing and L1 set conflicts on the development machine (docs/benchmarks.md).
template <class T>
Lattice<T>::Lattice(int nx, int ny) : nx_(nx), ny_(ny) {
  const std::size_t n = cells_with_halo();
  const std::size_t page = 4096 / sizeof(T);
  const std::size_t per = (n + page - 1) / page * page + page;  // room for the offset
  storage_.assign(per * 2 * kQ + page, T(0));
  auto* base = storage_.data();
  std::size_t misalign = (reinterpret_cast<std::uintptr_t>(base) % 4096) / sizeof(T);
  std::size_t first = (page - misalign) % page;  // first page-aligned element
  for (int c = 0; c < 2; ++c)
    for (int q = 0; q < kQ; ++q) {
      const std::size_t k = std::size_t(c) * kQ + q;
      const std::size_t off_bytes = (64 * (2 * q + 1) + (c ? 2048 : 0)) % 4096;
      T* p = base + first + k * per + off_bytes / sizeof(T);
      (c == 0 ? src_ : dst_)[q] = p;
    }
  flags_.assign(n, kFluid);
}

template <class T>
void Lattice<T>::swap() {
  for (int q = 0; q < kQ; ++q) std::swap(src_[q], dst_[q]);
}

template <class T>
std::size_t Lattice<T>::bytes_allocated() const {
  return storage_.capacity() * sizeof(T) + flags_.capacity();
}

template class Lattice<float>;
template class Lattice<double>;

}  // namespace je::lbm
