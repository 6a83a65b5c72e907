# A narrow slot with a right-angle turn: 10 cm wide, 7 cm free with the margins. Fast limits.
# Units: metres, seconds.
name: narrow_slot
limits: {v_max: 0.5, a_max: 1.0, j_max: 5.0}
robot: {base: [0.0, 0.0, 0.0], min_distance: 0.2, max_reach: 1.1}
bounds: {x: [-0.2, 0.95], y: [-0.7, 0.7], z: [0.1, 0.5]}
obstacles:
- {shape: box, name: outer_wall, min: [0.30, -0.35, 0.0], max: [0.70, -0.25, 0.6], margin: 0.015}
- {shape: box, name: inner_block, min: [0.30, -0.15, 0.0], max: [0.55, 0.30, 0.6], margin: 0.015}
- {shape: box, name: end_wall, min: [0.65, -0.35, 0.0], max: [0.75, 0.30, 0.6], margin: 0.015}
points:
  pick: [0.20, -0.20, 0.30]
  place: [0.60, 0.40, 0.30]
sequences:
- name: N
  moves:
  - start: pick
    end: place
    waypoints: [[0.60, -0.20, 0.30]]
  - start: place
    end: pick
    waypoints: [[0.60, -0.20, 0.30]]
