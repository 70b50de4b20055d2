# Light on the floor: it brightens from the west wall to the east one (gradient), and a sunlit
# patch with soft edges (a ramp of brightness) lies across the middle of the room. 5 m x 3 m;
# the robot starts at the west end facing east.
name: sunlit_floor
description: a brightness gradient and a soft-edged sunlit patch on the floor
robot: jetbot
start: {x: -1.9, y: 0.0, yaw_deg: 0}
camera: {height_m: 0.10, tilt_deg: 20, hfov_deg: 62}
bounds: [-2.5, -1.5, 2.5, 1.5]
floor: {color: [150, 155, 160], texture: gravel, texture_contrast: 0.08}
lighting:
  gradient: {from: [-2.5, 0.0], to: [2.5, 0.0], gain_from: 0.9, gain_to: 1.1}
  shadows:
    - {polygon: [[-1.0, -1.5], [0.0, -1.5], [0.2, 1.5], [-0.8, 1.5]], gain: 1.35, soft_m: 0.4}
walls:
  - {room: [-2.5, -1.5, 2.5, 1.5], height_m: 0.5, color: [215, 200, 170]}
