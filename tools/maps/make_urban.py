#!/usr/bin/env python3
"""Generates the project's second test town, an urban district in the spirit of the paper's
test site (configs/maps/urban_{right,left}.osm).

Layout (right-hand variant, x east, y north, metres):
  - an arterial, two 3.5 m lanes per direction, y in [-7, 7], x in [-300, 300]: 70 km/h
    west of x = -88, 50 km/h east of it; an on-ramp from the south-west merges into the
    eastbound outer lane at x = -200; a noise wall south of it (x in [-300, -120], y = -12)
  - junction JA (x = -100): side street A joins from the north; the arterial has the right
    of way (right_of_way / yield regulatory element)
  - junction JB (x = 80): street B joins from the north, traffic lights on all approaches
  - narrow two-way streets (3 m lanes, 30 km/h) with parking strips on both sides and
    kerbs: A (x = -100, north to y = 250), D (y = 100, x in [-220, 62]), C (x = -20,
    y in [40, 200]), B (x = 80, from the arterial north into the roundabout)
  - J1 (-100, 100): A x D, no lights or signs (right before left), buildings at all four
    corners close to the road (poor visibility)
  - J2 (-20, 100): C x D, no lights or signs, open corners
  - a one-lane roundabout (centre (80, 100), lane centre radius 16 m) with arms west (D),
    south (B), north and east
  - a bus bay beside street B's northbound lane (y in [35, 55]), a lane change away
  - street lights (light_post) along the arterial
The left-hand variant mirrors x and swaps each lanelet's left/right roles (make_town.py's
Osm class), so traffic keeps to the left. Run: tools/maps/make_urban.py configs/maps
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_town import Osm, line, bezier  # noqa: E402

AL = 3.5   # arterial lane
SL = 3.0   # street lane
E, N, W, S = 0.0, math.pi / 2, math.pi, -math.pi / 2


def build(mirror):
    region = "gb" if mirror else "de"
    origin = (51.51, -0.12) if mirror else (49.01, 8.41)
    m = Osm(mirror, origin, region)

    def conn(l0, r0, h0, l1, r1, h1, tags=None, regs=()):
        lb = m.way(bezier(l0, h0, l1, h1), "virtual")
        rb = m.way(bezier(r0, h0, r1, h1), "virtual")
        return m.lanelet(lb, rb, tags or {}, regs)

    def light(stop_a, stop_b, pole):
        stop = m.way([stop_a, stop_b], "stop_line")
        tl = m.way([pole, (pole[0] + 0.01, pole[1] + 0.01)], "traffic_light", "red_yellow_green", {"height": "3"})
        return m.relation([("way", tl, "refers"), ("way", stop, "ref_line")],
                          {"type": "regulatory_element", "subtype": "traffic_light"})

    def area(poly, subtype, extra=None):
        way = m.way(poly + [poly[0]], None if subtype in ("building", "walkway") else "parking_space")
        tags = {"type": "multipolygon", "subtype": subtype, "location": "urban"}
        tags.update(extra or {})
        return m.relation([("way", way, "outer")], tags)

    def building(x0, y0, x1, y1, h):
        return area([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], "building", {"height": str(h)})

    # ------------------------------------------------------------------ arterial
    ys = [-2 * AL, -AL, 0, AL, 2 * AL]
    kinds = [("road_border", None), ("line_thin", "dashed"), ("line_thin", "solid"), ("line_thin", "dashed"),
             ("road_border", None)]
    segs = [(-300, -200, "70"), (-200, -112, "70"), (-88, 68, "50"), (92, 300, "50")]
    art = {}
    for i, (a, b, v) in enumerate(segs):
        bd = [m.way(line((a, y), (b, y), 6), t, st) for y, (t, st) in zip(ys, kinds)]
        art[(i, "Eo")] = (bd[1], bd[0], v)
        art[(i, "Ei")] = (bd[2], bd[1], v)
        art[(i, "Wi")] = (bd[2], bd[3], v)
        art[(i, "Wo")] = (bd[3], bd[4], v)
    # junction JA right of way: the arterial's approaches and through lanelets have it
    lights_b = {
        "E": light((67, -2 * AL), (67, 0), (67, -2 * AL - 1.5)),
        "W": light((93, 0), (93, 2 * AL), (93, 2 * AL + 1.5)),
        "S": light((77, 16), (80, 16), (76, 16.5)),
    }
    ids = {}
    ja_row = []  # (key) of lanelets with priority at JA
    for (i, k), (l, r, v) in art.items():
        regs = []
        if k.startswith("E") and i == 2:
            regs = [lights_b["E"]]
        if k.startswith("W") and i == 3:
            regs = [lights_b["W"]]
        ids[(i, k)] = m.lanelet(l, r, {"speed_limit": v}, regs)
    # the on-ramp: straight, then an S-curve merging into the eastbound outer lane at x = -200
    ramp_l = m.way(line((-380, -24.5), (-300, -24.5), 4), "road_border")
    ramp_r = m.way(line((-380, -28), (-300, -28), 4), "road_border")
    m.lanelet(ramp_l, ramp_r, {"speed_limit": "50"})
    merge_l = m.way(bezier((-300, -24.5), E, (-200, -AL), E, 16), "line_thin", "solid")
    merge_r = m.way(bezier((-300, -28), E, (-200, -2 * AL), E, 16), "road_border")
    m.lanelet(merge_l, merge_r, {"speed_limit": "50"})
    # noise wall and poles along the arterial
    m.way(line((-300, -12), (-120, -12), 10), "wall", None, {"height": "3"})
    for x in range(-280, 300, 40):
        m.way([(x, 9), (x + 0.01, 9.01)], "light_post")

    # ------------------------------------------------------------------ streets
    def street_ns(x, y0, y1, parking=()):
        """A two-way N-S street, centre x: northbound lane [x, x+SL], southbound [x-SL, x]."""
        kb = [m.way(line((x + SL, y0), (x + SL, y1), 6), "curbstone", "high"),
              m.way(line((x, y0), (x, y1), 6), "line_thin", "dashed"),
              m.way(line((x - SL, y0), (x - SL, y1), 6), "curbstone", "high")]
        nb = m.lanelet(kb[1], kb[0], {"speed_limit": "30"})
        sb = m.lanelet(kb[1], kb[2], {"speed_limit": "30"})
        for (pa, pb) in parking:
            area([(x + SL, pa), (x + SL + 2.5, pa), (x + SL + 2.5, pb), (x + SL, pb)], "parking")
            area([(x - SL - 2.5, pa), (x - SL, pa), (x - SL, pb), (x - SL - 2.5, pb)], "parking")
        return nb, sb

    def street_ew(y, x0, x1, parking=()):
        """A two-way E-W street, centre y: eastbound lane [y-SL, y], westbound [y, y+SL]."""
        kb = [m.way(line((x0, y - SL), (x1, y - SL), 6), "curbstone", "high"),
              m.way(line((x0, y), (x1, y), 6), "line_thin", "dashed"),
              m.way(line((x0, y + SL), (x1, y + SL), 6), "curbstone", "high")]
        eb = m.lanelet(kb[1], kb[0], {"speed_limit": "30"})
        wb = m.lanelet(kb[1], kb[2], {"speed_limit": "30"})
        for (pa, pb) in parking:
            area([(pa, y - SL - 2.5), (pb, y - SL - 2.5), (pb, y - SL), (pa, y - SL)], "parking")
            area([(pa, y + SL), (pb, y + SL), (pb, y + SL + 2.5), (pa, y + SL + 2.5)], "parking")
        return eb, wb

    # street A: JA (y 7..15) -> J1 (y 92..108) -> north
    a_s_nb, a_s_sb = street_ns(-100, 15, 92, parking=[(22, 88)])
    street_ns(-100, 108, 250, parking=[(112, 240)])
    # street D: west arm, J1, east arm to J2, J2, to the roundabout
    street_ew(100, -220, -108, parking=[(-210, -112)])
    street_ew(100, -92, -28, parking=[(-88, -32)])
    street_ew(100, -12, 80 - 16.0 - 4.5 / 2 - 12.0, parking=[(-8, 40)])  # to the roundabout's west arm
    # street C through J2
    street_ns(-20, 40, 92, parking=[(44, 88)])
    street_ns(-20, 108, 200, parking=[(112, 196)])
    # buildings at J1's corners, 1.5 m behind the parking strips (poor visibility)
    for (x0, x1) in ((-135, -107), (-93, -65)):
        for (y0, y1) in ((65, 93), (107, 135)):
            building(x0, y0, x1, y1, 12)
    # a long building block along street A's west side further north (occludes the kerb side)
    building(-135, 145, -107, 235, 15)

    # four-way junction connectors for a junction of two streets at (cx, cy), arms 8 m out
    def junction4(cx, cy, tags=None):
        r = 8
        arms = {  # incoming edge (left point, right point) and heading; outgoing edge
            "S": (((cx, cy - r), (cx + SL, cy - r)), N, ((cx, cy - r), (cx - SL, cy - r))),
            "N": (((cx, cy + r), (cx - SL, cy + r)), S, ((cx, cy + r), (cx + SL, cy + r))),
            "W": (((cx - r, cy), (cx - r, cy - SL)), E, ((cx - r, cy), (cx - r, cy + SL))),
            "E": (((cx + r, cy), (cx + r, cy + SL)), W, ((cx + r, cy), (cx + r, cy - SL))),
        }
        out_heading = {"S": S, "N": N, "W": W, "E": E}
        for a, (inc, h, _) in arms.items():
            for b, (_, _, outg) in arms.items():
                if a == b:
                    continue
                conn(inc[0], inc[1], h, outg[0], outg[1], out_heading[b], tags)

    junction4(-100, 100)
    junction4(-20, 100)

    # ------------------------------------------------------------------ JA: street A meets the arterial (T, priority road)
    # approaches: eastbound from segment 1 (x = -112), westbound from segment 2 (x = -88), A southbound (y = 15)
    e_in_o, e_in_i = ((-112, -AL), (-112, -2 * AL)), ((-112, 0), (-112, -AL))
    e_out_o, e_out_i = ((-88, -AL), (-88, -2 * AL)), ((-88, 0), (-88, -AL))
    w_in_i, w_in_o = ((-88, 0), (-88, AL)), ((-88, AL), (-88, 2 * AL))
    w_out_i, w_out_o = ((-112, 0), (-112, AL)), ((-112, AL), (-112, 2 * AL))
    a_in, a_out = ((-100, 15), (-103, 15)), ((-100, 15), (-97, 15))
    row = m.relation([], {"type": "regulatory_element", "subtype": "right_of_way"})  # members added below
    pri = [conn(*e_in_i, E, *e_out_i, E, {"speed_limit": "70"}), conn(*e_in_o, E, *e_out_o, E, {"speed_limit": "70"}),
           conn(*w_in_i, W, *w_out_i, W, {"speed_limit": "50"}), conn(*w_in_o, W, *w_out_o, W, {"speed_limit": "50"}),
           conn(*e_in_i, E, *a_out, N), conn(*w_in_o, W, *a_out, N)]
    yld = [conn(*a_in, S, *e_out_i, E), conn(*a_in, S, *w_out_o, W)]
    # the element names the lanelets by role; the lanelets refer to it
    rel = m.relations[[r[0] for r in m.relations].index(row)]
    members = rel[1]
    for lid in pri + [ids[(1, "Eo")], ids[(1, "Ei")], ids[(2, "Wi")], ids[(2, "Wo")]]:
        members.append(("relation", lid, "right_of_way"))
    for lid in yld + [a_s_sb]:
        members.append(("relation", lid, "yield"))
    for lid in pri + yld + [ids[(1, "Eo")], ids[(1, "Ei")], ids[(2, "Wi")], ids[(2, "Wo")], a_s_sb]:
        lrel = m.relations[[r[0] for r in m.relations].index(lid)]
        lrel[1].append(("relation", row, "regulatory_element"))

    # ------------------------------------------------------------------ JB: street B meets the arterial (lights)
    e_in_o, e_in_i = ((68, -AL), (68, -2 * AL)), ((68, 0), (68, -AL))
    e_out_o, e_out_i = ((92, -AL), (92, -2 * AL)), ((92, 0), (92, -AL))
    w_in_i, w_in_o = ((92, 0), (92, AL)), ((92, AL), (92, 2 * AL))
    w_out_i, w_out_o = ((68, 0), (68, AL)), ((68, AL), (68, 2 * AL))
    b_in, b_out = ((80, 15), (77, 15)), ((80, 15), (83, 15))
    for c in [(e_in_i, E, e_out_i, E), (e_in_o, E, e_out_o, E), (w_in_i, W, w_out_i, W), (w_in_o, W, w_out_o, W),
              (e_in_i, E, b_out, N), (w_in_o, W, b_out, N)]:
        conn(*c[0], c[1], *c[2], c[3], {"speed_limit": "50"})
    for c in [(b_in, S, e_out_i, E), (b_in, S, w_out_o, W)]:
        conn(*c[0], c[1], *c[2], c[3], {"speed_limit": "30"}, [lights_b["S"]])

    # ------------------------------------------------------------------ street B with the bus bay, up to the roundabout
    cx, cy, rc, rw = 80.0, 100.0, 16.0, 4.5
    r_in, r_out = rc - rw / 2, rc + rw / 2
    arm = 12.0
    yb1 = cy - r_out - arm  # street B's end at the roundabout's south arm
    bx = 80
    kerb_e = [m.way(line((bx + SL, 15), (bx + SL, 35), 3), "curbstone", "high"),
              m.way(line((bx + SL, 35), (bx + SL, 55), 4), "line_thin", "dashed"),
              m.way(line((bx + SL, 55), (bx + SL, yb1), 3), "curbstone", "high")]
    centre = [m.way(line((bx, 15), (bx, 35), 3), "line_thin", "solid"),
              m.way(line((bx, 35), (bx, 55), 4), "line_thin", "solid"),
              m.way(line((bx, 55), (bx, yb1), 3), "line_thin", "solid")]
    kerb_w = m.way(line((bx - SL, 15), (bx - SL, yb1), 6), "curbstone", "high")
    for k in range(3):
        m.lanelet(centre[k], kerb_e[k], {"speed_limit": "30"})  # northbound, three pieces
    # southbound: one lanelet against the west kerb; its centre line is a way of its own (the
    # northbound side is split in three pieces around the bus bay)
    sb_c = m.way(line((bx, 15), (bx, yb1), 6), "line_thin", "solid")
    m.lanelet(sb_c, kerb_w, {"speed_limit": "30"})
    bay_r = m.way([(bx + SL, 35), (bx + SL + 3.0, 38), (bx + SL + 3.0, 52), (bx + SL, 55)], "curbstone", "low")
    m.lanelet(kerb_e[1], bay_r, {"speed_limit": "30", "name": "bus bay"})
    area([(bx + SL + 3.0, 38), (bx + SL + 5.0, 38), (bx + SL + 5.0, 52), (bx + SL + 3.0, 52)], "walkway")

    # ------------------------------------------------------------------ roundabout
    def ring_pt(r, ang):
        return (cx + r * math.cos(ang), cy + r * math.sin(ang))

    d = 0.33  # attach angle offset of entries and exits from each arm's axis
    arm_axes = {"E": 0.0, "N": math.pi / 2, "W": math.pi, "S": 3 * math.pi / 2}
    cuts = sorted([a - d for a in arm_axes.values()] + [a + d for a in arm_axes.values()])
    # ring pieces, counter-clockwise between consecutive attach angles
    for i in range(len(cuts)):
        a0, a1 = cuts[i], cuts[(i + 1) % len(cuts)]
        if a1 <= a0:
            a1 += 2 * math.pi
        n = max(3, int((a1 - a0) / 0.1))
        inner = m.way([ring_pt(r_in, a0 + (a1 - a0) * t / (n - 1)) for t in range(n)], "line_thin", "solid")
        outer = m.way([ring_pt(r_out, a0 + (a1 - a0) * t / (n - 1)) for t in range(n)], "curbstone", "high")
        m.lanelet(inner, outer, {"speed_limit": "30"})  # CCW: the centre is on the left
    m.way([ring_pt(r_in - 1.0, t * 2 * math.pi / 24) for t in range(25)], "curbstone", "high")  # central island kerb
    # arms: the street end (left, right) edges at distance r_out + arm from the centre
    def arm_edges(name):
        ax = arm_axes[name]
        ux, uy = math.cos(ax), math.sin(ax)   # outwards
        px, py = -uy, ux                      # to the left of "outwards"
        c0 = (cx + (r_out + arm) * ux, cy + (r_out + arm) * uy)
        # inbound lane (towards the centre) is on the right of the inbound direction (-u): at +p ... for right-hand traffic
        inbound = ((c0[0], c0[1]), (c0[0] + SL * px, c0[1] + SL * py))
        outbound = ((c0[0], c0[1]), (c0[0] - SL * px, c0[1] - SL * py))
        return ax, inbound, outbound
    for name in ("E", "N", "W", "S"):
        ax, inbound, outbound = arm_edges(name)
        # entry: joins the ring at ax + d (left bound -> inner ring, right -> outer ring)
        conn(inbound[0], inbound[1], ax + math.pi, ring_pt(r_in, ax + d), ring_pt(r_out, ax + d), ax + d + math.pi / 2,
             {"speed_limit": "30"})
        # exit: leaves the ring at ax - d
        conn(ring_pt(r_in, ax - d), ring_pt(r_out, ax - d), ax - d + math.pi / 2, outbound[0], outbound[1], ax,
             {"speed_limit": "30"})
    # the north and east arms' streets
    street_ns(80, cy + r_out + arm, 250)
    street_ew(100, cx + r_out + arm, 250)
    return m


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "configs/maps"
    os.makedirs(out, exist_ok=True)
    build(False).write(os.path.join(out, "urban_right.osm"))
    build(True).write(os.path.join(out, "urban_left.osm"))


if __name__ == "__main__":
    main()
