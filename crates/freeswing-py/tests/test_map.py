"""Maps against the command line's JSON for the same call, and the GIL released while one
computes."""

import threading
import time

import numpy as np

import freeswing
from conftest import cli_json


def test_maps_match_the_command_line():
    for name, joint, extra in [
        ("paper-planar", 2, {}),
        ("paper-planar", 3, {"extent": (-2.0, 2.0, -1.5, 2.5)}),
        ("paper-planar-limited", 2, {}),
        ("paper-planar-spring", 2, {}),  # a spring on joint 2: the numeric solver
    ]:
        arm = freeswing.load(name)
        args = ["map", name, "--failed-joint", str(joint), "--grid", "40"]
        if "extent" in extra:
            args += ["--extent", ",".join(str(v) for v in extra["extent"])]
        doc = cli_json(*args)
        stable = arm.failure(joint).map(grid=40, **extra)
        every = arm.failure(joint).map(grid=40, counts="all", **extra)
        assert stable.dtype == np.uint8 and stable.shape == (40, 40)
        assert np.array_equal(stable, np.array(doc["stable_counts"])), name
        assert np.array_equal(every, np.array(doc["all_counts"])), name
        assert (stable <= every).all()


def test_the_gil_is_released_while_a_map_computes():
    arm = freeswing.load("paper-planar-spring")  # joint 2 has a spring: numeric solves
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.005)

    t = threading.Thread(target=tick)
    t.start()
    start = time.perf_counter()
    try:
        arm.failure(2).map(grid=48)  # about a second of numeric solves
    finally:
        done.set()
        t.join()
    end = time.perf_counter()
    during = [x for x in ticks if start < x < end]
    assert end - start > 0.1, "the map was too quick to show anything"
    # The other thread ran throughout, not only before and after.
    assert len(during) >= 5, (len(during), end - start)


def test_ctrl_c_stops_a_long_map():
    import os
    import signal

    import pytest

    arm = freeswing.load("paper-planar-spring")
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        arm.failure(2).map(grid=240)  # about ten seconds of numeric solves
    assert time.perf_counter() - start < 3
    # The interrupted map stops: no CPU spent once the rows under way are done.
    time.sleep(0.5)
    cpu = time.process_time()
    time.sleep(1.0)
    assert time.process_time() - cpu < 0.3
    # The arm is usable again at once.
    quick = time.perf_counter()
    assert arm.failure(2).map(grid=8).shape == (8, 8)
    assert time.perf_counter() - quick < 3
