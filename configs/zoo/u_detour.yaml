# The place point sits inside a U open at the back: every route detours around it. The walls stand
# above the search space. Units: metres, seconds.
name: u_detour
limits: {v_max: 0.2, a_max: 0.2, j_max: 0.5}
robot: {base: [0.0, 0.0, 0.0], min_distance: 0.2, max_reach: 1.1}
bounds: {x: [-0.2, 0.95], y: [-0.7, 0.7], z: [0.05, 0.6]}
obstacles:
- {shape: box, name: u_front, min: [0.45, -0.23, 0.0], max: [0.48, 0.23, 0.7], margin: 0.02}
- {shape: box, name: u_left, min: [0.45, 0.20, 0.0], max: [0.78, 0.23, 0.7], margin: 0.02}
- {shape: box, name: u_right, min: [0.45, -0.23, 0.0], max: [0.78, -0.20, 0.7], margin: 0.02}
points:
  pick: [0.22, 0.0, 0.30]
  place: [0.62, 0.0, 0.30]
  out: [0.30, -0.45, 0.30]
sequences:
- name: U
  moves:
  - start: pick
    end: place
    waypoints: [[0.30, 0.36, 0.30], [0.88, 0.36, 0.30], [0.88, 0.0, 0.30]]
  - start: place
    end: out
    waypoints: [[0.88, 0.0, 0.30], [0.88, -0.36, 0.30]]
