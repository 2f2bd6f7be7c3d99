#!/usr/bin/env python3
"""Generates the project's test town as Lanelet2 OSM maps (configs/maps/town_{right,left}.osm).

Layout (right-hand variant, x east, y north, metres):
  - an east-west avenue, two lanes per direction (dashed between them, solid centre line)
  - a north-south street, one lane per direction, crossing the avenue at a four-way
    intersection with traffic lights and stop lines on every approach
  - a crosswalk on the north arm; the north arm continues into a 90 degree curve (R 40 m)
  - a parking area along the south arm (the parked-car street), 30 km/h speed limit sign
  - a one-way street leaving the avenue to the north at x = -130
The left-hand variant mirrors x and swaps each lanelet's left/right roles, so traffic keeps
to the left; it carries GB coordinates. Nodes have local_x / local_y (exact geometry) and
lat / lon (equirectangular around the origin). Run: tools/maps/make_town.py configs/maps
"""
import math
import os
import sys

LANE = 3.5


class Osm:
    def __init__(self, mirror, origin, region):
        self.mirror = mirror
        self.origin = origin
        self.region = region
        self.nodes = {}  # rounded (x, y) -> id
        self.node_list = []
        self.ways = []
        self.relations = []
        self.next_way = 10000
        self.next_rel = 100000

    def node(self, x, y):
        key = (round(x, 3), round(y, 3))
        if key not in self.nodes:
            self.nodes[key] = len(self.node_list) + 1
            self.node_list.append(key)
        return self.nodes[key]

    def way(self, pts, typ, subtype=None, extra=None):
        wid = self.next_way
        self.next_way += 1
        tags = {"type": typ} if typ else {}
        if subtype:
            tags["subtype"] = subtype
        tags.update(extra or {})
        self.ways.append((wid, [self.node(x, y) for x, y in pts], tags))
        return wid

    def relation(self, members, tags):
        rid = self.next_rel
        self.next_rel += 1
        self.relations.append((rid, members, tags))
        return rid

    def lanelet(self, left, right, tags=None, regs=()):
        t = {"type": "lanelet", "subtype": "road", "location": "urban", "region": self.region, "one_way": "yes"}
        t.update(tags or {})
        if self.mirror:  # mirrored geometry: swap the roles so traffic keeps to the left
            left, right = right, left
        members = [("way", left, "left"), ("way", right, "right")] + [("relation", r, "regulatory_element") for r in regs]
        return self.relation(members, t)

    def write(self, path):
        lat0, lon0 = self.origin
        with open(path, "w") as f:
            f.write("<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6' generator='onestack make_town.py'>\n")
            for i, (x, y) in enumerate(self.node_list, start=1):
                if self.mirror:
                    x = -x
                lat = lat0 + y / 111320.0
                lon = lon0 + x / (111320.0 * math.cos(math.radians(lat0)))
                f.write(f"  <node id='{i}' lat='{lat:.9f}' lon='{lon:.9f}'>\n"
                        f"    <tag k='local_x' v='{x:.3f}' />\n    <tag k='local_y' v='{y:.3f}' />\n    <tag k='ele' v='0' />\n  </node>\n")
            for wid, nds, tags in self.ways:
                f.write(f"  <way id='{wid}'>\n")
                for n in nds:
                    f.write(f"    <nd ref='{n}' />\n")
                for k, v in tags.items():
                    f.write(f"    <tag k='{k}' v='{v}' />\n")
                f.write("  </way>\n")
            for rid, members, tags in self.relations:
                f.write(f"  <relation id='{rid}'>\n")
                for typ, ref, role in members:
                    f.write(f"    <member type='{typ}' ref='{ref}' role='{role}' />\n")
                for k, v in tags.items():
                    f.write(f"    <tag k='{k}' v='{v}' />\n")
                f.write("  </relation>\n")
            f.write("</osm>\n")


def line(a, b, n=2):
    return [(a[0] + (b[0] - a[0]) * t / (n - 1), a[1] + (b[1] - a[1]) * t / (n - 1)) for t in range(n)]


def bezier(p0, h0, p3, h1, n=12):
    chord = math.dist(p0, p3)
    k = chord * 0.4
    p1 = (p0[0] + k * math.cos(h0), p0[1] + k * math.sin(h0))
    p2 = (p3[0] - k * math.cos(h1), p3[1] - k * math.sin(h1))
    out = []
    for i in range(n):
        t = i / (n - 1)
        u = 1 - t
        out.append((u ** 3 * p0[0] + 3 * u * u * t * p1[0] + 3 * u * t * t * p2[0] + t ** 3 * p3[0],
                    u ** 3 * p0[1] + 3 * u * u * t * p1[1] + 3 * u * t * t * p2[1] + t ** 3 * p3[1]))
    return out


