"""The least time any tool needs to read the DEM for the case's profiles:
GDAL decoding, on one thread, each DEM block that a path (with a cell's
margin) crosses, each once. Prints the blocks and the seconds (best of
three), for benches/avaframe_side_by_side.sh.

    python3 benches/avaframe/decode_floor.py CASE/ava
"""
import sys
import time

from osgeo import gdal, ogr

gdal.UseExceptions()
ava = sys.argv[1]
ds = gdal.Open(f"{ava}/Inputs/dem.tif")
band = ds.GetRasterBand(1)
bw, bh = band.GetBlockSize()
gt = ds.GetGeoTransform()
shapes = ogr.Open(f"{ava}/Inputs/LINES/pathAB.shp")
lines = shapes.GetLayer()
blocks = set()
for feature in lines:
    g = feature.GetGeometryRef().Clone()
    g.Segmentize(abs(gt[1]))
    for i in range(g.GetPointCount()):
        col = (g.GetX(i) - gt[0]) / gt[1]
        row = (g.GetY(i) - gt[3]) / gt[5]
        for dc in (-1, 0, 1):
            for dr in (-1, 0, 1):
                c, r = int((col + dc) // bw), int((row + dr) // bh)
                if 0 <= c * bw < ds.RasterXSize and 0 <= r * bh < ds.RasterYSize:
                    blocks.add((c, r))
best = float("inf")
for _ in range(3):
    gdal.SetCacheMax(0)
    # The dataset is kept while its band is read (GDAL's Python bindings
    # free a dataset no name holds).
    fresh = gdal.Open(f"{ava}/Inputs/dem.tif")
    fresh_band = fresh.GetRasterBand(1)
    start = time.perf_counter()
    for c, r in sorted(blocks, key=lambda b: (b[1], b[0])):
        fresh_band.ReadBlock(c, r)
    best = min(best, time.perf_counter() - start)
total = ((ds.RasterXSize + bw - 1) // bw) * ((ds.RasterYSize + bh - 1) // bh)
print(
    f"DEM decode floor: GDAL {gdal.__version__} reads the {len(blocks)} of {total} blocks "
    f"({bw} x {bh}) the paths cross in {best:.2f} s on one thread ({best / 2:.2f} s on 2 cores at best)"
)
