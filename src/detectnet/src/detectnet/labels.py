"""Class labels of the SSD COCO list (91 lines, line index = class id) and the 80-class mapping.

    >>> labels = ClassLabels.load()
    >>> labels.name(1), labels.id("person")
    ('person', 1)
    >>> COCO80_TO_SSD_ID[0]   # models trained on the 80-class COCO list: index 0 is person
    1
"""
import os

DEFAULT_LABELS_PATH = os.path.join(
    os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
    "data", "ssd_coco_labels.txt")

PERSON_ID = 1

# The 80 classes of the usual COCO training list, in order, as ids of the 91-line SSD list
# (the SSD list keeps the 10 ids COCO defined but never annotated: street sign, hat, shoe, ...).
COCO80_TO_SSD_ID = (
    1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25,
    27, 28, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 46, 47, 48, 49, 50, 51,
    52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63, 64, 65, 67, 70, 72, 73, 74, 75, 76, 77,
    78, 79, 80, 81, 82, 84, 85, 86, 87, 88, 89, 90,
)


class ClassLabels:
    """Maps class ids to names and back. Unknown ids get a readable placeholder name."""

    def __init__(self, names):
        if not names:
            raise ValueError("a label list needs at least one name")
        self.names = list(names)
        self._ids = {}
        for i, name in enumerate(self.names):
            self._ids.setdefault(name.lower(), i)

    @classmethod
    def load(cls, path=None):
        """Reads one label per line (blank trailing lines ignored). Raises IOError if missing."""
        path = path or DEFAULT_LABELS_PATH
        with open(path) as f:
            names = [line.strip() for line in f.read().splitlines()]
        while names and not names[-1]:
            names.pop()
        return cls(names)

    def __len__(self):
        return len(self.names)

    def name(self, class_id):
        """Name of class_id, or 'class <id>' when the id is outside the list."""
        if 0 <= int(class_id) < len(self.names):
            return self.names[int(class_id)]
        return "class %d" % int(class_id)

    def id(self, name):
        """Id of a class name (case-insensitive); raises KeyError for an unknown name."""
        try:
            return self._ids[name.strip().lower()]
        except KeyError:
            raise KeyError("unknown class name %r (see ssd_coco_labels.txt)" % name) from None
