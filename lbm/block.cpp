#include "lbm/block.hpp"

#include <sys/mman.h>

#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string>

namespace lbstall {
namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;

template <typename T>
void free_buffer(T* p) {
  std::free(p);
}

std::size_t round_up(std::size_t v, std::size_t m) { return (v + m - 1) / m * m; }

}  // namespace

template <typename T>
Block<T>::Block(int nx, int ny, Edge edge_x, Edge edge_y)
    : nx_(nx), ny_(ny), edge_x_(edge_x), edge_y_(edge_y),
      buffer_(nullptr, free_buffer<T>) {
  // Three cells at least: the one-sided second-order derivatives of fields.cpp need them.
  if (nx < 3 || ny < 3)
    throw std::invalid_argument("Block: size must be at least 3x3, got " + std::to_string(nx) +
                                "x" + std::to_string(ny));
  // Row stride: a whole number of cache lines holding the ghost-padded row.
  stride_ = static_cast<std::ptrdiff_t>(round_up(static_cast<std::size_t>(nx + 2), kLine));
  // Lead so that index(0, y) = lead + 1 + (y+1)*stride is a cache-line multiple.
  lead_ = kLine - 1;
  const std::size_t cells = static_cast<std::size_t>(lead_ + (ny + 2) * stride_ + kLine);
  // Stagger consecutive slots by 4 cache lines plus a whole number of lines.
  const std::size_t slot_elems = round_up(cells, kLine) + 4 * kLine;
  bytes_ = round_up(Q * slot_elems * sizeof(T), kHugePage);
  void* raw = std::aligned_alloc(kHugePage, bytes_);
  if (!raw) throw std::bad_alloc();
  // Huge pages cut TLB misses of the 18 streams; a hint only, so its failure is harmless.
  madvise(raw, bytes_, MADV_HUGEPAGE);
  buffer_.reset(static_cast<T*>(raw));
  for (int i = 0; i < Q; ++i) slot_[i] = buffer_.get() + i * slot_elems;
  // Zeroed in parallel so the pages are faulted in by both threads (on these one-node
  // machines where they land does not matter; the split is over the buffer, not rows).
  T* base = buffer_.get();
  const std::ptrdiff_t total = static_cast<std::ptrdiff_t>(bytes_ / sizeof(T));
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < total; ++k) base[k] = T(0);
}

template <typename T>
bool Block<T>::image(int x, int y, int& ix, int& iy) const {
  ix = x;
  iy = y;
  if (x < 0 || x >= nx_) {
    if (edge_x_ != Edge::periodic) return false;
    ix = (x + nx_) % nx_;
  }
  if (y < 0 || y >= ny_) {
    if (edge_y_ != Edge::periodic) return false;
    iy = (y + ny_) % ny_;
  }
  return true;
}

template <typename T>
bool Block<T>::wall_ghost(int x, int y) const {
  return ((x < 0 || x >= nx_) && edge_x_ == Edge::wall) || ((y < 0 || y >= ny_) && edge_y_ == Edge::wall);
}


template <typename T>
void Block<T>::fill_periodic_ghosts() {
  for_each_ghost(nx_, ny_, [&](int x, int y) {
    int ix, iy;
    if (!image(x, y, ix, iy)) return;
    const std::ptrdiff_t g = index(x, y), p = index(ix, iy);
    for (int i = 0; i < Q; ++i) slot_[i][g] = slot_[i][p];
  });
}

template <typename T>
void Block<T>::fold_periodic_ghosts() {
  for_each_ghost(nx_, ny_, [&](int x, int y) {
    int ix, iy;
    if (!image(x, y, ix, iy)) return;
    const std::ptrdiff_t g = index(x, y), p = index(ix, iy);
    for (int i = 1; i < Q; ++i) {
      // Slot i of ghost g was written by the odd step iff g - c_i is an interior cell.
      const int sx = x - d2q9::cx[i], sy = y - d2q9::cy[i];
      if (sx >= 0 && sx < nx_ && sy >= 0 && sy < ny_) slot_[i][p] = slot_[i][g];
    }
  });
}

template <typename T>
void Block<T>::fill_wall_ghosts() {
  if (edge_x_ != Edge::wall && edge_y_ != Edge::wall) return;
  for_each_ghost(nx_, ny_, [&](int x, int y) {
    if (!wall_ghost(x, y)) return;
    const std::ptrdiff_t g = index(x, y);
    for (int i = 1; i < Q; ++i) {
      const int tx = x + d2q9::cx[i], ty = y + d2q9::cy[i];
      if (tx >= 0 && tx < nx_ && ty >= 0 && ty < ny_) slot_[d2q9::opposite[i]][g] = slot_[i][g + offset(i)];
    }
  });
}

template <typename T>
void Block<T>::fold_wall_ghosts() {
  if (edge_x_ != Edge::wall && edge_y_ != Edge::wall) return;
  for_each_ghost(nx_, ny_, [&](int x, int y) {
    if (!wall_ghost(x, y)) return;
    const std::ptrdiff_t g = index(x, y);
    for (int j = 1; j < Q; ++j) {
      const int sx = x - d2q9::cx[j], sy = y - d2q9::cy[j];
      if (sx >= 0 && sx < nx_ && sy >= 0 && sy < ny_) slot_[d2q9::opposite[j]][g - offset(j)] = slot_[j][g];
    }
  });
}

template <typename T>
void Block<T>::save_state(io::StateWriter& out) const {
  out.section("block");
  out.put(std::int32_t(sizeof(T)));
  out.put(std::int32_t(nx_));
  out.put(std::int32_t(ny_));
  out.put(std::int32_t(parity_));
  for (int i = 0; i < Q; ++i) out.put_array(slot_[i], slot_values());
}

template <typename T>
void Block<T>::load_state(io::StateReader& in) {
  in.section("block");
  const auto size = in.get<std::int32_t>(), nx = in.get<std::int32_t>(), ny = in.get<std::int32_t>();
  if (size != std::int32_t(sizeof(T)) || nx != nx_ || ny != ny_)
    throw io::StateError("state image: a block of " + std::to_string(nx) + "x" + std::to_string(ny) + " with " +
                         std::to_string(size) + "-byte reals, this run has " + std::to_string(nx_) + "x" +
                         std::to_string(ny_) + " with " + std::to_string(sizeof(T)));
  parity_ = in.get<std::int32_t>() & 1;
  for (int i = 0; i < Q; ++i) in.get_array(slot_[i], slot_values());
}

template class Block<float>;
template class Block<double>;

}  // namespace lbstall
