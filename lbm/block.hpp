// One uniform D2Q9 block: structure-of-arrays population storage with a ghost layer,
// in-place AA-pattern addressing and periodic ghost exchange.
//
// Storage. Populations are stored shifted by their weights, g_i = f_i - w_i (rest density
// 1), so that float storage keeps the small deviations from rest accurately (Skordos 1993,
// doi:10.1103/PhysRevE.48.4823; Lehmann et al. 2022, doi:10.1103/PhysRevE.106.015308).
// Each of the nine slots is one array of (nx+2)x(ny+2) cells, rows padded to a cache line,
// the first interior cell of each row 64-byte aligned, the slots staggered against each
// other so that the 18 streams of a sweep do not fall into the same cache sets, and the
// whole buffer on transparent huge pages where the kernel offers them (madvise).
//
// AA pattern (Bailey et al. 2009, doi:10.1109/ICPP.2009.38): one array of nine slots, two
// kinds of step. After an even number of steps (parity 0) slot i of node n holds f_i(n).
// An even step reads the nine slots of n, collides, and writes f*_i into slot opp(i) of n.
// An odd step reads f_i from slot opp(i) of n - c_i, collides, and writes f*_i into slot i
// of n + c_i, which restores the natural layout. Each node touches only its own nine
// locations, so the update is in place and race free.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "lbm/d2q9.hpp"
#include "lbm/io/state.hpp"

namespace lbstall {

// What lies beyond a block edge: its periodic image, a resting no-slip wall half a cell
// out (halfway bounce-back), or something the caller fills (coupling, far field).
enum class Edge : std::uint8_t { periodic, wall, open };

template <typename T>
class Block {
 public:
  static constexpr int Q = d2q9::Q;
  static constexpr std::ptrdiff_t kLine = 64 / sizeof(T);  // elements per cache line

  // An nx x ny block of interior cells with the given edges along x and y. Populations
  // start at rest (g = 0, rho = 1).
  Block(int nx, int ny, Edge edge_x = Edge::periodic, Edge edge_y = Edge::periodic);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  std::ptrdiff_t stride() const { return stride_; }
  int parity() const { return parity_; }
  void set_parity(int p) { parity_ = p & 1; }
  Edge edge_x() const { return edge_x_; }
  Edge edge_y() const { return edge_y_; }
  bool periodic_x() const { return edge_x_ == Edge::periodic; }
  bool periodic_y() const { return edge_y_ == Edge::periodic; }
  std::size_t bytes_allocated() const { return bytes_; }

  // Linear index of cell (x, y), with x in [-1, nx] and y in [-1, ny] (ghosts included).
  std::ptrdiff_t index(int x, int y) const { return lead_ + (y + 1) * stride_ + (x + 1); }
  // Offset of the neighbour along c_i.
  std::ptrdiff_t offset(int i) const { return d2q9::cx[i] + d2q9::cy[i] * stride_; }

  T* slot(int i) { return slot_[i]; }
  const T* slot(int i) const { return slot_[i]; }

  // The current (pre-collision) shifted populations of interior cell (x, y), whatever the
  // parity, and the inverse: store g so that the next step sees it at (x, y).
  void load(int x, int y, T (&g)[Q]) const {
    const std::ptrdiff_t n = index(x, y);
    for (int i = 0; i < Q; ++i)
      g[i] = parity_ == 0 ? slot_[i][n] : slot_[d2q9::opposite[i]][n - offset(i)];
  }
  void store(int x, int y, const T (&g)[Q]) {
    const std::ptrdiff_t n = index(x, y);
    for (int i = 0; i < Q; ++i) {
      if (parity_ == 0)
        slot_[i][n] = g[i];
      else
        slot_[d2q9::opposite[i]][n - offset(i)] = g[i];
    }
  }

