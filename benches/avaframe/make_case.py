"""Makes the side-by-side case for runout and AvaFrame's com2AB: a DEM of
5000 x 5000 cells of 5 m (columns of parabolic avalanche slopes, beta 25 to
40 degrees, with valleys across them and noise), 200 path lines of about
4.8 km down them and a split point on each, laid out as AvaFrame wants an
avalanche directory: Inputs/dem.tif, Inputs/LINES/pathAB.shp,
Inputs/POINTS/splitPoint.shp. Fixed seed: the same case everywhere.

Usage: python make_case.py AVALANCHE_DIR   (in a Python with numpy,
rasterio and fiona, as AvaFrame's own environment has)
"""
import math
import pathlib
import sys

import fiona
import numpy as np
import rasterio
from rasterio.transform import from_origin

CELLS, CELL = 5000, 5.0
X0, Y0 = 200_000.0, 400_000.0  # MGI / Austria Lambert, EPSG:31287
COLUMN = 6000.0
PATHS = 200


def main(out):
    rng = np.random.default_rng(20261213)
    ava = pathlib.Path(out)
    (ava / "Inputs" / "LINES").mkdir(parents=True, exist_ok=True)
    (ava / "Inputs" / "POINTS").mkdir(parents=True, exist_ok=True)
    columns = int(CELLS * CELL // COLUMN)
    beta = rng.uniform(25.0, 40.0, columns)
    x_beta = rng.uniform(3300.0, 3800.0, columns)
    valley = rng.uniform(20.0, 60.0, columns)
    u = (np.arange(CELLS) + 0.5) * CELL
    v = (np.arange(CELLS) + 0.5) * CELL
    uu, vv = np.meshgrid(u, v)
    k = np.minimum((uu // COLUMN).astype(int), columns - 1)
    x = uu - k * COLUMN
    t10 = math.tan(math.radians(10))
    b = 2 * np.tan(np.radians(beta[k])) - t10
    a = (b - t10) / (2 * x_beta[k])
    xs = np.minimum(x, b / (2 * a) * 0.98)
    z = 3200 - b * xs + a * xs**2 - 0.02 * (x - xs)
    z += valley[k] * np.cos(2 * np.pi * vv / 900.0) * np.minimum(x / 1500.0, 1.0)
    z += 2.5 * np.sin(uu / 73.0) * np.cos(vv / 61.0)
    profile = {"driver": "GTiff", "height": CELLS, "width": CELLS, "count": 1, "dtype": "float32",
               "crs": "EPSG:31287", "transform": from_origin(X0, Y0, CELL, CELL), "nodata": -9999.0,
               "tiled": True, "blockxsize": 256, "blockysize": 256, "compress": "deflate"}
    with rasterio.open(ava / "Inputs" / "dem.tif", "w", **profile) as dst:
        dst.write(z.astype(np.float32), 1)
    per_column = math.ceil(PATHS / columns)
    lines, points = [], []
    for n in range(PATHS):
        col, j = divmod(n, per_column)
        vy = 250.0 + (CELLS * CELL - 500.0) * (j + 0.5) / per_column
        bend = rng.uniform(-50.0, 50.0)
        pts = [(X0 + col * COLUMN + 100.0 + 4800.0 * t / 12, Y0 - vy - bend * math.sin(math.pi * t / 12))
               for t in range(13)]
        lines.append((f"p{n}", pts))
        ts = (x_beta[col] - 300.0 - 100.0) / 4800.0
        points.append((f"p{n}", (X0 + col * COLUMN + 100.0 + 4800.0 * ts, Y0 - vy - bend * math.sin(math.pi * ts))))
    schema = {"geometry": "LineString", "properties": {"name": "str"}}
    with fiona.open(ava / "Inputs" / "LINES" / "pathAB.shp", "w", "ESRI Shapefile", schema, crs="EPSG:31287") as f:
        for name, pts in lines:
            f.write({"geometry": {"type": "LineString", "coordinates": pts}, "properties": {"name": name}})
    schema = {"geometry": "Point", "properties": {"name": "str"}}
    with fiona.open(ava / "Inputs" / "POINTS" / "splitPoint.shp", "w", "ESRI Shapefile", schema, crs="EPSG:31287") as f:
        for name, p in points:
            f.write({"geometry": {"type": "Point", "coordinates": p}, "properties": {"name": name}})
    print(f"case: {CELLS} x {CELLS} cells of {CELL} m, {PATHS} paths of 4.8 km, {PATHS} split points in {ava}")


if __name__ == "__main__":
    main(sys.argv[1])
