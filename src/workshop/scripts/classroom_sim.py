#!/usr/bin/env python3
"""classroom_sim: N simulated robots on one master, plus ONE web_video_server for all of them.

    rosrun workshop classroom_sim.py                          # config/classroom.yaml
    rosrun workshop classroom_sim.py my_class.yaml --web-port 0
    rosrun workshop classroom_sim.py --print                  # show the generated launch file

Reads the robot list (name, scenario, world, optional args; see workshop.classroom), writes the
launch file to --output (default $ROS_HOME/classroom_sim.launch) and runs roslaunch on it. A robot
that cannot be started is left out with one line saying why; the others start.
"""
import argparse
import os
import sys

import rospkg
import yaml

from sim_bot.world import WorldError, world_path
from workshop.classroom import ClassroomError, declared_args, launch_xml, plan


def world_exists(name):
    try:
        world_path(name)
        return True
    except WorldError:
        return False


def main(argv):
    default_config = os.path.join(rospkg.RosPack().get_path("workshop"), "config", "classroom.yaml")
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("config", nargs="?", default=default_config, help="robot list (YAML)")
    parser.add_argument("--output", default="", help="where to write the launch file")
    parser.add_argument("--web-port", type=int, default=None, help="override web_port (0: any)")
    parser.add_argument("--web-address", default=None, help="override web_address")
    parser.add_argument("--no-web-video", action="store_true", help="no web_video_server")
    parser.add_argument("--print", dest="print_only", action="store_true",
                        help="print the launch file and exit")
    args = parser.parse_args(argv)
    try:
        with open(args.config) as f:
            config = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as exc:
        print("classroom: cannot read %s: %s" % (args.config, exc), file=sys.stderr)
        return 2
    if isinstance(config, dict):
        if args.web_port is not None:
            config["web_port"] = args.web_port
        if args.web_address is not None:
            config["web_address"] = args.web_address
    try:
        launch_dir = os.path.join(rospkg.RosPack().get_path("workshop"), "launch")
        robots, web, messages = plan(config, world_exists,
                                     lambda name: declared_args(os.path.join(launch_dir, name)))
    except ClassroomError as exc:
        print("classroom: %s (%s)" % (exc, args.config), file=sys.stderr)
        return 2
    for line in messages:
        print(line, file=sys.stderr)
    text = launch_xml(robots, web, web_video=not args.no_web_video)
    if args.print_only:
        sys.stdout.write(text)
        return 0
    out = args.output or os.path.join(rospkg.get_ros_home(), "classroom_sim.launch")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    with open(out, "w") as f:
        f.write(text)
    print("classroom: %d robot(s): %s; web_video_server on port %s; launch file %s" % (
        len(robots), ", ".join("%s (%s, %s)" % (r["name"], r["scenario"], dict(r["args"])["world"])
                               for r in robots),
        "-" if args.no_web_video else web[0], out), flush=True)
    sys.stderr.flush()
    os.execvp("roslaunch", ["roslaunch", out])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
