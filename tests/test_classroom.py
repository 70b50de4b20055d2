"""The classroom launcher's robot list -> launch file (workshop.classroom), without ROS."""
import os
import xml.etree.ElementTree as ElementTree

import pytest

from workshop.classroom import ClassroomError, declared_args, launch_xml, plan

WORLDS = {"room_person_walk", "line_track_yellow", "line_track_red"}
LAUNCH_DIR = os.path.join(os.path.dirname(__file__), "..", "src", "workshop", "launch")


def launch_args(name):
    return declared_args(os.path.join(LAUNCH_DIR, name))


def includes(text):
    root = ElementTree.fromstring(text)
    return [(inc.get("file"), {a.get("name"): a.get("value") for a in inc.findall("arg")})
            for inc in root.findall("include")]


def test_each_robot_is_one_namespaced_sim_scenario_and_one_web_server_serves_all():
    config = {"web_port": 8090, "robots": [
        {"name": "r1", "scenario": "ftl", "world": "room_person_walk"},
        {"name": "r2", "scenario": "Line_Follow", "world": "line_track_red",
         "args": {"line_color": "red", "plot": "/tmp/r2.png"}}]}
    robots, web, messages = plan(config, WORLDS.__contains__, launch_args)
    assert messages == []
    assert web == (8090, "0.0.0.0")
    inc = includes(launch_xml(robots, web))
    assert [f for f, _ in inc] == ["$(find workshop)/launch/FTL_demo.launch",
                                   "$(find workshop)/launch/line_follow.launch",
                                   "$(find web_video_server)/launch/web_video_server.launch"]
    assert inc[0][1] == {"ns": "r1", "sim": "true", "with_controller": "true",
                         "world": "room_person_walk", "web_video": "false"}
    assert inc[1][1]["ns"] == "r2" and inc[1][1]["line_color"] == "red"
    assert inc[1][1]["plot"] == "/tmp/r2.png"
    assert inc[2][1] == {"port": "8090", "address": "0.0.0.0"}
    assert "ns" not in inc[2][1]        # the web server stays at the root


def test_every_generated_arg_is_declared_by_its_launch_file():
    robots, web, _ = plan({"robots": [{"name": n, "scenario": s, "world": "line_track_red"}
                                      for n, s in (("a", "ftl"), ("b", "line_follow"),
                                                   ("c", "line_follow_with_detection"),
                                                   ("d", "lmite"), ("e", "tfinl"))]},
                          WORLDS.__contains__, launch_args)
    for f, args in includes(launch_xml(robots, web))[:-1]:
        assert set(args) <= launch_args(os.path.basename(f)), f


@pytest.mark.parametrize("entry, why", [
    ({"name": "r 1", "scenario": "ftl", "world": "room_person_walk"}, "'r 1' must start with a letter"),
    ({"name": "r1;rm -rf", "scenario": "ftl", "world": "room_person_walk"}, "must start with a letter"),
    ({"name": "9lives", "scenario": "ftl", "world": "room_person_walk"}, "'9lives' must start"),
    ({"scenario": "ftl", "world": "room_person_walk"}, "needs a name"),
    ({"name": "r1", "scenario": "dance", "world": "room_person_walk"}, "unknown scenario 'dance'"),
    ({"name": "r1", "scenario": "ftl", "world": "moon"}, "unknown world 'moon'"),
    ({"name": "r1", "scenario": "ftl", "world": "room_person_walk", "args": {"ns": "x"}},
     "launch arg 'ns' cannot be set"),
    ({"name": "r1", "scenario": "ftl", "world": "room_person_walk", "args": {"trget_id": 2}},
     "FTL_demo.launch has no arg 'trget_id'"),
    ({"name": "r1", "scenario": "ftl", "world": "room_person_walk", "args": {"target_id": [1]}},
     "not a single value"),
    ("r1", "not a mapping"),
])
def test_a_robot_that_cannot_start_is_left_out_with_one_message_and_the_others_start(entry, why):
    good = {"name": "good", "scenario": "line_follow", "world": "line_track_yellow"}
    robots, _, messages = plan({"robots": [entry, good]}, WORLDS.__contains__, launch_args)
    assert [r["name"] for r in robots] == ["good"]
    assert len(messages) == 1
    assert why in messages[0]
    assert messages[0].startswith("classroom: left out: ")


def test_a_name_used_twice_keeps_the_first_robot():
    entry = {"name": "r1", "scenario": "line_follow", "world": "line_track_yellow"}
    robots, _, messages = plan({"robots": [entry, dict(entry, world="line_track_red")]},
                               WORLDS.__contains__)
    assert [dict(r["args"])["world"] for r in robots] == ["line_track_yellow"]
    assert messages == ["classroom: left out: robot name 'r1' is used twice"]


@pytest.mark.parametrize("config", [None, [], {"robots": []}, {"robots": "r1"},
                                    {"robots": [{"name": "r 1"}]},
                                    {"web_port": 70000, "robots": [{"name": "r1"}]},
                                    {"web_port": "8080", "robots": [{"name": "r1"}]}])
def test_an_unusable_list_raises_one_clear_error(config):
    with pytest.raises(ClassroomError):
        plan(config, WORLDS.__contains__)


def test_values_are_escaped_in_the_launch_file():
    robots, web, _ = plan({"robots": [{"name": "r1", "scenario": "ftl", "world": "line_track_red",
                                       "args": {"model_path": 'a"<b>&.onnx'}}]},
                          WORLDS.__contains__)
    assert includes(launch_xml(robots, web))[0][1]["model_path"] == 'a"<b>&.onnx'
    assert "web_video_server" not in launch_xml(robots, web, web_video=False)


def test_the_shipped_classroom_list_is_valid():
    import yaml
    path = os.path.join(os.path.dirname(__file__), "..", "src", "workshop", "config", "classroom.yaml")
    with open(path) as f:
        robots, web, messages = plan(yaml.safe_load(f), WORLDS.__contains__, launch_args)
    assert messages == [] and len(robots) >= 2 and web[0] == 8080
