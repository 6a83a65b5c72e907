# Shelf compartments: every pick and place is inside a box open at the front (towards the robot).
# Fast limits. Units: metres, seconds.
name: shelf
limits: {v_max: 0.5, a_max: 1.0, j_max: 5.0}
robot: {base: [0.0, 0.0, 0.0], min_distance: 0.2, max_reach: 1.1}
bounds: {x: [-0.2, 0.9], y: [-0.8, 0.8], z: [0.0, 0.9]}
obstacles:
# upper compartment, left: y 0.20..0.50, z 0.40..0.62, back at x = 0.80, open at x = 0.50
- {shape: box, name: upper_floor, min: [0.50, 0.18, 0.38], max: [0.82, 0.52, 0.40], margin: 0.015}
- {shape: box, name: upper_roof, min: [0.50, 0.18, 0.62], max: [0.82, 0.52, 0.64], margin: 0.015}
- {shape: box, name: upper_back, min: [0.80, 0.18, 0.38], max: [0.82, 0.52, 0.64], margin: 0.015}
- {shape: box, name: upper_left, min: [0.50, 0.50, 0.38], max: [0.82, 0.52, 0.64], margin: 0.015}
- {shape: box, name: upper_right, min: [0.50, 0.18, 0.38], max: [0.82, 0.20, 0.64], margin: 0.015}
# lower compartment, right: y -0.50..-0.20, z 0.10..0.32
- {shape: box, name: lower_floor, min: [0.50, -0.52, 0.08], max: [0.82, -0.18, 0.10], margin: 0.015}
- {shape: box, name: lower_roof, min: [0.50, -0.52, 0.32], max: [0.82, -0.18, 0.34], margin: 0.015}
- {shape: box, name: lower_back, min: [0.80, -0.52, 0.08], max: [0.82, -0.18, 0.34], margin: 0.015}
- {shape: box, name: lower_left, min: [0.50, -0.20, 0.08], max: [0.82, -0.18, 0.34], margin: 0.015}
- {shape: box, name: lower_right, min: [0.50, -0.52, 0.08], max: [0.82, -0.50, 0.34], margin: 0.015}
points:
  upper_pick: [0.70, 0.35, 0.48]
  lower_place: [0.70, -0.35, 0.20]
  home: [0.35, 0.0, 0.45]
sequences:
- name: S
  moves:
  - start: upper_pick
    end: lower_place
    waypoints: [[0.42, 0.35, 0.48], [0.42, -0.35, 0.20]]
  - start: lower_place
    end: home
    waypoints: [[0.42, -0.35, 0.20]]
  - start: home
    end: upper_pick
    waypoints: [[0.42, 0.35, 0.48]]
