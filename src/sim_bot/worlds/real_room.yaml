# Every hard case of a real room at once, for The Floor Is NOT Lava: off-white walls close to the
# grey floor's tone, a strip of blue tape across the floor, a shadow band, a soft-edged sunlit
# patch and light falling off from the west (window) side to the east wall. 5 m x 3 m; the robot starts at the west end
# facing the east wall and must cross all of them and stop before the wall.
name: real_room
description: floor-toned walls, tape, a shadow band and a sunlit patch in one room
robot: jetbot
start: {x: -2.0, y: 0.0, yaw_deg: 0}
camera: {height_m: 0.10, tilt_deg: 20, hfov_deg: 62}
bounds: [-2.5, -1.5, 2.5, 1.5]
floor: {color: [150, 155, 160], texture: gravel, texture_contrast: 0.08}
lines:
  - {points: [[-1.4, -1.5], [-1.4, 1.5]], width_m: 0.05, color: [160, 90, 30]}
lighting:
  gradient: {from: [-2.5, 0.0], to: [2.5, 0.0], gain_from: 1.1, gain_to: 0.9}
  shadows:
    - {polygon: [[-0.9, -1.5], [-0.5, -1.5], [-0.5, 1.5], [-0.9, 1.5]], gain: 0.55, soft_m: 0.03}
    - {polygon: [[0.2, -1.5], [1.0, -1.5], [1.2, 1.5], [0.4, 1.5]], gain: 1.35, soft_m: 0.4}
walls:
  - {room: [-2.5, -1.5, 2.5, 1.5], height_m: 0.5, color: [180, 185, 190]}
