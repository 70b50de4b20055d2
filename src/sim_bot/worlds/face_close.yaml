# A portrait (Grace Hopper, a 0.6 m tall poster standing on the floor) 0.7 m ahead of the robot,
# face at about 0.45 m height. The camera looks 10 degrees up at the face. On
# /sim_bot/start_motion the person steps 0.25 m to the robot's left at 0.2 m/s (1.25 s).
name: face_close
description: a face 0.7 m ahead that steps sideways on start_motion (Look Me In The Eyes)
robot: jetbot
start: {x: 0.0, y: 0.0, yaw_deg: 0}
camera: {height_m: 0.10, tilt_deg: -10}
bounds: [-1.5, -2.0, 3.0, 2.0]
floor: {color: [175, 190, 200], texture: gravel, texture_contrast: 0.08}
walls:
  - {room: [-1.5, -2.0, 3.0, 2.0], height_m: 2.5, color: [215, 200, 170]}
targets:
  - name: person
    kind: person
    photo: grace_hopper
    height_m: 0.6
    x: 0.7
    y: 0.0
    radius_m: 0.15
    motion: {start: manual, speed_mps: 0.2, waypoints: [[0.7, 0.25]]}
