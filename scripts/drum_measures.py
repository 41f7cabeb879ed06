"""What the drum loop (VALIDATION.md C3) compares, read off a stored DEM drum
run (data/drum_loop/CASE_sSEED: dem_grid.csv, dem_drum.csv,
dem_segregation.csv) with the continuum's definitions
(flow/surface_flow_profile.h):

- the dynamic angle: the mean of dem_drum.csv's angle from the averaging
  start;
- the surface speed: the downhill speed 1e-3 R under the surface line at
  stations over the central 80 % of the chord, the steady grid's velocity
  interpolated bilinearly with the cells' solids fractions as weights (the
  volume-weighted velocity; an empty cell has none);
- the layer depth at the middle: the first sign change of the downhill speed
  along the normal through the chord's middle;
- the bed's rotation rate: the rigid rotation fitted to the dense cells
  below z = -0.6 R, as a fraction of the drum's;
- S_f, S_o, t_d, tau_c and the early mean: the fit (4.2) the run wrote
  (the same C++ code as the continuum's, doc/dem.md "One S(t)");
- the mean r^2 of each species about the axis, over the first and the last
  second.
"""
import gzip
import math
import os


def read_csv(path):
    """(header, rows of floats) of a grainflow CSV, gzipped or not."""
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        lines = [l for l in f.read().splitlines() if l and not l.startswith("#")]
    header = lines[0].split(",")
    return header, [[float(v) for v in l.split(",")] for l in lines[1:]]


def columns(path):
    header, rows = read_csv(path)
    return {name: [r[i] for r in rows] for i, name in enumerate(header)}


def find(directory, name):
    for candidate in (name, name + ".gz"):
        path = os.path.join(directory, candidate)
        if os.path.exists(path):
            return path
    raise FileNotFoundError(os.path.join(directory, name))


def prm_value(directory, entry):
    """The value of `set ENTRY = ...` in the run's dem_parameters.prm (the
    last one)."""
    value = None
    for line in open(os.path.join(directory, "dem_parameters.prm")):
        words = line.strip()
        if words.startswith("set " + entry + " ") or words.startswith(
                "set " + entry + "="):
            value = words.split("=", 1)[1].split("#")[0].strip()
    return value


def fit_header(path):
    """The fit (4.2) from the comment line of a dem_segregation.csv."""
    text = open(path).readline()
    out = {}
    for key in ("S_f", "S_o", "t_d", "tau_c"):
        out[key] = float(text.split(key + " = ")[1].split(",")[0].split(" ")[0])
    out["early"] = float(text.split("early mean ")[1].split(",")[0])
    return out


# the times at which S(t) itself is compared (the fit's tau_c trades off
# against t_d and S_o)
S_TIMES = (2., 5., 10.)


def segregation_at(path, times=S_TIMES):
    """S(t) (the first two columns of a segregation CSV) averaged over
    t +- 0.25 s at each of `times`, as S_2s, S_5s, ..."""
    header, rows = read_csv(path)
    out = {}
    for time in times:
        values = [r[1] for r in rows if abs(r[0] - time) <= 0.25]
        out["S_%gs" % time] = sum(values) / len(values) if values \
            else float("nan")
    return out


class Grid:
    """The steady grid of a DEM drum: f and velocity per cell, bilinear
    interpolation weighted by f."""

    def __init__(self, path):
        c = columns(path)
        self.x, self.z, self.f = c["x"], c["z"], c["f"]
        self.ux, self.uz = c["u_x"], c["u_z"]
        xs = sorted(set(self.x))
        self.x0, self.h, self.n = xs[0], xs[1] - xs[0], len(xs)

    def cell(self, i, k):
        return i + self.n * k

    def velocity(self, x, z):
        """f-weighted bilinear velocity at (x, z); None where no cell
        around holds grains."""
        a = (x - self.x0) / self.h
        b = (z - self.x0) / self.h
        i, k = int(math.floor(a)), int(math.floor(b))
        wx, wz = a - i, b - k
        sw = sx = sz = 0.
        for di, dk, w in ((0, 0, (1 - wx) * (1 - wz)), (1, 0, wx * (1 - wz)),
                          (0, 1, (1 - wx) * wz), (1, 1, wx * wz)):
            ii, kk = i + di, k + dk
            if not (0 <= ii < self.n and 0 <= kk < self.n):
                continue
            c = self.cell(ii, kk)
            sw += w * self.f[c]
            sx += w * self.f[c] * self.ux[c]
            sz += w * self.f[c] * self.uz[c]
        if sw <= 0.:
            return None
        return sx / sw, sz / sw


