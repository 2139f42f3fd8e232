"""`ros2 node list` sees our nodes: a `serve --ros2` node announces itself on `ros_discovery_info` (rmw_dds_common's
ParticipantEntitiesInfo, what ROS 2 tools read to list nodes and their endpoints), read here on Cyclone DDS inside a
private network namespace (node_list.py). We have no ROS installation; this is the record `ros2 node list` and
`ros2 node info` are built from."""

import json
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def test_a_served_plant_is_a_ros2_node_with_its_endpoints(master_bin, fmu_paths, repo_root):
    proc = subprocess.run(
        [str(HERE / "netns.sh"), sys.executable, str(HERE / "node_list.py"), str(master_bin),
         str(fmu_paths["AuvPlant"]), str(repo_root / "scenarios" / "paper-abstsmc.toml"), "plant"],
        capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-3000:]
    nodes = json.loads(proc.stdout)
    plant = [n for n in nodes if n["name"] == "auv_plant"]
    assert len(plant) == 1, nodes
    assert plant[0]["namespace"] == "/"
    # ros2/bridges/plant.toml: 8 thruster topics in; odometry, 12 state topics and /clock out. ros2-client's
    # spinner adds endpoints of its own (a /clock reader, /parameter_events, ...): at least 8 and 14.
    assert plant[0]["readers"] >= 8, plant
    assert plant[0]["writers"] >= 14, plant