def build(mirror):
    region = "gb" if mirror else "de"
    origin = (51.5074, -0.1278) if mirror else (49.0, 8.4)
    m = Osm(mirror, origin, region)
    lights = {}

    def light(stop_a, stop_b, pole):
        stop = m.way([stop_a, stop_b], "stop_line")
        tl = m.way([pole, (pole[0] + 0.01, pole[1] + 0.01)], "traffic_light", "red_yellow_green", {"height": "3"})
        return m.relation([("way", tl, "refers"), ("way", stop, "ref_line")],
                          {"type": "regulatory_element", "subtype": "traffic_light"})

    # ---- avenue (east-west), x in [-250, -15] and [15, 250], split at x = -120 (west) and 120 (east)
    xs_west = [-250, -120, -15]
    xs_east = [15, 120, 250]
    ys = [-2 * LANE, -LANE, 0, LANE, 2 * LANE]
    kinds = [("road_border", None), ("line_thin", "dashed"), ("line_thin", "solid"), ("line_thin", "dashed"),
             ("road_border", None)]
    av = {}  # (segment, lane k) -> lanelet id; lanes 0,1 eastbound (outer, inner), 2,3 westbound (inner, outer)
    for side, xs in (("w", xs_west), ("e", xs_east)):
        for s in range(len(xs) - 1):
            a, b = xs[s], xs[s + 1]
            bounds = [m.way(line((a, y), (b, y), 6), t, st) for y, (t, st) in zip(ys, kinds)]
            seg = f"{side}{s}"
            av[(seg, 0)] = ("E", bounds[1], bounds[0])  # eastbound outer: left y=-3.5, right y=-7
            av[(seg, 1)] = ("E", bounds[2], bounds[1])
            av[(seg, 2)] = ("W", bounds[2], bounds[3])  # westbound: left is south
            av[(seg, 3)] = ("W", bounds[3], bounds[4])
    regs = {}
    regs["E"] = light((-16, -2 * LANE), (-16, 0), (-16, -2 * LANE - 1.5))  # eastbound approach (west arm)
    regs["W"] = light((16, 0), (16, 2 * LANE), (16, 2 * LANE + 1.5))
    av_ids = {}
    for key, (direction, left, right) in av.items():
        approach = (direction == "E" and key[0] == "w1") or (direction == "W" and key[0] == "e0")
        av_ids[key] = m.lanelet(left, right, {"speed_limit": "50"}, [regs[direction]] if approach else [])

    # ---- north-south street: south arm y in [-250, -15], north arm y in [15, 80] + curve + east leg
    ns_kinds = [("road_border", None), ("line_thin", "solid"), ("road_border", None)]
    xs_ns = [LANE, 0, -LANE]  # northbound lane x in [0, 3.5] (its right is +x)
    sign30 = m.way([(-LANE - 1.5, -30), (-LANE - 1.5, -30.01)], "traffic_sign", "de274-30")
    speed30 = m.relation([("way", sign30, "refers")], {"type": "regulatory_element", "subtype": "speed_limit"})
    south = [m.way(line((x, -250), (x, -15), 8), t, st) for x, (t, st) in zip(xs_ns, ns_kinds)]
    regs["N"] = light((0, -16), (LANE, -16), (LANE + 1.5, -16))
    regs["S"] = light((-LANE, 16), (0, 16), (-LANE - 1.5, 16))
    ns = {}
    ns["s_nb"] = m.lanelet(south[1], south[0], {"speed_limit": "30"}, [regs["N"], speed30])  # northbound
    ns["s_sb"] = m.lanelet(south[1], south[2], {"speed_limit": "30"}, [speed30])             # southbound
    north = [m.way(line((x, 15), (x, 80), 8), t, st) for x, (t, st) in zip(xs_ns, ns_kinds)]
    ns["n_nb"] = m.lanelet(north[1], north[0])
    ns["n_sb"] = m.lanelet(north[1], north[2], None, [regs["S"]])
    # curve: centre (40, 80), from heading north to heading east, radius 40 -/+ offsets
    def arc(r, n=16):
        return [(40 - r * math.cos(t * math.pi / 2 / (n - 1)), 80 + r * math.sin(t * math.pi / 2 / (n - 1))) for t in range(n)]
    curve = [m.way(arc(40 - x), t, st) for x, (t, st) in zip(xs_ns, ns_kinds)]
    ns["c_nb"] = m.lanelet(curve[1], curve[0])
    ns["c_sb"] = m.lanelet(curve[1], curve[2])
    ys_leg = [120 - LANE, 120, 120 + LANE]  # after the curve the road heads east; northbound -> eastbound
    leg = [m.way(line((40, y), (250, y), 8), t, st) for y, (t, st) in zip(ys_leg, ns_kinds)]
    ns["l_nb"] = m.lanelet(leg[1], leg[0])
    ns["l_sb"] = m.lanelet(leg[1], leg[2])

    # ---- crosswalk over the north arm
    cw_left = m.way(line((-LANE - 2, 26), (LANE + 2, 26)), "pedestrian_marking")
    cw_right = m.way(line((-LANE - 2, 22), (LANE + 2, 22)), "pedestrian_marking")
    m.lanelet(cw_left, cw_right, {"subtype": "crosswalk", "one_way": "no", "speed_limit": "5"})

    # ---- parking area along the south arm (west side, beside the southbound lane)
    p = [(-LANE, -200), (-LANE, -40), (-LANE - 2.5, -40), (-LANE - 2.5, -200)]
    pw = m.way(p + [p[0]], "parking_space")
    m.relation([("way", pw, "outer")], {"type": "multipolygon", "subtype": "parking", "location": "urban"})

    # ---- intersection: connectors with virtual bounds
    E, N, W, S = 0.0, math.pi / 2, math.pi, -math.pi / 2
    def conn(l0, r0, h0, l1, r1, h1, regs_=()):
        lb = m.way(bezier(l0, h0, l1, h1), "virtual")
        rb = m.way(bezier(r0, h0, r1, h1), "virtual")
        return m.lanelet(lb, rb, {"turn_direction": "straight"}, regs_)
    # edges (left point, right point) in driving direction
    e_in_outer = ((-15, -LANE), (-15, -2 * LANE)); e_in_inner = ((-15, 0), (-15, -LANE))
    e_out_outer = ((15, -LANE), (15, -2 * LANE)); e_out_inner = ((15, 0), (15, -LANE))
    w_in_inner = ((15, 0), (15, LANE)); w_in_outer = ((15, LANE), (15, 2 * LANE))
    w_out_inner = ((-15, 0), (-15, LANE)); w_out_outer = ((-15, LANE), (-15, 2 * LANE))
    n_in = ((0, -15), (LANE, -15)); n_out = ((0, 15), (LANE, 15))
    s_in = ((0, 15), (-LANE, 15)); s_out = ((0, -15), (-LANE, -15))
    conn(e_in_inner[0], e_in_inner[1], E, e_out_inner[0], e_out_inner[1], E)
    conn(e_in_outer[0], e_in_outer[1], E, e_out_outer[0], e_out_outer[1], E)
    conn(e_in_inner[0], e_in_inner[1], E, n_out[0], n_out[1], N)        # left turn to the north arm
    conn(e_in_outer[0], e_in_outer[1], E, s_out[0], s_out[1], S)        # right turn to the south arm
    conn(w_in_inner[0], w_in_inner[1], W, w_out_inner[0], w_out_inner[1], W)
    conn(w_in_outer[0], w_in_outer[1], W, w_out_outer[0], w_out_outer[1], W)
    conn(w_in_inner[0], w_in_inner[1], W, s_out[0], s_out[1], S)        # left turn to the south arm
    conn(w_in_outer[0], w_in_outer[1], W, n_out[0], n_out[1], N)        # right turn to the north arm
    conn(n_in[0], n_in[1], N, n_out[0], n_out[1], N)
    conn(n_in[0], n_in[1], N, w_out_inner[0], w_out_inner[1], W)        # left turn west
    conn(n_in[0], n_in[1], N, e_out_outer[0], e_out_outer[1], E)        # right turn east
    conn(s_in[0], s_in[1], S, s_out[0], s_out[1], S)
    conn(s_in[0], s_in[1], S, e_out_inner[0], e_out_inner[1], E)        # left turn east
    conn(s_in[0], s_in[1], S, w_out_outer[0], w_out_outer[1], W)        # right turn west

    # ---- one-way street north at x = -130, from the westbound outer lane (x = -120)
    ow_l, ow_r = -130 - LANE / 2, -130 + LANE / 2
    turn_l = m.way(bezier((-120, LANE), W, (ow_l, 19), N), "virtual")
    turn_r = m.way(bezier((-120, 2 * LANE), W, (ow_r, 19), N), "virtual")
    m.lanelet(turn_l, turn_r)
    b_l = m.way(line((ow_l, 19), (ow_l, 150), 6), "road_border")
    b_r = m.way(line((ow_r, 19), (ow_r, 150), 6), "road_border")
    m.lanelet(b_l, b_r, {"one_way": "yes", "speed_limit": "30"})
    return m


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "configs/maps"
    os.makedirs(out, exist_ok=True)
    build(False).write(os.path.join(out, "town_right.osm"))
    build(True).write(os.path.join(out, "town_left.osm"))


if __name__ == "__main__":
    main()