  // Single populations, for boundary conditions that work link by link. incoming(x, y, i)
  // is where the next sweep reads the pre-collision f_i of cell (x, y) (what load/store
  // address); post_collision(x, y, i) is the f*_i that the last sweep produced at (x, y),
  // valid until the locations it lies in are overwritten: after an even sweep it sits in
  // slot opp(i) of the cell, after an odd sweep in slot i of the neighbour x + c_i.
  T& incoming(int x, int y, int i) {
    const std::ptrdiff_t n = index(x, y);
    return parity_ == 0 ? slot_[i][n] : slot_[d2q9::opposite[i]][n - offset(i)];
  }
  T post_collision(int x, int y, int i) const {
    const std::ptrdiff_t n = index(x, y);
    return parity_ == 1 ? slot_[d2q9::opposite[i]][n] : slot_[i][n + offset(i)];
  }

  // Sets the post-collision populations f*_i of cell (x, y) (interior or ghost) where the
  // coming streaming reads them, for the directions that lead into the interior: in slot
  // opp(i) of the cell after an even sweep (the next odd sweep pulls them), in slot i of
  // the neighbour x + c_i after an odd sweep (what that sweep would have pushed). Each
  // location written is read by one cell only, so nothing else is disturbed; directions
  // leading elsewhere are skipped, which spares the memory traffic of six of the nine
  // slots for a ghost on an edge. This is how coupling feeds a block from outside.
  void set_post_collision(int x, int y, const T (&fstar)[Q]) {
    const std::ptrdiff_t n = index(x, y);
    for (int i = 0; i < Q; ++i) {
      const int tx = x + d2q9::cx[i], ty = y + d2q9::cy[i];
      if (tx < 0 || tx >= nx_ || ty < 0 || ty >= ny_) continue;
      if (parity_ == 1)
        slot_[d2q9::opposite[i]][n] = fstar[i];
      else
        slot_[i][n + offset(i)] = fstar[i];
    }
  }

  // Periodic boundaries. After an even step, ghosts receive copies of their periodic images
  // (the odd state is read across the edges); after an odd step, what it pushed into the
  // ghosts is folded back onto the images. The sweeps themselves are purely local.
  void fill_periodic_ghosts();
  void fold_periodic_ghosts();

  // Walls, halfway bounce-back (Ladd 1994, doi:10.1017/S0022112094001771) in AA form. After
  // an even step the ghost slot opp(i) that cell x = g + c_i pulls receives x's own
  // post-collision f*_opp(i) (stored in its slot i); after an odd step what x pushed into
  // ghost g along c_j returns to x's slot opp(j).
  void fill_wall_ghosts();
  void fold_wall_ghosts();

  // Checkpoints: every stored value (ghosts included) and the parity, exactly; loading
  // refuses an image of another block size or real type.
  void save_state(io::StateWriter& out) const;
  void load_state(io::StateReader& in);

 private:
  std::size_t slot_values() const { return static_cast<std::size_t>(lead_ + (ny_ + 2) * stride_); }
  bool wall_ghost(int x, int y) const;
  // Periodic image of ghost cell (x, y), or false if the axis it leaves is not periodic.
  bool image(int x, int y, int& ix, int& iy) const;

  int nx_, ny_;
  Edge edge_x_, edge_y_;
  std::ptrdiff_t stride_, lead_;
  int parity_ = 0;
  std::size_t bytes_ = 0;
  std::unique_ptr<T, void (*)(T*)> buffer_;
  T* slot_[Q];
};

// Calls fn(x, y) for every ghost cell of an nx x ny block (corners once).
template <typename Fn>
void for_each_ghost(int nx, int ny, Fn&& fn) {
  for (int x = -1; x <= nx; ++x) {
    fn(x, -1);
    fn(x, ny);
  }
  for (int y = 0; y < ny; ++y) {
    fn(-1, y);
    fn(nx, y);
  }
}

extern template class Block<float>;
extern template class Block<double>;

}  // namespace lbstall
