# An open 6 m x 5 m room with one person (the cameraman photo, a full figure 1.6 m tall) standing
# 2.7 m ahead of the robot and 0.6 m to its left. The camera looks 6 degrees up so that a standing
# person fits in the frame from ~2 m (from a JetBot-height camera the head leaves the frame
# earlier, as on the real robot).
name: room_person
description: open room, one person 2.7 m ahead and 0.6 m to the left (Follow the Leader)
robot: jetbot
start: {x: 0.0, y: 0.0, yaw_deg: 0}
camera: {height_m: 0.10, tilt_deg: -6}
bounds: [-1.0, -2.5, 5.0, 2.5]
floor: {color: [175, 190, 200], texture: gravel, texture_contrast: 0.08}
walls:
  - {room: [-1.0, -2.5, 5.0, 2.5], height_m: 2.5, color: [215, 200, 170]}
targets:
  - {name: person, kind: person, photo: cameraman, height_m: 1.6, x: 2.7, y: 0.6, radius_m: 0.175}
