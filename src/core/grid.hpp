#pragma once
// The fixed (Eulerian) background grid: uniform square cells of size h. Nodes carry mass, momentum,
// force and velocity, reset every step. One ring of ghost nodes lies outside the domain, so that the
// quadratic B-spline stencil of a point anywhere inside the domain stays on the grid; the walls use
// the ghosts as mirror images (free slip) or as contact nodes.
#include <sys/mman.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "material/tensor.hpp"

namespace runout::core {

// Loops over fewer items than this run on one thread: a parallel region costs microseconds to
// start and far more when the cores are shared, which small scenes (and tests) would feel.
inline bool worth_parallel(std::size_t items) { return items >= 4096; }

struct GridGeometry {
  Vec2 origin = Vec2::Zero();  // lower-left corner of the domain (node (0, 0))
  double cell_size = 0.0;
  int n_cells_x = 0;
  int n_cells_z = 0;
  static constexpr int ghost = 1;

  // Node indices run from -ghost to n_cells + ghost in each direction.
  int n_nodes_x() const { return n_cells_x + 1 + 2 * ghost; }
  int n_nodes_z() const { return n_cells_z + 1 + 2 * ghost; }
  int n_nodes() const { return n_nodes_x() * n_nodes_z(); }
  int node(int i, int j) const { return (i + ghost) + (j + ghost) * n_nodes_x(); }
  Vec2 node_position(int i, int j) const { return origin + cell_size * Vec2(i, j); }
  int n_cells() const { return n_cells_x * n_cells_z; }
  // The column and row of the cell holding x (outside [0, n_cells) when x is outside the domain).
  // The one rounding every cell lookup shares: the strips' binning and the F-bar cells must agree
  // on a cell edge, or two strips would write one cell at once.
  std::array<int, 2> cell_column_row(const Vec2& x) const {
    const Vec2 local = (x - origin) / cell_size;
    return {static_cast<int>(std::floor(local.x())), static_cast<int>(std::floor(local.y()))};
  }
  // The cell holding position x (may lie outside [0, n_cells) when x is outside the domain).
  int cell_of(const Vec2& x) const;
  // x kept on the domain's lower and left edges, the rigid base and back wall of the step scene.
  // The walls hold the nodes (no velocity into a wall), but a point's velocity interpolated from
  // nodes above can still point into the base (B-splines reach two nodes up) and carry it a
  // round-off distance through it (1e-8 m seen): impenetrable walls stop it there.
  Vec2 kept_off_walls(const Vec2& x) const { return x.cwiseMax(origin); }
  bool inside(const Vec2& x) const {
    const Vec2 local = (x - origin) / cell_size;
    return local.x() >= 0.0 && local.y() >= 0.0 && local.x() < n_cells_x && local.y() < n_cells_z;
  }
};

// A rectangle of nodes, indices inclusive (ghosts included): the nodes the material can reach.
struct NodeBox {
  int i0 = 0, i1 = -1, j0 = 0, j1 = -1;
  bool empty() const { return i1 < i0 || j1 < j0; }
  std::size_t size() const { return empty() ? 0 : static_cast<std::size_t>(i1 - i0 + 1) * (j1 - j0 + 1); }
  NodeBox united(const NodeBox& other) const;
};

// Calls visit(node) for every node of `box`, row by row; over the rows in parallel when `parallel`
// and the box is large (visit must then write only its own node; sums need parallel = false).
template <class Visit>
void for_each_node(const GridGeometry& geometry, const NodeBox& box, bool parallel, Visit&& visit) {
#pragma omp parallel for schedule(static) if (parallel && worth_parallel(box.size()))
  for (int j = box.j0; j <= box.j1; ++j) {
    for (int node = geometry.node(box.i0, j); node <= geometry.node(box.i1, j); ++node) visit(node);
  }
}

// Memory the operating system hands out zeroed (anonymous pages), for arrays over the whole grid:
// default construction writes nothing, so a page holds resident memory only once the material
// reaches its nodes (the grid covers the whole domain, the material a part of it; docs/
// performance.md, "Memory per point"). For element types whose zero is all zero bits, and for
// vectors sized once, at construction: growing one again within its capacity (after a shrink or
// a clear) would not zero the reused elements. Grid::reset() therefore builds fresh arrays.
template <class T>
struct ZeroPageAllocator {
  static_assert(std::is_trivially_destructible_v<T>);  // doubles and Eigen vectors of doubles
  using value_type = T;
  ZeroPageAllocator() = default;
  template <class U>
  ZeroPageAllocator(const ZeroPageAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    void* memory = mmap(nullptr, n * sizeof(T), PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (memory == MAP_FAILED) throw std::bad_alloc();
    return static_cast<T*>(memory);
  }
  void deallocate(T* p, std::size_t n) noexcept { munmap(p, n * sizeof(T)); }
  // Value-initialisation (a vector's resize or sized constructor): the fresh page is zero already.
  template <class U>
  void construct(U*) noexcept {}
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  friend bool operator==(const ZeroPageAllocator&, const ZeroPageAllocator&) { return true; }
};

template <class T>
using GridArray = std::vector<T, ZeroPageAllocator<T>>;

struct Grid {
  GridGeometry geometry;
  GridArray<double> mass;
  GridArray<Vec2> momentum;
  // The force and the velocity share one array, 16 bytes a node fewer (docs/performance.md,
  // "Memory per point"): it is the force from a reset to the velocities, which use the force up
  // and overwrite it node by node (velocities_from_force), then the velocity until the next reset.
  // The vector that does not hold the array is empty.
  GridArray<Vec2> force;
  GridArray<Vec2> velocity;

  explicit Grid(const GridGeometry& geometry_in = {});
  // Zeroes every node; the shared array is then the (zero) velocity.
  void reset();
  // Zeroes mass, momentum and force on the nodes of `box` only (the others are zero already: the
  // last step wrote inside the box); the shared array is then the force.
  void reset(const NodeBox& box);
  // The force array, overwritten with the velocities, becomes the velocity array.
  void velocities_from_force() { velocity.swap(force); }
};

}  // namespace runout::core
