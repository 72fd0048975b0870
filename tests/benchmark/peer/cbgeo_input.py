#!/usr/bin/python3
"""Write CB-Geo MPM input for the 2-D Mohr-Coulomb sand column collapse benchmark.

Background mesh: 250 x 110 square quad4 cells of 4 mm (1.0 m x 0.44 m), origin at (0, 0).
Column: 0.2 m wide x 0.4 m high at the left wall, 2 x 2 points per cell at the cell quarter
points (50 x 100 cells -> 20,000 points). Free-slip left wall (x = 0: v_x = 0) and free-slip
base (y = 0: v_y = 0) as nodal velocity constraints.

Usage: cbgeo_input.py OUTDIR [NSTEPS] [DT]
Writes OUTDIR/{mesh.txt, particles.txt, particles-cells.txt, velocity-constraints.txt, mpm.json}.
"""
import json
import os
import sys

CELL = 0.004          # cell size, m
NX, NY = 250, 110     # cells
COL_NX, COL_NY = 50, 100  # column cells (0.2 m x 0.4 m)
PPC_DIR = 2           # points per cell per direction


def node_id(i, j):
    return j * (NX + 1) + i


def write_mesh(path):
    with open(path, "w") as f:
        f.write(f"{(NX + 1) * (NY + 1)} {NX * NY}\n")
        for j in range(NY + 1):
            for i in range(NX + 1):
                f.write(f"{i * CELL:.6f} {j * CELL:.6f}\n")
        for j in range(NY):
            for i in range(NX):
                # counter-clockwise, as CB-Geo's ED2Q4 expects
                f.write(f"{node_id(i, j)} {node_id(i + 1, j)} "
                        f"{node_id(i + 1, j + 1)} {node_id(i, j + 1)}\n")


def write_particles(path):
    offsets = [(k + 0.5) / PPC_DIR for k in range(PPC_DIR)]
    points = []
    for j in range(COL_NY):
        for i in range(COL_NX):
            for oy in offsets:
                for ox in offsets:
                    points.append(((i + ox) * CELL, (j + oy) * CELL))
    with open(path, "w") as f:
        f.write(f"{len(points)}\n")
        for x, y in points:
            f.write(f"{x:.7f} {y:.7f}\n")
    return len(points)


def write_particle_cells(path):
    """Particle id -> cell id, so CB-Geo skips its set-up search over all cells per point."""
    with open(path, "w") as f:
        pid = 0
        for j in range(COL_NY):
            for i in range(COL_NX):
                for _ in range(PPC_DIR * PPC_DIR):
                    f.write(f"{pid} {j * NX + i}\n")
                    pid += 1


def write_constraints(path):
    lines = []
    for j in range(NY + 1):                    # left wall: v_x = 0
        lines.append(f"{node_id(0, j)} 0 0.0")
    for i in range(NX + 1):                    # base: v_y = 0
        lines.append(f"{node_id(i, 0)} 1 0.0")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def write_json(path, nsteps, dt):
    config = {
        "title": "Sand column collapse 2-D, 20,000 points (runout peer benchmark)",
        "mesh": {
            "mesh": "mesh.txt",
            "io_type": "Ascii2D",
            "cell_type": "ED2Q4",
            "node_type": "N2D",
            "isoparametric": False,
            "check_duplicates": False,
            "particle_cells": "particles-cells.txt",
            "boundary_conditions": {
                "velocity_constraints": [{"file": "velocity-constraints.txt"}]
            },
        },
        "particles": [{
            "generator": {
                "type": "file",
                "location": "particles.txt",
                "io_type": "Ascii2D",
                "particle_type": "P2D",
                "material_id": 0,
                "pset_id": 0,
                "check_duplicates": False,
            }
        }],
        "materials": [{
            "id": 0,
            "type": "MohrCoulomb2D",
            "density": 1600.0,
            "youngs_modulus": 1.0e7,
            "poisson_ratio": 0.3,
            "softening": False,
            "friction": 30.0,
            "dilation": 0.0,
            "cohesion": 1.0,
            "residual_friction": 30.0,
            "residual_dilation": 0.0,
            "residual_cohesion": 1.0,
            "peak_pdstrain": 0.0,
            "residual_pdstrain": 0.0,
            # below the apex c cot(phi) = 1.73 Pa and clear of CB-Geo's -0.1 Pa yield tolerance
            "tension_cutoff": 0.5,
        }],
        "external_loading_conditions": {"gravity": [0.0, -9.81]},
        "analysis": {
            "type": "MPMExplicit2D",
            "mpm_scheme": "usf",
            "velocity_update": False,
            "locate_particles": True,
            "pressure_smoothing": False,
            "interface": False,
            "dt": dt,
            "nsteps": nsteps,
            "uuid": "sand-column",
        },
        # step 0 is always written (step % output_steps == 0); nothing after it
        "post_processing": {"path": "results/", "output_steps": 100000000},
    }
    with open(path, "w") as f:
        json.dump(config, f, indent=2)


def main():
    outdir = sys.argv[1] if len(sys.argv) > 1 else "case"
    nsteps = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
    dt = float(sys.argv[3]) if len(sys.argv) > 3 else 1.3e-5
    os.makedirs(outdir, exist_ok=True)
    write_mesh(os.path.join(outdir, "mesh.txt"))
    n = write_particles(os.path.join(outdir, "particles.txt"))
    write_particle_cells(os.path.join(outdir, "particles-cells.txt"))
    write_constraints(os.path.join(outdir, "velocity-constraints.txt"))
    write_json(os.path.join(outdir, "mpm.json"), nsteps, dt)
    print(f"{outdir}: {(NX + 1) * (NY + 1)} nodes, {NX * NY} cells, {n} points, "
          f"{nsteps} steps of {dt} s")


if __name__ == "__main__":
    main()
