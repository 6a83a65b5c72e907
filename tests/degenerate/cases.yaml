# Degenerate geometry and limits: each case ends in a clear result or a clear error.
# A case runs `profile` on `path` (CSV text; optional `limits` YAML mapping, `through`) or
# `optimize` on the small base cell of test_degenerate.py with `points` and `moves` changed.
# expect: exit code, and optionally a message fragment (exit 2), a duration [s] within
# `tol` [s], or a property of the result (`stops_inside`: the profile comes to rest inside the path).

- name: zero-length move
  points: {p: [0.5, 0.3, 0.3]}
  moves: [{start: p, end: p}]
  expect: {exit: 2, message: "a move spans at least 0.001 m"}

- name: 10 nm move (refused, not optimised into nonsense)
  points: {p: [0.5, 0.3, 0.3], q: [0.50000001, 0.3, 0.3]}
  moves: [{start: p, end: q}]
  expect: {exit: 2, message: "a move spans at least 0.001 m"}

- name: 1 mm move (rest to rest, no limit reached - T = (32 L / j_max)^(1/3) rounded up to periods)
  points: {p: [0.5, 0.3, 0.3], q: [0.501, 0.3, 0.3]}
  moves: [{start: p, end: q}]
  expect: {exit: 0, duration_s: 0.598, tol: 0.0011}

- name: 0.1 mm straight path through profile
  path: "x,y,z\n0,0,0\n0.0001,0,0\n"
  through: true
  expect: {exit: 0, duration_s: 0.278, tol: 0.0011}

- name: collinear, unevenly spaced control points give the straight-line time
  path: "x,y,z\n0,0,0\n0.01,0,0\n0.3,0,0\n0.4601,0,0\n"
  expect: {exit: 0, duration_s: 6.268, tol: 0.0011}

- name: coincident consecutive control points
  path: "x,y,z\n0,0,0\n0.1,0,0\n0.1,0,0\n0.2,0.1,0\n"
  expect: {exit: 2, message: "coincide"}

- name: a cusp (the control polygon doubles back) - the tool stops at the cusp
  path: "x,y,z\n0,0,0\n0.1,0,0\n0.0,0,0\n0.1,0.0001,0\n"
  expect: {exit: 0, stops_inside: true}

- name: goal exactly on the safety area's boundary (clearance = margin)
  points: {p: [0.5, 0.3, 0.3], q: [0.5, 0.1, 0.3]}
  moves: [{start: p, end: q}]
  expect: {exit: 0}

- name: goal 1 micrometre inside the safety area's margin
  points: {p: [0.5, 0.3, 0.3], q: [0.5, 0.099999, 0.3]}
  moves: [{start: p, end: q}]
  expect: {exit: 2, message: "inside safety area 'coworker'"}

- name: very tight limits (1 mm/s, 1 mm/s^2, 1 mm/s^3)
  path: "x,y,z\n0,0,0\n0.01,0,0\n"
  through: true
  limits: {v_max: 0.001, a_max: 0.001, j_max: 0.001}
  expect: {exit: 0, duration_s: 12.0, tol: 0.0011}  # 1 s jerk up + 1 s down to v_max (1 mm each way), 8 mm cruise

- name: limits below the accepted range
  path: "x,y,z\n0,0,0\n0.01,0,0\n"
  through: true
  limits: {v_max: 1.0e-9}
  expect: {exit: 2, message: "v_max"}

- name: very loose limits (100 m/s, 1e4 m/s^2, 1e7 m/s^3)
  path: "x,y,z\n0,0,0\n0.1,0.05,0\n0.2,0,0.05\n0.3,0.05,0\n"
  limits: {v_max: 100.0, a_max: 10000.0, j_max: 10000000.0}
  expect: {exit: 0}

- name: limits above the accepted range
  path: "x,y,z\n0,0,0\n0.01,0,0\n"
  through: true
  limits: {j_max: 1.0e+12}
  expect: {exit: 2, message: "j_max"}
