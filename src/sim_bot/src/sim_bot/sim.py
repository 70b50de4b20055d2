"""The simulation state and its fixed-step update, without ROS (the node only wires topics).

    sim = Simulation(world, make_model("jetbot"), cmd_timeout_s=0.5)
    sim.set_command(0.3, 0.0, 0.0)      # a /cmd_vel (m/s-ish motor values for the JetBot)
    sim.step(0.01)                      # advance 10 ms of simulated time
    sim.robot_pose                      # (x_m, y_m, yaw_rad) in the world frame

Time is the simulation's own clock (`t_s`, seconds since start or reset). A command older than
cmd_timeout_s counts as zero, a non-finite one is rejected and stops the robot. The robot cannot
drive into walls, boxes or people: a step that would bring its collision circle closer to an
obstacle than robot_radius_m is not taken, and `collision` is set (and counted) instead.
"""
import math

from .kinematics import integrate, normalize_angle
from .world import gesture_width_scale


class Simulation:
    """Robot pose, command, targets' scripted motion and the gesture, advanced by step(dt_s)."""

    def __init__(self, world, model, start_pose=None, cmd_timeout_s=0.5, gesture_period_s=1.0,
                 gesture_count=3, gesture_amplitude=0.6, trail_period_s=0.1):
        self.world = world
        self.model = model
        self.start_pose = tuple(start_pose) if start_pose is not None else world.start_pose
        self.cmd_timeout_s = float(cmd_timeout_s)
        self.gesture_period_s = float(gesture_period_s)
        self.gesture_count = int(gesture_count)
        self.gesture_amplitude = float(gesture_amplitude)
        self.trail_period_s = float(trail_period_s)
        self.rejected_commands = 0
        self.reset()

    # --- control -------------------------------------------------------------------------------
    def reset(self):
        """Robot back to its start pose, targets home, clock and odometry back to zero."""
        self.t_s = 0.0
        self.robot_pose = tuple(self.start_pose)
        self.body_velocity = (0.0, 0.0, 0.0)
        self._cmd = (0.0, 0.0, 0.0)
        self._cmd_t_s = -math.inf
        self.collision = False
        self.collision_count = 0
        self._motion_start_s = {t.name: (0.0 if t.start == "auto" else None)
                                for t in self.world.targets}
        self._gesture = None            # (target name, start time)
        # Trails survive a reset (the plot shows every run), separated by a NaN break.
        nan = float("nan")
        old_trail = getattr(self, "trail", [])
        old_targets = getattr(self, "target_trails", {})
        self.trail = (old_trail + [(nan, nan, nan, nan)] if old_trail else []) + \
            [(0.0,) + self.robot_pose]
        self.target_trails = {
            t.name: (old_targets[t.name] + [(nan, nan)] if t.name in old_targets else []) +
            [(t.x0, t.y0)] for t in self.world.targets}
        self._next_trail_s = self.trail_period_s

    def set_command(self, linear_x, linear_y=0.0, angular_z=0.0):
        """Takes a /cmd_vel; returns False (and stops the robot) when a component is not finite."""
        values = (linear_x, linear_y, angular_z)
        if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in values):
            self.rejected_commands += 1
            self._cmd = (0.0, 0.0, 0.0)
            self._cmd_t_s = self.t_s
            return False
        self._cmd = tuple(float(v) for v in values)
        self._cmd_t_s = self.t_s
        return True

    def active_command(self):
        """The command in force now: zero when it is older than cmd_timeout_s."""
        if self.t_s - self._cmd_t_s > self.cmd_timeout_s:
            return (0.0, 0.0, 0.0)
        return self._cmd

    def start_motion(self):
        """Starts every target whose motion waits for a manual start; returns their names."""
        started = []
        for t in self.world.targets:
            if t.start == "manual" and t.has_motion and self._motion_start_s[t.name] is None:
                self._motion_start_s[t.name] = self.t_s
                started.append(t.name)
        return started

    def gesture(self):
        """The first person target starts the arm gesture; returns its name (None: no person)."""
        for t in self.world.targets:
            if t.kind == "person":
                self._gesture = (t.name, self.t_s)
                return t.name
        return None

    # --- state ---------------------------------------------------------------------------------
    def gesture_time(self, name):
        """Seconds into the gesture of target `name`, or None when it is not gesturing."""
        if self._gesture is None or self._gesture[0] != name:
            return None
        t = self.t_s - self._gesture[1]
        return t if t < self.gesture_count * self.gesture_period_s else None

    def gesture_width_scale(self, name):
        return gesture_width_scale(self.gesture_time(name), self.gesture_period_s,
                                   self.gesture_count, self.gesture_amplitude)

    def target_poses(self):
        """[(target, x_m, y_m, yaw_rad, moving)] in world-file order."""
        out = []
        for t in self.world.targets:
            start = self._motion_start_s[t.name]
            x, y, yaw, moving = t.pose_at(None if start is None else self.t_s - start)
            out.append((t, x, y, yaw, moving))
        return out

    def clearance_m(self, x, y):
        """Free distance (m) from (x, y) to walls, boxes and people's surfaces."""
        d = self.world.distance_to_obstacles(x, y)
        for t, tx, ty, _, _ in self.target_poses():
            d = min(d, math.hypot(x - tx, y - ty) - t.radius_m)
        return d

    def odom_pose(self):
        """Pose (x_m, y_m, yaw_rad) in the odom frame: the start pose is the origin."""
        x0, y0, yaw0 = self.start_pose
        x, y, yaw = self.robot_pose
        c, s = math.cos(yaw0), math.sin(yaw0)
        dx, dy = x - x0, y - y0
        return c * dx + s * dy, -s * dx + c * dy, normalize_angle(yaw - yaw0)

    # --- update --------------------------------------------------------------------------------
    def step(self, dt_s):
        """Advances the simulation by dt_s seconds (robot, clock, trails)."""
        self.t_s += dt_s
        cmd = self.active_command()
        vel = self.model.body_velocity(*cmd)
        new_pose = integrate(self.robot_pose, vel, dt_s)
        radius = self.model.radius_m
        moved = (new_pose[0] != self.robot_pose[0]) or (new_pose[1] != self.robot_pose[1])
        blocked = False
        if moved:
            new_clear = self.clearance_m(new_pose[0], new_pose[1])
            if new_clear < radius:
                old_clear = self.clearance_m(self.robot_pose[0], self.robot_pose[1])
                # Moving away from the obstacle is allowed, so a robot spawned touching one
                # can still back off.
                blocked = new_clear < old_clear
        if blocked:
            if not self.collision:
                self.collision_count += 1
            self.collision = True
            self.body_velocity = (0.0, 0.0, vel[2])
            self.robot_pose = (self.robot_pose[0], self.robot_pose[1], new_pose[2])
        else:
            if moved:
                self.collision = self.clearance_m(new_pose[0], new_pose[1]) < radius
            self.body_velocity = vel
            self.robot_pose = new_pose
        if self.t_s >= self._next_trail_s:
            self._next_trail_s += self.trail_period_s
            self.trail.append((self.t_s,) + self.robot_pose)
            for t, x, y, _, _ in self.target_poses():
                self.target_trails[t.name].append((x, y))

    def state_dict(self, visible=None):
        """Ground truth as the /sim_bot/state JSON object (see the package README)."""
        x, y, yaw = self.robot_pose
        v, vy, wz = self.body_velocity
        targets = []
        for i, (t, tx, ty, tyaw, moving) in enumerate(self.target_poses()):
            targets.append({"name": t.name, "kind": t.kind, "x": tx, "y": ty, "yaw": tyaw,
                            "moving": moving, "visible": bool(visible[i]) if visible else False,
                            "gesture": self.gesture_time(t.name) is not None,
                            "width_scale": self.gesture_width_scale(t.name)})
        return {"t": self.t_s, "world": self.world.name, "robot_model": self.model.name,
                "robot": {"x": x, "y": y, "yaw": yaw, "v": v, "vy": vy, "wz": wz},
                "targets": targets, "collision": self.collision,
                "collision_count": self.collision_count,
                "on_floor": self.world.footprint_on_floor(x, y, yaw),
                "distance_to_line": (self.world.distance_to_line(x, y) if self.world.lines
                                     else None)}
