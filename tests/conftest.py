import os

os.environ.setdefault("MPLBACKEND", "Agg")

LONGEST_FIRST = (
    "test_sim_grip.py",
    "test_sim_load.py",
    "test_grip.py",
    "test_validate.py",
    "test_regression.py",
    "test_exact_contact.py",
    "test_sim_out_of_plane.py",
)
"""The test files with the longest slow-tier runs (measured serial seconds: 419, 340, 276, 230, 195,
172, 160), collected first and in this order, the rest after them as they come: with ``--dist
loadfile --no-loadscope-reorder`` (.ci/run) the workers take files in this order, so that no long
file starts last while the other worker idles."""


def pytest_collection_modifyitems(config, items):
    rank = {name: i for i, name in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))  # stable: the rest keep their order
