#!/usr/bin/env python3
"""follow_me_broker: runs mosquitto for follow-me while the launch file runs.

Bound to 127.0.0.1 by default (~bind_address 0.0.0.0 lets a vision program on another machine
connect: then set ~username and ~password_file, and TLS with ~certfile/~keyfile/~cafile). The
generated config limits payload size, per-client queues and connections
(workshop.follow_me.broker.DEFAULT_LIMITS, ~message_size_limit, ~max_queued_messages,
~max_connections); every increase of the broker's dropped-message count is logged with the
counts. If mosquitto dies it is started again after ~restart_delay_s; at shutdown it is stopped
(by its pid).
"""
import os
import time

import rospy

from morbot_common.ros_params import get_param
from workshop.follow_me.broker import DEFAULT_LIMITS, MAX_CONNECTIONS, DropMonitor, Mosquitto
from workshop.follow_me.mqtt_link import read_password_file


def main():
    rospy.init_node("follow_me_broker")
    if get_param("~password", "", str):
        rospy.logerr("~password is ignored (anyone can read it with rosparam): put the password "
                     "in a file and set ~password_file")
    defaults = dict(DEFAULT_LIMITS)
    limits = {
        "message_size_limit": get_param("~message_size_limit", defaults["message_size_limit"], int, 0),
        "max_queued_messages": get_param("~max_queued_messages", defaults["max_queued_messages"], int, 0),
        "max_inflight_messages": get_param("~max_inflight_messages", defaults["max_inflight_messages"], int, 0),
    }
    username = get_param("~username", "", str)
    password_file = get_param("~password_file", "", str)
    password = read_password_file(password_file)
    if username and not password:
        rospy.logwarn("~username %r without a password (~password_file %r)", username, password_file)
    broker = Mosquitto(
        port=get_param("~port", 1883, int, 1, 65535),
        bind_address=get_param("~bind_address", "127.0.0.1", str),
        username=username, password=password,
        cafile=get_param("~cafile", "", str), certfile=get_param("~certfile", "", str),
        keyfile=get_param("~keyfile", "", str), limits=limits,
        max_connections=get_param("~max_connections", MAX_CONNECTIONS, int, 1))
    restart_delay_s = get_param("~restart_delay_s", 1.0, float, 0.1)
    monitor = DropMonitor(rospy.logwarn, queue_limit=limits["max_queued_messages"],
                          **broker.reader("follow_me_broker_%d" % os.getpid()))

    def shutdown():
        monitor.stop()
        broker.cleanup()
    rospy.on_shutdown(shutdown)
    monitor.start()
    while not rospy.is_shutdown():
        try:
            broker.start()
            rospy.loginfo("mosquitto listening on %s:%d (pid %d, log %s); limits: %s, max %d connections",
                          broker.bind_address, broker.port, broker.proc.pid, broker.log_path,
                          ", ".join("%s %s" % kv for kv in sorted(limits.items())), broker.max_connections)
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
