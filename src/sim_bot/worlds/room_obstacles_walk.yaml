# Follow-me with LiDAR (ROSMASTER X3, mecanum): a 7 m x 5 m room, two boxes 1.5 m ahead (one on
# each side of the way), and a person 2.6 m ahead. On /sim_bot/start_motion the person walks past
# the boxes: 1.2 m to the left, then across to the right and back to the middle at 0.4 m/s.
# The X3's camera sits higher (0.25 m) and looks level.
name: room_obstacles_walk
description: mecanum robot, two box obstacles, a person walking past them on start_motion
robot: mecanum
start: {x: 0.0, y: 0.0, yaw_deg: 0}
camera: {height_m: 0.25, tilt_deg: 0, forward_m: 0.10}
bounds: [-1.5, -2.5, 5.5, 2.5]
floor: {color: [175, 190, 200], texture: gravel, texture_contrast: 0.08}
walls:
  - {room: [-1.5, -2.5, 5.5, 2.5], height_m: 2.5, color: [215, 200, 170]}
boxes:
  - {center: [1.5, 0.65], size: [0.4, 0.4], height_m: 0.45, color: [70, 140, 60]}
  - {center: [1.5, -0.75], size: [0.5, 0.3], height_m: 0.35, color: [150, 90, 60]}
targets:
  - name: person
    kind: person
    photo: cameraman
    height_m: 1.7
    x: 2.6
    y: 0.0
    radius_m: 0.175
    motion: {start: manual, speed_mps: 0.4, waypoints: [[2.6, 1.2], [3.0, -1.2], [3.0, 0.0]]}
