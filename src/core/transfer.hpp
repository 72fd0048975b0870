#pragma once
// Point-grid transfers of one explicit step, for a shape function chosen once at set-up, run in
// parallel (OpenMP) and deterministic: results do not depend on the number of threads
// (docs/performance.md, "Parallel step").
//
// Points are grouped into vertical strips of `strip_width` cell columns. A point scatters only to
// the nodes of its own strip and the first node line of each neighbouring strip, so strips two
// apart never touch the same node: points-to-grid runs the even strips in parallel, then the odd
// ones. Inside a strip the points are visited in index order, so every node sums its
// contributions in the same order whatever the thread count.
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "config/site_config.hpp"
#include "core/grid.hpp"
#include "core/points.hpp"

namespace runout::core {

// The points of each strip, as index lists into Points (stable: increasing index in a strip).
struct PointBins {
  // Wide enough that same-colour strips are disjoint for the widest stencil (3 nodes: a strip of
  // w cell columns touches w + 3 node lines), narrow enough to give two threads work.
  static constexpr int strip_width = 4;
  int n_strips = 0;
  std::vector<std::int32_t> begin;    // n_strips + 1 offsets into `points`
  std::vector<std::int32_t> points;   // point indices, strip by strip
  std::vector<std::int32_t> strip_of; // scratch: each point's strip
  std::vector<std::int32_t> thread_count;  // scratch: points of each thread in each strip, then
                                           // the next free place of each thread's points there
  NodeBox reach;                      // the nodes the points' stencils (and wall images) can touch
  // The cells holding points, as a box of cell indices, with one cell of margin (build() and
  // GridGeometry::cell_of round differently on a cell edge); the F-bar sums live on it only.
  NodeBox cells;

  void resize(std::size_t n_points, const GridGeometry& grid);
  void build(const std::vector<Vec2>& x, const GridGeometry& grid);
};

// Calls visit(s) for the strips s = first, first + stride, ... in parallel, each thread taking one
// contiguous run of them holding about the same number of points. Contiguous runs keep the
// strips two threads work on at the same time far apart: adjacent same-colour strips are only a
// few nodes apart in a grid row, and two threads writing them at once share cache lines (with a
// strip at a time handed out in turn, points-to-grid gained 1.06-1.3 x from a second thread). The
// runs depend on the thread count, but nothing summed does: a node or cell is written by one
// strip of a colour only, and a strip always visits its points in the same order.
template <class Visit>
void for_strip_runs(const PointBins& bins, int first, int stride, Visit&& visit) {
#pragma omp parallel if (worth_parallel(bins.points.size()))
  {
    const std::int64_t threads = omp_get_num_threads();
    const std::int64_t thread = omp_get_thread_num();
    std::int64_t total = 0;
    for (int s = first; s < bins.n_strips; s += stride) total += bins.begin[s + 1] - bins.begin[s];
    std::int64_t before = 0;
    for (int s = first; s < bins.n_strips; s += stride) {
      const std::int64_t count = bins.begin[s + 1] - bins.begin[s];
      // The thread whose share of the points holds this strip's middle point.
      const std::int64_t owner = total == 0 ? 0 : std::min(threads - 1, (2 * before + count) * threads / (2 * total));
      if (owner == thread) visit(s);
      before += count;
    }
  }
}

// Per-step scratch arrays, sized once (no allocation in the time loop). A step writes the new
// point state here and swaps it in only once the step has passed every check, so a failed step
// leaves the points as they were (the last good state, to checkpoint). The new positions and
// deformation gradients are not stored: they follow from the old ones and this workspace
// (next_position; Simulation's deformation increment), so the guards and the commit compute them
// again, 48 bytes a point fewer (docs/performance.md, "Memory per point").
struct Workspace {
  std::vector<Mat2> velocity_gradient;     // L = grad v at each point, 1/s
  std::vector<Vec2> v_next;
  std::vector<Mat2> C_next;
  std::vector<Sym3> sigma_next;
  std::vector<double> eps_p_next;
  std::vector<double> opening_next;
  // Arrays over cells cover only the box the points occupy (bins.cells; for cell_count, the strips
  // they occupy), not the whole domain: they grow when the material reaches a larger box than
  // before, the only allocation in the time loop, rare and amortised (docs/performance.md).
  std::vector<std::int32_t> cell_count;    // reordering the points by cell: a counting sort
  std::vector<double> cell_volume;         // F-bar: sum of point volumes in a cell of bins.cells
  std::vector<double> cell_volume_change;  // F-bar: sum of V_p det(dF_p) in a cell of bins.cells
  std::vector<double> block_sum;           // deterministic reductions: up to 3 partial sums a block
  std::vector<double> block_seconds;       // the stress update's time per block, s (shares the threads' work)
  PointBins bins;
  void resize(std::size_t n_points, const GridGeometry& grid);
  // Room for n_points after points were added (split): the per-point arrays grow, keeping what
  // they hold (scratch, rewritten before it is read; the blocks' times, which balance the threads).
  void fit_points(std::size_t n_points);
  void fit_cells();                        // the F-bar arrays to bins.cells
};

// Points a reduction block: partial sums over fixed blocks of points, added in block order, give
// the same total for any thread count.
inline constexpr std::size_t reduction_block = 1024;

// A point's position after a step of dt at its new velocity: the one formula the guards and the
// commit share, so that the position checked is bit for bit the position kept.
inline Vec2 next_position(const GridGeometry& grid, const Vec2& x, const Vec2& v_next, double dt) {
  return grid.kept_off_walls(x + dt * v_next);
}

struct TransferResult {
  double max_speed = 0.0;    // largest point speed after the step, m/s
};

struct Kernels {
  // Mass, APIC momentum, internal force -V sigma grad(w) and gravity m w g on the nodes.
  void (*points_to_grid)(const Points& points, const PointBins& bins, const Vec2& gravity, bool apic, Grid& grid);
  // MUSL's second transfer: momentum only, from the updated point velocities (v_next, C_next).
  void (*momentum_to_grid)(const Points& points, const Workspace& work, bool apic, Grid& grid);
  // Velocities and the APIC matrix into the workspace (v_next, C_next); the velocity gradient
  // too when `with_gradient` (USL). With flip > 0 each point also keeps that share of its own
  // velocity's departure from the old nodal field, v_p + sum w (v_i - v_i_old) at flip = 1
  // (FLIP). `old_velocity` (read only with flip > 0) is that field: the material's own nodal
  // velocities before the walls and the force, so that the increment v_i - v_i_old carries the
  // walls' impulse too (read after the walls' fold, which removes the normal momentum at a wall
  // node, it left a point moving into a wall the share flip of its approach speed every step).
  TransferResult (*grid_to_points)(const Grid& grid, bool apic, bool with_gradient, double flip,
                                   const GridArray<Vec2>& old_velocity, const Points& points, Workspace& work);
  // The velocity gradient alone (MUSL), at the points' current positions.
  void (*velocity_gradient)(const Grid& grid, const Points& points, Workspace& work);
};

Kernels make_kernels(config::ShapeFunction shape);

}  // namespace runout::core
