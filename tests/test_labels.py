"""The SSD COCO label list and the id helpers that scenario code uses to pick a target class."""
import pytest

from detectnet.labels import COCO80_TO_SSD_ID, PERSON_ID, ClassLabels


@pytest.fixture(scope="module")
def labels():
    return ClassLabels.load()


def test_the_label_file_has_91_lines_with_the_ssd_ids(labels):
    assert len(labels) == 91
    assert labels.name(0) == "unlabeled"
    assert labels.name(PERSON_ID) == "person"
    assert (labels.name(12), labels.name(44), labels.name(72), labels.name(90)) == (
        "street sign", "bottle", "tv", "toothbrush")


def test_names_map_back_to_ids_case_insensitively(labels):
    assert labels.id("person") == 1
    assert labels.id("Stop Sign") == 13
    assert labels.id(" teddy bear ") == 88
    with pytest.raises(KeyError):
        labels.id("unicorn")


def test_unknown_ids_get_a_placeholder_instead_of_crashing(labels):
    assert labels.name(91) == "class 91"
    assert labels.name(-1) == "class -1"


def test_the_80_class_coco_list_maps_onto_80_distinct_ssd_ids(labels):
    assert len(COCO80_TO_SSD_ID) == 80
    assert len(set(COCO80_TO_SSD_ID)) == 80
    assert COCO80_TO_SSD_ID[0] == PERSON_ID
    never_annotated = {"street sign", "hat", "shoe", "eye glasses", "plate", "mirror", "window",
                       "desk", "door", "blender", "unlabeled"}
    used = {labels.name(i) for i in COCO80_TO_SSD_ID}
    assert used.isdisjoint(never_annotated)
    assert used | never_annotated == set(labels.names)
    # a few fixed points of the usual 80-class order
    assert labels.name(COCO80_TO_SSD_ID[2]) == "car"
    assert labels.name(COCO80_TO_SSD_ID[56]) == "chair"
    assert labels.name(COCO80_TO_SSD_ID[79]) == "toothbrush"
