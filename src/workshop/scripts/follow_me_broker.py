#!/usr/bin/env python3
"""follow_me_broker: runs mosquitto for follow-me while the launch file runs.

Bound to 127.0.0.1 by default (~bind_address 0.0.0.0 lets a vision program on another machine
connect: then set ~username/~password, and TLS with ~certfile/~keyfile/~cafile). If mosquitto
dies it is started again after ~restart_delay_s; at shutdown it is stopped (by its pid).
"""
import time

import rospy

from morbot_common.ros_params import get_param
from workshop.follow_me.broker import Mosquitto


def main():
    rospy.init_node("follow_me_broker")
    broker = Mosquitto(
        port=get_param("~port", 1883, int, 1, 65535),
        bind_address=get_param("~bind_address", "127.0.0.1", str),
        username=get_param("~username", "", str), password=get_param("~password", "", str),
        cafile=get_param("~cafile", "", str), certfile=get_param("~certfile", "", str),
        keyfile=get_param("~keyfile", "", str))
    restart_delay_s = get_param("~restart_delay_s", 1.0, float, 0.1)
    rospy.on_shutdown(broker.cleanup)
    while not rospy.is_shutdown():
        try:
            broker.start()
            rospy.loginfo("mosquitto listening on %s:%d (pid %d, log %s)", broker.bind_address,
                          broker.port, broker.proc.pid, broker.log_path)
        except (RuntimeError, OSError) as exc:
            rospy.logerr("cannot start mosquitto: %s; retrying in %.0f s", exc, restart_delay_s)
        while not rospy.is_shutdown() and broker.running:
            time.sleep(0.2)
        if not rospy.is_shutdown():
            rospy.logerr("mosquitto stopped (exit %s); restarting in %.0f s",
                         broker.proc.returncode if broker.proc else None, restart_delay_s)
            time.sleep(restart_delay_s)


if __name__ == "__main__":
    main()
