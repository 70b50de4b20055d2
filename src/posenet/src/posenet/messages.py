"""people (posenet.people.Person, main person first) -> posenet/Pose2DArray.

Only keypoints above the threshold are listed, so keypoint_names says which are present. The
top-level arrays describe the main person (people[0]); every person is in msg.people with
id = its index (0 = main). Nobody seen -> all arrays empty (still published, with the input
header, so a scenario node knows the frame was looked at and can stop the robot).
Imports the generated message classes, so it needs the built workspace (no rospy node needed).
"""
from geometry_msgs.msg import Pose2D
from posenet.msg import Person2D, Pose2DArray

from posenet.keypoints import KEYPOINT_NAMES


def _fill_arrays(target, person, threshold):
    present = person.present(threshold)
    target.keypoints = [Pose2D(x=float(person.points_xy[i, 0]), y=float(person.points_xy[i, 1]),
                               theta=0.0) for i in present]
    target.keypoint_names = [KEYPOINT_NAMES[i] for i in present]
    target.keypoint_ids = [int(i) for i in present]
    target.scores = [float(person.scores[i]) for i in present]


def person_to_msg(person, index, threshold):
    """One Person -> posenet/Person2D (bbox centre and size in pixels)."""
    msg = Person2D()
    msg.id = int(index)
    msg.score = float(person.score)
    x1, y1, x2, y2 = person.box_xyxy
    msg.bbox.center.x = (x1 + x2) / 2.0
    msg.bbox.center.y = (y1 + y2) / 2.0
    msg.bbox.size_x = max(0.0, x2 - x1)
    msg.bbox.size_y = max(0.0, y2 - y1)
    _fill_arrays(msg, person, threshold)
    return msg


def people_to_msg(people, threshold, header=None):
    """Builds the Pose2DArray of one frame; header: the input image's header (stamp, frame_id)."""
    msg = Pose2DArray()
    if header is not None:
        msg.header = header
    msg.people = [person_to_msg(p, i, threshold) for i, p in enumerate(people)]
    if people:
        _fill_arrays(msg, people[0], threshold)
    return msg
