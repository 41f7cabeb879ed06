"""Read the VTU files grainflow writes (deal.II, zlib-compressed binary) with
numpy only: points, cells and the point data arrays.

    from grainflow_vtu import read_vtu, read_pvtu
    mesh = read_pvtu("output/flow-00003.pvtu")
    mesh.points   # (n, 3)
    mesh.cells    # list of connectivity arrays, one per cell
    mesh.data["phi"], mesh.data["velocity"]   # (n,) or (n, 3)
"""
import base64
import os
import re
import struct
import zlib

import numpy as np

_TYPES = {"Float32": np.float32, "Float64": np.float64, "Int32": np.int32,
          "Int64": np.int64, "UInt8": np.uint8, "UInt32": np.uint32}


def _decode(text, dtype):
    """One binary DataArray: base64 of the block header, then base64 of the
    zlib-compressed blocks (the VTK 'vtkZLibDataCompressor' layout)."""
    text = text.strip()
    first = base64.b64decode(text[:8])
    n_blocks = struct.unpack("<I", first[:4])[0]
    header_bytes = 4 * (3 + n_blocks)
    header_chars = 4 * ((header_bytes + 2) // 3)
    header = struct.unpack("<%dI" % (3 + n_blocks),
                           base64.b64decode(text[:header_chars])[:header_bytes])
    compressed = base64.b64decode(text[header_chars:])
    raw, offset = b"", 0
    for size in header[3:]:
        raw += zlib.decompress(compressed[offset:offset + size])
        offset += size
    return np.frombuffer(raw, dtype=dtype)


class Mesh:
    def __init__(self, points, cells, data):
        self.points, self.cells, self.data = points, cells, data


def read_vtu(path):
    text = open(path).read()
    arrays = {}
    for attributes, body in re.findall(r"<DataArray([^>]*)>(.*?)</DataArray>", text, re.S):
        kind = re.search(r'type="(\w+)"', attributes).group(1)
        name = re.search(r'Name="(\w+)"', attributes)
        components = re.search(r'NumberOfComponents="(\d+)"', attributes)
        values = _decode(body, _TYPES[kind])
        if components and int(components.group(1)) > 1:
            values = values.reshape(-1, int(components.group(1)))
        arrays[name.group(1) if name else "Points"] = values
    offsets = arrays.pop("offsets")
    connectivity = arrays.pop("connectivity")
    arrays.pop("types")
    starts = np.concatenate(([0], offsets[:-1]))
    cells = [connectivity[a:b] for a, b in zip(starts, offsets)]
    return Mesh(arrays.pop("Points"), cells, arrays)


def read_pvtu(path):
    """All pieces of a parallel file, concatenated (points are not merged)."""
    text = open(path).read()
    folder = os.path.dirname(path)
    pieces = [read_vtu(os.path.join(folder, p))
              for p in re.findall(r'<Piece Source="([^"]+)"', text)]
    points, cells, shift = [], [], 0
    for piece in pieces:
        points.append(piece.points)
        cells += [c + shift for c in piece.cells]
        shift += len(piece.points)
    data = {
k: np.concatenate([p.data[k] for p in pieces]) for k in pieces[0].data}
    return Mesh(np.concatenate(points), cells, data)
