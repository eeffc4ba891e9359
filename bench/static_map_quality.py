#!/usr/bin/env python3
"""How well a site's static map matches the simulator's true structure.

  bench/static_map_quality.py MAP_DIR TRUTH_WALLS_CSV [REFERENCE_MAP_DIR]

MAP_DIR is what `cleanmap export-map` wrote (map.yaml + map.pgm). Prints the occupied and free
cell counts, the share of occupied cells on a true wall or shelf (within 0.25 m of its box), the
share of free cells inside one (more than 0.15 m behind its faces), and, given a reference map
of the same site, the share of the reference's occupied and free cells the map agrees on.
"""
import sys


def read_map(folder):
    meta = {}
    for line in open(f"{folder}/map.yaml"):
        key, _, value = line.partition(":")
        meta[key.strip()] = value.strip()
    resolution = float(meta["resolution"])
    ox, oy = (float(v) for v in meta["origin"].strip("[]").split(",")[:2])
    data = open(f"{folder}/map.pgm", "rb").read()
    fields, offset = [], 0
    while len(fields) < 4:  # P5, width, height, maxval
        end = data.index(b"\n", offset)
        fields += data[offset:end].split()
        offset = end + 1
    width, height = int(fields[1]), int(fields[2])
    cells = {}
    for row in range(height):
        for col in range(width):
            v = data[offset + row * width + col]
            if v == 205:
                continue  # unknown
            # PGM rows run top-down; the map's j grows upwards.
            x = ox + (col + 0.5) * resolution
            y = oy + (height - 1 - row + 0.5) * resolution
            cells[(round(x / resolution - 0.5), round(y / resolution - 0.5))] = (v == 0, x, y)
    return cells


def main():
    cells = read_map(sys.argv[1])
    boxes = []
    for line in open(sys.argv[2]).readlines()[1:]:
        x0, y0, x1, y1 = (float(v) for v in line.split(",")[:4])
        boxes.append((x0, y0, x1, y1))

    def near(x, y):
        return any(x0 - 0.25 < x < x1 + 0.25 and y0 - 0.25 < y < y1 + 0.25 for x0, y0, x1, y1 in boxes)

    def inside(x, y):
        return any(x0 + 0.15 < x < x1 - 0.15 and y0 + 0.15 < y < y1 - 0.15 for x0, y0, x1, y1 in boxes)

    occupied = [c for c in cells.values() if c[0]]
    free = [c for c in cells.values() if not c[0]]
    on = sum(near(x, y) for _, x, y in occupied)
    free_inside = sum(inside(x, y) for _, x, y in free)
    print(f"occupied {len(occupied)} ({100.0 * on / max(1, len(occupied)):.1f} % on structure), "
          f"free {len(free)} ({100.0 * free_inside / max(1, len(free)):.2f} % inside structure)")
    if len(sys.argv) > 3:
        ref = read_map(sys.argv[3])
        ref_occ = [k for k, c in ref.items() if c[0]]
        ref_free = [k for k, c in ref.items() if not c[0]]
        agree_occ = sum(1 for k in ref_occ if k in cells and cells[k][0])
        agree_free = sum(1 for k in ref_free if k in cells and not cells[k][0])
        print(f"agrees with the reference on {100.0 * agree_occ / max(1, len(ref_occ)):.1f} % of its "
              f"{len(ref_occ)} occupied and {100.0 * agree_free / max(1, len(ref_free)):.1f} % of its "
              f"{len(ref_free)} free cells")


main()
