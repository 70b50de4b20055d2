"""Robot namespaces and tf frame prefixes (morbot_common.names), without ROS."""
import pytest

from morbot_common.names import namespace_problem, prefixed_frame, tf_prefix_from_namespace


@pytest.mark.parametrize("name", ["r1", "robot_02", "class_a/r1", "/r1", "r1/", "", "/", "R2D2"])
def test_good_robot_names_have_no_problem(name):
    assert namespace_problem(name) is None


@pytest.mark.parametrize("name, part", [("r 1", "r 1"), ("1r", "1r"), ("r-1", "r-1"),
                                        ("robot.2", "robot.2"), ("ünï", "ünï"),
                                        ("class/9", "9"), ("r1;rm", "r1;rm")])
def test_odd_robot_names_are_refused_with_the_faulty_part_named(name, part):
    problem = namespace_problem(name)
    assert problem is not None
    assert repr(part) in problem
    assert "letter" in problem


def test_empty_part_and_non_text_are_refused():
    assert "empty part" in namespace_problem("a//b")
    assert "text" in namespace_problem(7)
    assert "text" in namespace_problem(None)


def test_prefix_comes_from_the_namespace():
    assert tf_prefix_from_namespace("/") == ""
    assert tf_prefix_from_namespace("") == ""
    assert tf_prefix_from_namespace(None) == ""
    assert tf_prefix_from_namespace("/r1/") == "r1"
    assert tf_prefix_from_namespace("/class/r1/") == "class/r1"


def test_frames_are_plain_at_the_root_and_prefixed_under_a_namespace():
    assert prefixed_frame("", "base_link") == "base_link"
    assert prefixed_frame("r1", "base_link") == "r1/base_link"
    assert prefixed_frame("/r1/", "odom") == "r1/odom"
    assert prefixed_frame("class/r1", "laser") == "class/r1/laser"


def test_a_frame_is_never_prefixed_twice_and_empty_stays_empty():
    assert prefixed_frame("r1", "r1/laser") == "r1/laser"
    assert prefixed_frame("r1", "/odom") == "r1/odom"
    assert prefixed_frame("r1", "") == ""
