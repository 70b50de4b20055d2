# segnet rostest world: a 0.5 m wide warm grey floor strip (the sim's default floor colour) along x, lava on both sides, ending at a
# wall across it at x = 2.0 m. The robot starts 0.1 m from the wall facing it (the camera, 5 cm
# ahead of the robot's centre, sees only wall); backing up 0.6 m shows the strip ahead.
name: segnet_strip_wall
description: floor strip in lava ending at a wall (segnet rostest)
robot: jetbot
start: {x: 1.9, y: 0.0, yaw_deg: 0}
camera: {height_m: 0.10, tilt_deg: 20}
bounds: [-1.0, -1.5, 3.0, 1.5]
floor:
  kind: lava
  color: [40, 70, 210]
  texture: gravel
  texture_contrast: 0.08
  regions:
    - {kind: floor, color: [175, 190, 200], strip: {points: [[-0.8, 0.0], [2.2, 0.0]], width_m: 0.5}}
walls:
  - {from: [2.0, -1.0], to: [2.0, 1.0], height_m: 0.5, color: [215, 200, 170]}
