import re

import fesarm


def test_version_equals_the_cmake_project_version(source_dir):
    text = (source_dir / "CMakeLists.txt").read_text()
    version = re.search(r"project\(fesarm VERSION ([0-9.]+)", text).group(1)
    assert fesarm.__version__ == version
    assert fesarm.cpp_version == version  # studies/version.h, written into every result file


def test_errors_are_python_exceptions():
    assert issubclass(fesarm.ConfigError, ValueError)
    assert issubclass(fesarm.IntegrationError, RuntimeError)


def test_the_gil_is_released_during_cpp_computations():
    import threading
    import time

    f = fesarm.JagodnikCost(set=["study.threads=1"])
    calls = 4  # 4 x 12 movements: long enough however fast the engine gets

    def evaluate():
        for _ in range(calls):
            f([1.0, 0.2])

    t0 = time.perf_counter()
    evaluate()  # in C++, alone
    direct_s = time.perf_counter() - t0
    done = threading.Event()
    t = threading.Thread(target=lambda: (evaluate(), done.set()))
    last = time.perf_counter()
    t.start()
    max_gap = 0.0
    while not done.is_set():
        now = time.perf_counter()
        max_gap, last = max(max_gap, now - last), now
    t.join()
    # With the GIL held through a C++ call, this loop would stall for about
    # direct_s / calls; released, its gaps stay near Python's 5-ms switch
    # interval, so the calls must be long enough for half a call to
    # tell the two apart.
    assert direct_s / calls > 0.02, direct_s
    assert max_gap < 0.5 * direct_s / calls, (max_gap, direct_s)
