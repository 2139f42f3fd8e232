#!/usr/bin/env python3
"""What `ros2 node list` / `ros2 node info` would show of a `fmu-master serve --ros2` node, read on Cyclone DDS.

ROS 2 tools learn the nodes of a participant from the `ros_discovery_info` topic (rmw_dds_common's
ParticipantEntitiesInfo: the participant's gid, and per node its namespace, name and the gids of its readers
and writers), not from DDS itself. This reads that topic as rmw_cyclonedds does (reliable, transient-local,
keep-last 1) while the node waits for its first inputs, and prints what it found as JSON:

    python tests/ros2/node_list.py FMU_MASTER FMU SCENARIO UNIT   # inside tests/ros2/netns.sh
"""

import json
import subprocess
import sys
import time
from dataclasses import dataclass

import cyclonedds.idl.types as types
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.qos import Policy, Qos
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration


@dataclass
class Gid(IdlStruct, typename="rmw_dds_common::msg::dds_::Gid_"):
    data: types.array[types.uint8, 16]  # Iron and later (Humble: 24 bytes)


@dataclass
class NodeEntitiesInfo(IdlStruct, typename="rmw_dds_common::msg::dds_::NodeEntitiesInfo_"):
    node_namespace: str
    node_name: str
    reader_gid_seq: types.sequence[Gid]
    writer_gid_seq: types.sequence[Gid]


@dataclass
class ParticipantEntitiesInfo(IdlStruct, typename="rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_"):
    gid: Gid
    node_entities_info_seq: types.sequence[NodeEntitiesInfo]


def main(master: str, fmu: str, scenario: str, unit: str) -> int:
    node = subprocess.Popen([master, "serve", fmu, "--ros2", "--scenario", scenario, "--unit", unit,
                             "--stop-time", "1", "--first-timeout", "30000"],
                            stderr=subprocess.PIPE, text=True)
    try:
        participant = DomainParticipant(0)
        qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)), Policy.Durability.TransientLocal,
                  Policy.History.KeepLast(1))
        topic = Topic(participant, "ros_discovery_info", ParticipantEntitiesInfo, qos=qos)
        reader = DataReader(participant, topic, qos=qos)
        nodes = []
        deadline = time.monotonic() + 20.0
        while time.monotonic() < deadline and not nodes:
            for sample in reader.take(N=16):
                if isinstance(sample, ParticipantEntitiesInfo):
                    nodes += [{"namespace": n.node_namespace, "name": n.node_name,
                               "readers": len(n.reader_gid_seq), "writers": len(n.writer_gid_seq)}
                              for n in sample.node_entities_info_seq]
            time.sleep(0.05)
        print(json.dumps(nodes))
        return 0 if nodes else 1
    finally:
        node.kill()
        node.wait()


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:5]))
