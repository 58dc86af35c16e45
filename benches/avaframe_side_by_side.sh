#!/usr/bin/env bash
# runout and AvaFrame 2.1's com2AB side by side on AvaFrame's kind of case
# (benches/avaframe/make_case.py: 5000 x 5000 cells of 5 m, 200 paths of
# about 4.8 km, 200 split points, the Austrian regression both sides).
# Installs AvaFrame from PyPI into a virtual environment (VENV, default
# target/avaframe-venv), builds runout, makes the case, runs both and prints
# their times and peak memories.
#
#   bash benches/avaframe_side_by_side.sh
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=$(realpath -m "${VENV:-target/avaframe-venv}")
PYTHON=${PYTHON:-python3}
if [ ! -x "$VENV/bin/python" ]; then
  "$PYTHON" -m venv "$VENV"
fi
"$VENV/bin/pip" install -q avaframe==2.1
cargo build --release -q
CASE=$(realpath -m "${CASE:-target/avaframe-case}")
rm -rf "$CASE"
"$VENV/bin/python" benches/avaframe/make_case.py "$CASE/ava"
# AvaFrame: its whole run (compute, shapefile, plots, report) and its compute alone.
"$VENV/bin/python" benches/avaframe/run_com2ab.py "$CASE/ava" 2>/dev/null | grep "^AvaFrame"
# runout: the whole process, with its default outputs.
/usr/bin/time -f "runout: whole process %e s, peak memory %M KB" \
  target/release/runout run --dem "$CASE/ava/Inputs/dem.tif" \
  --paths "$CASE/ava/Inputs/LINES/pathAB.shp" --split-points "$CASE/ava/Inputs/POINTS/splitPoint.shp" \
  --model ab-austria --out "$CASE/runout-out" 2>&1 >/dev/null | grep "^runout:"
# runout: the whole process with the tables only, against AvaFrame's compute alone.
/usr/bin/time -f "runout, --outputs paths.csv,runout.csv: whole process %e s, peak memory %M KB" \
  target/release/runout run --dem "$CASE/ava/Inputs/dem.tif" \
  --paths "$CASE/ava/Inputs/LINES/pathAB.shp" --split-points "$CASE/ava/Inputs/POINTS/splitPoint.shp" \
  --model ab-austria --outputs paths.csv,runout.csv --out "$CASE/runout-tables" 2>&1 >/dev/null | grep "^runout"
# The floor under any tool's profiles: GDAL decoding the DEM blocks the
# paths cross, each once (needs GDAL's Python bindings, Debian's python3-gdal).
if /usr/bin/python3 -c "import osgeo" 2>/dev/null; then
  /usr/bin/python3 benches/avaframe/decode_floor.py "$CASE/ava"
fi
echo "machine: $(nproc) cores"
