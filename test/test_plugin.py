"""The pytest plugin from outside the project: a package of its own, no conftest, only the fixtures."""
import subprocess
import sys
import textwrap


def test_a_test_file_outside_the_project_uses_the_fixtures_without_a_conftest(tmp_path):
    pkg = tmp_path / "my_controller_tests"
    pkg.mkdir()
    (pkg / "test_mine.py").write_text(textwrap.dedent('''
        from rclpy.node import Node
        from quadruped_msgs.msg import JointCommand, LegCommand, LegState
        from std_msgs.msg import Header

        from quadruped_description import interface
        from quadruped_testing import asserts


        class Stand(Node):
            """A trivial controller: every leg held where it is, stiffly."""
            def __init__(self, **kw):
                super().__init__("stand", **kw)
                self.pubs = {leg: self.create_publisher(LegCommand, interface.command_topic(leg), 10)
                             for leg in ("HL", "FL", "HR", "FR")}
                for leg in self.pubs:
                    self.create_subscription(LegState, interface.leg_state_topic(leg),
                                             lambda m, leg=leg: self.answer(leg, m), 10)

            def answer(self, leg, m):
                joints = [JointCommand(position=q, stiffness=kp, damping=kd)
                          for q, kp, kd in zip(m.position, (40.0, 20.0, 10.0), (0.5, 0.4, 0.3))]
                self.pubs[leg].publish(LegCommand(header=Header(stamp=m.header.stamp), leg=leg, joints=joints))


        def test_stand_does_not_fall(lockstep_sim, ros_processes):
            sim = lockstep_sim()
            sim.add(Stand)
            sim.step(250)
            assert abs(sim.time - 0.5) < 1e-9
            asserts.not_fallen(sim)
            assert set(sim.state()["foot_force"]) == {"HL", "FL", "HR", "FR"}


        def test_graph_fixture(ros_graph):
            n = ros_graph.add(Node, "probe")
            ros_graph.spin_for(0.05)
            assert n.get_name() == "probe"
    '''))
    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(pkg)], cwd=tmp_path,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-2000:]
    assert "2 passed" in r.stdout
    assert not list(pkg.glob("conftest.py"))


def test_the_readme_example_runs():
    import os
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                        os.path.join(root, "examples", "test_my_controller.py")], cwd=root,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-2000:]
    assert "1 passed" in r.stdout
