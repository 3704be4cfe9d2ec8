"""The ``frenet inspect`` verb."""

from __future__ import annotations

from cli_run import SAMPLES, frenet_cli


def test_inspect_lists_topics_and_metadata() -> None:
    result = frenet_cli("inspect", SAMPLES / "wheelset_ros2.mcap")
    assert result.returncode == 0, result.stderr
    assert "/wheelset/pose" in result.stdout
    assert "geometry_msgs/PoseStamped" in result.stdout
    assert "2001" in result.stdout
    as_json = frenet_cli("inspect", SAMPLES / "wheelset_ros1.bag", "--json")
    assert as_json.returncode == 0, as_json.stderr
    assert '"/wheelset/pose"' in as_json.stdout
