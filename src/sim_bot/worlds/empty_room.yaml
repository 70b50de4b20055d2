# An empty 5 m x 4 m room with walls; the robot starts in the middle facing east.
name: empty_room
description: empty room with four walls
robot: jetbot
start: {x: 0.0, y: 0.0, yaw_deg: 0}
camera: {height_m: 0.10, tilt_deg: 10}
bounds: [-2.5, -2.0, 2.5, 2.0]
floor: {color: [175, 190, 200], texture: gravel, texture_contrast: 0.08}
walls:
  - {room: [-2.5, -2.0, 2.5, 2.0], height_m: 0.6, color: [215, 200, 170]}
