# A classroom-like room: grey floor and off-white walls of almost the floor's tone (to colour
# alone the far wall looks like more floor). 5 m x 3 m; the robot starts at the west end facing
# the east wall 4.2 m away.
name: floor_toned_room
description: grey floor, off-white walls close to the floor's tone
robot: jetbot
start: {x: -1.9, y: 0.0, yaw_deg: 0}
camera: {height_m: 0.10, tilt_deg: 20, hfov_deg: 62}
bounds: [-2.5, -1.5, 2.5, 1.5]
floor: {color: [150, 155, 160], texture: gravel, texture_contrast: 0.08}
walls:
  - {room: [-2.5, -1.5, 2.5, 1.5], height_m: 0.5, color: [180, 185, 190]}
