#!/usr/bin/env python3
"""The final segregation patterns of the drum loop side by side: the DEM's
grains at the end of the run (dem_final.csv, the large species dark) and
the continuum's phi of the large species (final.vtu of the stored
continuum run), one PNG per case in doc/validation/.

  scripts/plot_drum_patterns.py [--cases cal_5050,pred_7525] [--seed 1]
"""
import argparse
import base64
import gzip
import os
import struct
import sys
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import drum_measures as dm  # noqa: E402
from study_drum_loop import CASES, CONTINUUM_DATA, DATA, ROOT  # noqa: E402


def vtu_arrays(path):
    """The DataArrays of a deal.II VTU (zlib-compressed base64 blocks) by
    name (Points for the coordinates), as flat lists."""
    text = gzip.open(path, "rt").read()
    kinds = {"Float32": "f", "Float64": "d", "Int32": "i", "UInt8": "B"}
    out = {}
    position = 0
    while True:
        start = text.find("<DataArray", position)
        if start < 0:
            return out
        head_end = text.find(">", start)
        head = text[start:head_end]
        end = text.find("</DataArray>", head_end)
        body = text[head_end + 1:end].strip()
        position = end
        name = head.split('Name="')[1].split('"')[0] if 'Name="' in head \
            else "Points"
        kind = kinds[head.split('type="')[1].split('"')[0]]
        # header: number of blocks, block size, last size, compressed sizes
        n_blocks = struct.unpack("<I", base64.b64decode(body[:8])[:4])[0]
        header_length = 4 * ((4 * (3 + n_blocks) + 2) // 3)
        header = struct.unpack("<%dI" % (3 + n_blocks),
                               base64.b64decode(body[:header_length]))
        raw = base64.b64decode(body[header_length:])
        data, offset = b"", 0
        for size in header[3:]:
            data += zlib.decompress(raw[offset:offset + size])
            offset += size
        out[name] = list(struct.unpack("<%d%s" % (len(data) // struct.calcsize(kind), kind), data))


def plot(case, seed):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.tri as mtri
    dem_dir = os.path.join(DATA, f"{case}_s{seed}")
    header, grains = dm.read_csv(dm.find(dem_dir, "dem_final.csv"))
    cont = vtu_arrays(os.path.join(CONTINUUM_DATA, case, "final.vtu.gz"))
    fig, axes = plt.subplots(1, 2, figsize=(9, 4.6))
    large = [g for g in grains if g[5] == 0]
    small = [g for g in grains if g[5] == 1]
    ax = axes[0]
    for group, colour in ((small, "#f2c14e"), (large, "#2b4162")):
        # x mirrored: the DEM's x-z plane is seen from -y, where its
        # rotation about y turns the other way than the continuum's x-y
        ax.scatter([-g[0] for g in group], [g[2] for g in group], s=4,
                   c=colour, linewidths=0)
    ax.set_title(f"DEM, seed {seed}: large grains dark (x mirrored)")
    points = cont["Points"]
    x, z = points[0::3], points[1::3]
    connectivity, offsets = cont["connectivity"], cont["offsets"]
    triangles, begin = [], 0
    for end in offsets:
        cell = connectivity[begin:end]
        if len(cell) == 4:
            triangles += [[cell[0], cell[1], cell[2]], [cell[0], cell[2], cell[3]]]
        elif len(cell) == 3:
            triangles.append(cell)
        begin = end
    image = axes[1].tripcolor(mtri.Triangulation(x, z, triangles),
                              cont["phi"], cmap="cividis_r", vmin=0., vmax=1.,
                              shading="gouraud")
    axes[1].set_title("continuum: phi of the large grains")
    fig.colorbar(image, ax=axes[1], fraction=0.046)
    for ax in axes:
        ax.set_aspect("equal")
        ax.set_xlim(-0.037, 0.037)
        ax.set_ylim(-0.037, 0.037)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle(f"{case}: the end of the run (20 s; 8 rpm: 30 s)")
    out = os.path.join(ROOT, "doc", "validation", f"drum_pattern_{case}.png")
    fig.savefig(out, dpi=90, bbox_inches="tight")
    print(out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", default=",".join(CASES))
    parser.add_argument("--seed", default="1")
    args = parser.parse_args()
    for case in args.cases.split(","):
        if os.path.isdir(os.path.join(CONTINUUM_DATA, case)) and \
                os.path.isdir(os.path.join(DATA, f"{case}_s{args.seed}")):
            plot(case, args.seed)


if __name__ == "__main__":
    main()
