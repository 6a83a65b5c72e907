# A partition wall with one window; past it, a bin stands on the straight line to the place point.
# Slow, jerk-bound limits as in the paper. Units: metres, seconds.
name: window_wall
limits: {v_max: 0.1, a_max: 0.1, j_max: 0.15}
robot: {base: [0.0, 0.0, 0.0], min_distance: 0.2, max_reach: 1.1}
bounds: {x: [-0.2, 0.9], y: [-0.7, 0.7], z: [0.0, 0.9]}
obstacles:
# the wall at x = 0.30..0.33 with a window y 0.10..0.30, z 0.35..0.55
- {shape: box, name: wall_left, min: [0.30, -0.7, 0.0], max: [0.33, 0.10, 0.9], margin: 0.02}
- {shape: box, name: wall_right, min: [0.30, 0.30, 0.0], max: [0.33, 0.7, 0.9], margin: 0.02}
- {shape: box, name: wall_below, min: [0.30, 0.10, 0.0], max: [0.33, 0.30, 0.35], margin: 0.02}
- {shape: box, name: wall_above, min: [0.30, 0.10, 0.55], max: [0.33, 0.30, 0.9], margin: 0.02}
- {shape: box, name: bin, min: [0.50, -0.05, 0.0], max: [0.62, 0.10, 0.45], margin: 0.02}
points:
  pick: [0.05, -0.35, 0.40]
  place: [0.72, -0.15, 0.30]
  drop: [0.75, 0.40, 0.35]
sequences:
- name: W
  moves:
  - start: pick
    end: place
    waypoints: [[0.20, 0.20, 0.45], [0.45, 0.20, 0.45], [0.68, 0.15, 0.50]]
  - start: place
    end: drop
  - start: drop
    end: pick
    waypoints: [[0.45, 0.20, 0.45], [0.20, 0.20, 0.45]]
