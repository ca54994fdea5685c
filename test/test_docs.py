"""The interface doc lists every declared parameter and every topic the graph uses."""
from pathlib import Path

from leg_controller.params import PARAMETERS as LEG
from quadruped_sim.params import PARAMETERS as SIM
from quadruped_recorder.recorder_node import PARAMETERS as REC

DOC = (Path(__file__).parent.parent / "docs" / "interfaces.md").read_text()


def test_every_parameter_is_documented():
    for p in LEG + SIM + REC:
        assert f"`{p.name}`" in DOC, p.name


def test_parameter_tables_are_current():
    from quadruped_trials.docgen import tables
    assert tables() in DOC, "run: python -m quadruped_trials.docgen docs"


def test_message_tables_are_current():
    from quadruped_trials.docgen import messages
    assert messages() in DOC, "run: python -m quadruped_trials.docgen docs"


def test_summary_schema_is_current():
    from quadruped_trials.docgen import summary_doc
    assert summary_doc() == (Path(__file__).parent.parent / "docs" / "summary.md").read_text(), \
        "run: python -m quadruped_trials.docgen docs"


def test_every_topic_is_documented():
    for t in ("/clock", "/joint_states", "/odom", "/imu", "/trunk_rpy", "/diagnostics", "/robot_description",
              "/<LEG>/leg_state", "/<LEG>/joint_command", "/<LEG>/phase_state", "/<LEG>/modulation",
              "/trunk_wrench", "/lateral_push/applied", "/tf"):
        assert f"`{t}`" in DOC, t


def test_readme_results_tables_are_the_committed_csvs():
    """Every results table of the README is generated from results/*.csv (and none is typed by hand)."""
    from quadruped_trials.results_doc import BLOCKS, BEGIN, END, blocks_in, render
    root = Path(__file__).parent.parent
    text = (root / "README.md").read_text()
    assert sorted(blocks_in(text)) == sorted(BLOCKS)
    assert render(text, root / "results") == text, "run: python -m quadruped_trials.results_doc README.md"
    section = text[text.index("### What the thesis reports"):text.index("## Benchmark")]
    for name in BLOCKS:
        a, b = section.index(BEGIN.format(name)), section.index(END.format(name))
        section = section[:a] + section[b:]
    typed = [line for line in section.splitlines() if line.startswith("|")]
    assert not typed, f"a results table typed by hand: {typed[0]}"
