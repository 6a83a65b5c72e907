# A forest of pillars between the pick and the place. Slow, jerk-bound limits. Units: metres, seconds.
name: pillars
limits: {v_max: 0.1, a_max: 0.1, j_max: 0.15}
robot: {base: [0.0, 0.0, 0.0], min_distance: 0.2, max_reach: 1.1}
bounds: {x: [-0.2, 0.9], y: [-0.7, 0.7], z: [0.1, 0.5]}
obstacles:
- {shape: cylinder, name: p1, center: [0.35, -0.25], radius: 0.04, z_min: 0.0, z_max: 0.8, margin: 0.02}
- {shape: cylinder, name: p2, center: [0.45, -0.05], radius: 0.04, z_min: 0.0, z_max: 0.8, margin: 0.02}
- {shape: cylinder, name: p3, center: [0.40, 0.15], radius: 0.04, z_min: 0.0, z_max: 0.8, margin: 0.02}
- {shape: cylinder, name: p4, center: [0.55, 0.10], radius: 0.04, z_min: 0.0, z_max: 0.8, margin: 0.02}
- {shape: cylinder, name: p5, center: [0.60, -0.18], radius: 0.04, z_min: 0.0, z_max: 0.8, margin: 0.02}
- {shape: cylinder, name: p6, center: [0.28, 0.02], radius: 0.04, z_min: 0.0, z_max: 0.8, margin: 0.02}
- {shape: cylinder, name: p7, center: [0.50, 0.30], radius: 0.04, z_min: 0.0, z_max: 0.8, margin: 0.02}
- {shape: cylinder, name: p8, center: [0.72, -0.05], radius: 0.04, z_min: 0.0, z_max: 0.8, margin: 0.02}
- {shape: cylinder, name: p9, center: [0.48, -0.36], radius: 0.04, z_min: 0.0, z_max: 0.8, margin: 0.02}
points:
  pick: [0.20, -0.35, 0.30]
  place: [0.70, 0.30, 0.30]
  side: [0.75, -0.35, 0.30]
sequences:
- name: F
  moves:
  - start: pick
    end: place
    waypoints: [[0.15, 0.10, 0.30], [0.33, 0.25, 0.30], [0.45, 0.22, 0.30]]
  - start: place
    end: side
    waypoints: [[0.62, -0.02, 0.30]]
  - start: side
    end: pick
    waypoints: [[0.48, -0.44, 0.30]]
