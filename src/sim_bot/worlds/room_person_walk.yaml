# room_person, and on /sim_bot/start_motion the person walks 1.6 m to the robot's right and then
# 1.0 m further away at 0.4 m/s (about 4.7 s), then stands.
name: room_person_walk
description: open room, one person who walks a path on start_motion
robot: jetbot
start: {x: 0.0, y: 0.0, yaw_deg: 0}
camera: {height_m: 0.10, tilt_deg: -6}
bounds: [-1.0, -2.5, 5.0, 2.5]
floor: {color: [175, 190, 200], texture: gravel, texture_contrast: 0.08}
walls:
  - {room: [-1.0, -2.5, 5.0, 2.5], height_m: 2.5, color: [215, 200, 170]}
targets:
  - name: person
    kind: person
    photo: cameraman
    height_m: 1.6
    x: 2.7
    y: 0.6
    radius_m: 0.175
    motion: {start: manual, speed_mps: 0.4, waypoints: [[2.7, -1.0], [3.7, -1.0]]}
