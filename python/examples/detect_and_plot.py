#!/usr/bin/env python3
"""Detects the near-regular structure of a mesh and writes it as a PLY with faces coloured by patch.

    python3 detect_and_plot.py [MESH] [--out structure.ply]

MESH defaults to ../shared/data/chinese-dragon-10k.off (next to the nrg clone). Open the PLY in any
mesh viewer (MeshLab, Blender): each selected patch has its own colour, the rest of the surface is
grey. No plotting library is needed.
"""
import argparse
import colorsys
import pathlib

import numpy as np

import nrg

DEFAULT_MESH = pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "chinese-dragon-10k.off"


def patch_colours(structure, face_count):
    """uint8 (#F, 3): a distinct hue per patch (golden-ratio steps), grey where no patch is."""
    colours = np.full((face_count, 3), 190, dtype=np.uint8)
    for patch in structure.patches:
        hue = (patch["id"] * 0.618033988749895) % 1.0
        colours[patch["faces"]] = np.round(np.array(colorsys.hsv_to_rgb(hue, 0.65, 0.95)) * 255)
    return colours


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mesh", nargs="?", default=str(DEFAULT_MESH.resolve()))
    parser.add_argument("--out", default="structure.ply", help="output PLY (default: structure.ply)")
    args = parser.parse_args()

    V, F = nrg.read_mesh(args.mesh)
    structure = nrg.detect(V, F)  # HKS samples, both patterns, partial mode
    nrg.write_mesh(args.out, V, F, face_colors=patch_colours(structure, len(F)))

    lp = structure.lp
    print(f"{args.mesh}: {len(V)} vertices, {len(F)} faces")
    print(f"structure: {structure.pattern}, {len(structure.patches)} patches, "
          f"{len(structure.location_points)} location points, {len(structure.curves)} curves")
    print(f"LP: {lp['variables']} variables, {lp['status']}, {'integral' if lp['integral'] else 'rounded'}")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
