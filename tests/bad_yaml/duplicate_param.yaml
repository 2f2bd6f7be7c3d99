# expect: 5:40 duplicate key 'points' (first at line 5)
components:
  - name: c
    component: example_line_planner
    params: {points: 60, spacing: 0.5, points: 61}
