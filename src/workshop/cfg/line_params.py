"""The line follower's tunables, declared once for both line nodes' .cfg files.

Each line: name, type, level (0: acts on the next frame), "[unit] meaning", default, min, max.
"""
from dynamic_reconfigure.parameter_generator_catkin import double_t, int_t


def add_line_params(gen):
    gen.add("kp", double_t, 0, "[per px] angular.z = -kp * (cx - W/2)", 0.001, 0.0, 0.02)
    gen.add("damping", double_t, 0, "[0..1] low-pass weight of the new command (1 = no filtering)", 1.0, 0.001, 1.0)
    gen.add("linear_speed", double_t, 0, "[motor units] forward command while the line is in view", 0.15, -1.0, 1.0)
    gen.add("max_angular_z", double_t, 0, "[motor units] |angular.z| limit", 1.0, 0.0, 2.0)
    gen.add("roi_top_fraction", double_t, 0, "[x image height] only rows below this are searched", 0.8, 0.0, 0.95)
    gen.add("blur_ksize_px", int_t, 0, "[px, odd] Gaussian blur kernel of the mask", 5, 1, 31)
    gen.add("erode_iterations", int_t, 0, "[1] erosions of the mask", 2, 0, 20)
    gen.add("dilate_iterations", int_t, 0, "[1] dilations of the mask", 2, 0, 20)
    gen.add("mask_threshold", int_t, 0, "[0..254] re-binarisation level of the blurred mask", 127, 0, 254)
    gen.add("min_area_px", double_t, 0, "[px] smaller contours count as no line", 0.0, 0.0, 100000.0)
    gen.add("frame_timeout_s", double_t, 0, "[s] no camera frame for this long -> zero Twist", 0.5, 0.05, 60.0)
    gen.add("watchdog_period_s", double_t, 0, "[s] between checks for a silent camera", 0.2, 0.01, 5.0)
