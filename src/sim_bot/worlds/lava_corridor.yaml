# The Floor Is NOT Lava: a winding strip of floor 0.5 m wide in a room of lava. From the start
# it runs 1.2 m east, bends left to the north-east, then east again and ends (a dead end, lava
# beyond). The robot starts in the strip facing along it.
name: lava_corridor
description: winding floor strip 0.5 m wide in lava, with a dead end
robot: jetbot
start: {x: -1.6, y: -0.6, yaw_deg: 0}
camera: {height_m: 0.10, tilt_deg: 20}
bounds: [-2.2, -1.6, 2.2, 1.6]
floor:
  kind: lava                   # outside every region: lava
  color: [40, 70, 210]
  texture: gravel
  texture_contrast: 0.12
  regions:
    - kind: floor
      color: [175, 190, 200]
      texture: gravel
      texture_contrast: 0.08
      strip: {points: [[-2.0, -0.6], [-0.6, -0.6], [0.4, 0.5], [1.6, 0.5]], corner_radius_m: 0.6, width_m: 0.5}
walls:
  - {room: [-2.2, -1.6, 2.2, 1.6], height_m: 0.4, color: [215, 200, 170]}
