# A shadow band across the floor (a table or a door frame between the window and the floor):
# 0.4 m deep, 45 % darker, nearly sharp edges. 5 m x 3 m; the robot starts at the west end facing east.
name: shadow_band
description: a dark shadow band across the floor of a room
robot: jetbot
start: {x: -1.9, y: 0.0, yaw_deg: 0}
camera: {height_m: 0.10, tilt_deg: 20, hfov_deg: 62}
bounds: [-2.5, -1.5, 2.5, 1.5]
floor: {color: [150, 155, 160], texture: gravel, texture_contrast: 0.08}
lighting:
  shadows:
    - {polygon: [[-1.1, -1.5], [-0.7, -1.5], [-0.7, 1.5], [-1.1, 1.5]], gain: 0.55, soft_m: 0.03}
walls:
  - {room: [-2.5, -1.5, 2.5, 1.5], height_m: 0.5, color: [215, 200, 170]}
