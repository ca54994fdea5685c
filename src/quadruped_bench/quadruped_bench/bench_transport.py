"""`quadruped bench` row (g): does Fast DDS data sharing make delivery between processes cheaper here?

Data sharing (shared-memory delivery without the transport's copy into a socket-like segment) needs a
bounded type and, with rmw_fastrtps, a profile that turns it on (config/fastdds_data_sharing.xml with
RMW_FASTRTPS_USE_QOS_FROM_XML=1: rmw_fastrtps switches it off otherwise). The per-leg quadruped_msgs
are not bounded for Fast DDS (their ``string<=2 leg``: rosidl_typesupport_fastrtps counts any string as
unbounded), so this row measures a bounded standard type of the same order of size, rosgraph_msgs/Clock,
the way the graph uses its topics: a round trip between two processes, a publisher and an echo, both on the
project's executor (QUADRUPED_EXECUTOR, as the graph's nodes). Interleaved, with and without the profile; the
ratio is the answer.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

PROFILE = "fastdds_data_sharing.xml"
PING, PONG = "/bench/ds_ping", "/bench/ds_pong"


def profile_path() -> Path:
    from quadruped_runtime.share import config_file
    return config_file("quadruped_runtime", PROFILE)


def _qos():
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
    return QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)


def _end_with_parent():
    """This process ends with the one that started it, however that one ends (a killed bench)."""

    parent = os.getppid()

    def watch():
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(0)
    threading.Thread(target=watch, daemon=True).start()


def echo_main():
    """The echo process: every ping back as a pong, run as every node executable runs (node_main.run)."""
    from rclpy.node import Node
    from rosgraph_msgs.msg import Clock

    from quadruped_runtime.node_main import run

    def echo():
        node = Node("bench_ds_echo")
        pub = node.create_publisher(Clock, PONG, _qos())
        node.create_subscription(Clock, PING, pub.publish, _qos())
        return node
    _end_with_parent()
    run(echo, "bench_ds_echo", [])


def ping_main(n: int):
    """The pinging process: n round trips against the echo (after 100 for warm-up); prints them (s) as JSON,
    with how many data-sharing segments Fast DDS had open in /dev/shm meanwhile (0: it was not used)."""
    import rclpy
    from rclpy.node import Node
    from rclpy.serialization import serialize_message
    from rosgraph_msgs.msg import Clock

    from quadruped_runtime.executor import make_executor
    _end_with_parent()
    rclpy.init()
    try:
        node = Node("bench_ds_ping")
        pub = node.create_publisher(Clock, PING, _qos())
        got = []
        node.create_subscription(Clock, PONG, got.append, _qos())
        ex = make_executor()
        ex.add_node(node)
        end = time.monotonic() + 60
        while pub.get_subscription_count() == 0 or node.count_publishers(PONG) == 0:
            ex.spin_once(timeout_sec=0.05)
            if time.monotonic() > end:
                raise RuntimeError("the echo process did not match in 60 s")
        data, rtt = serialize_message(Clock()), []
        for k in range(n + 100):           # the first 100: warm-up (and matching: a lost ping is sent again)
            got.clear()
            t0 = sent = time.perf_counter()
            pub.publish(data)
            again = False
            while not got:
                ex.spin_once(timeout_sec=0.1)
                if not got and time.perf_counter() - sent > 0.5:
                    pub.publish(data)
                    sent, again = time.perf_counter(), True
            if k >= 100 and not again:
                rtt.append(time.perf_counter() - t0)
        segments = sum("datasharing" in f for f in os.listdir("/dev/shm")) if os.path.isdir("/dev/shm") else 0
        print(json.dumps({"rtt": rtt, "segments": segments}))
    finally:
        rclpy.try_shutdown()


def _round_trips(n: int, env: dict) -> tuple[list, int]:
    """n round trips (s) between two processes started with ``env``, and the data-sharing segments seen."""
    me = [sys.executable, "-m", "quadruped_bench.bench_transport"]
    echo = subprocess.Popen(me + ["--echo"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    try:
        r = subprocess.run(me + ["--ping", str(n)], env=env, capture_output=True, text=True, timeout=300)
        if r.returncode != 0:
            raise RuntimeError(f"bench (g) ping: {r.stderr.strip().splitlines()[-1:]}")
        d = json.loads(r.stdout.strip().splitlines()[-1])
        return d["rtt"], d["segments"]
    finally:
        echo.terminate()
        echo.wait(10)


def bench_data_sharing(n: int = 3000, rounds: int = 2) -> dict:
    """Median round trip (ms) without and with data sharing, interleaved ``rounds`` times."""
    import numpy as np

    from quadruped_runtime.node_main import loopback_env

    base = {k: v for k, v in loopback_env(os.environ).items() if k != "RMW_FASTRTPS_USE_QOS_FROM_XML"}
    base.setdefault("QUADRUPED_EXECUTOR", "events")
    shared = {**base, "FASTRTPS_DEFAULT_PROFILES_FILE": str(profile_path()), "RMW_FASTRTPS_USE_QOS_FROM_XML": "1",
              "ROS_AUTOMATIC_DISCOVERY_RANGE": "SYSTEM_DEFAULT"}    # its participant: the loopback profile's
    out = {"plain": [], "data_sharing": [], "segments": 0}
    for _ in range(rounds):
        for key, env in (("plain", base), ("data_sharing", shared)):
            rtt, segments = _round_trips(n, env)
            out[key] += rtt
            if key == "data_sharing":
                out["segments"] = max(out["segments"], segments)
    res = {f"{k}_p50_ms": float(np.median(out[k]) * 1e3) for k in ("plain", "data_sharing")}
    res.update({f"{k}_p99_ms": float(np.percentile(out[k], 99) * 1e3) for k in ("plain", "data_sharing")})
    res["ratio"] = res["data_sharing_p50_ms"] / res["plain_p50_ms"]
    res["data_sharing_segments"] = out["segments"]
    return res


if __name__ == "__main__":
    if sys.argv[1:] == ["--echo"]:
        echo_main()
    elif sys.argv[1:2] == ["--ping"]:
        ping_main(int(sys.argv[2]))
    else:
        print(bench_data_sharing())