def surface_line(drum, start, rotation):
    """The mean inclination [rad] and offset of the surface line over the
    samples from `start`."""
    turn = -1. if rotation >= 0. else 1.
    t, angle, offset = drum["t"], drum["angle"], drum["surface_offset"]
    pick = [k for k in range(len(t)) if t[k] >= start
            and math.isfinite(angle[k]) and math.isfinite(offset[k])]
    a = sum(turn * angle[k] for k in pick) / len(pick) * math.pi / 180.
    return a, sum(offset[k] for k in pick) / len(pick)


def flow_profile(grid, a, offset, radius, stations=17, span=0.8,
                 depths=80):
    """(along, surface speed, layer depth) at stations as the continuum's
    surface_flow_profile samples them, on the line x . n = offset."""
    t = (math.cos(a), math.sin(a))
    n = (-t[1], t[0])
    # downhill: along the line towards its lower end
    down = t if t[1] < 0. else (-t[0], -t[1])
    half = math.sqrt(max(0., radius * radius - offset * offset))
    margin = 1e-3 * radius
    out = []
    for s in range(stations):
        xi = half * span * (-1. + 2. * s / (stations - 1.))
        top = (offset * n[0] + xi * t[0], offset * n[1] + xi * t[1])
        b = top[0] * n[0] + top[1] * n[1]
        r2 = top[0] ** 2 + top[1] ** 2
        bottom = b + math.sqrt(b * b - r2 + radius * radius) - 2. * margin
        speeds = []
        for k in range(depths):
            d = margin + bottom * k / (depths - 1.)
            u = grid.velocity(top[0] - d * n[0], top[1] - d * n[1])
            speeds.append(None if u is None else u[0] * down[0] + u[1] * down[1])
        first = next((k for k, v in enumerate(speeds) if v is not None), None)
        if first is None:
            continue
        depth = 0.
        if speeds[first] > 0.:
            step = bottom / (depths - 1.)
            for k in range(first + 1, depths):
                if speeds[k] is not None and speeds[k] <= 0.:
                    upper = margin + (k - 1) * step
                    depth = upper + step * speeds[k - 1] / (
                        speeds[k - 1] - speeds[k])
                    break
        out.append((xi, speeds[first], depth))
    return out


def bed_rotation(grid, a, offset, layer, rotation):
    """The rigid rotation rate fitted to the dense cells more than two
    layer depths under the surface line (x . n = offset, n = (-sin a, cos
    a)), over the drum's (u = Omega y x r: u_x = Omega z, u_z = -Omega x).
    Below the middle's layer depth twice over, no cell is in the flowing
    layer, whatever the fill."""
    n = (-math.sin(a), math.cos(a))
    num = den = 0.
    for c in range(len(grid.f)):
        x, z = grid.x[c], grid.z[c]
        if offset - (x * n[0] + z * n[1]) > 2. * layer and grid.f[c] >= 0.45:
            num += z * grid.ux[c] - x * grid.uz[c]
            den += x * x + z * z
    return num / den / rotation if den > 0. else float("nan")


def measure(directory):
    """The C3 quantities of one stored DEM drum run."""
    radius = float(prm_value(directory, "Radius"))
    rpm = float(prm_value(directory, "Rotation rate"))
    start = float(prm_value(directory, "Averaging start"))
    rotation = rpm * 2. * math.pi / 60.
    drum = columns(find(directory, "dem_drum.csv"))
    grid = Grid(find(directory, "dem_grid.csv"))
    a, offset = surface_line(drum, start, rotation)
    profile = flow_profile(grid, a, offset, radius)
    middle = min(profile, key=lambda p: abs(p[0]))
    t = drum["t"]
    angle = [drum["angle"][k] for k in range(len(t)) if t[k] >= start]
    out = {"angle": sum(angle) / len(angle),
           "surface_speed": middle[1],
           "layer_depth": middle[2],
           "surface_profile": profile,
           "bed_rotation": bed_rotation(grid, a, offset, middle[2],
                                        rotation)}
    out.update(fit_header(find(directory, "dem_segregation.csv")))
    out.update(segregation_at(find(directory, "dem_segregation.csv")))
    end = t[-1]
    for s in (0, 1):
        r2 = drum["r2_%d" % s]
        first = [r2[k] for k in range(len(t)) if t[k] <= 1.]
        last = [r2[k] for k in range(len(t)) if t[k] >= end - 1.]
        out["r2_%d_start" % s] = sum(first) / len(first)
        out["r2_%d_end" % s] = sum(last) / len(last)
    return out


if __name__ == "__main__":
    import sys
    for d in sys.argv[1:]:
        m = measure(d)
        print(d)
        for k, v in m.items():
            if k != "surface_profile":
                print(f"  {k} = {v:.4g}")
