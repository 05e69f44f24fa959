"""The CPG network ``robot init`` writes for a robot's roles: the thesis' Fig. 4.1 structure
(``robots/hoap2/cpg_network.toml``, §4.2.3) over the leg roles the robot has (docs/robots.md §2).

One Hopf oscillator per leg role of the sine gait (hip roll, hip pitch, knee, ankle pitch,
ankle roll) the robot has. Within a leg, the sagittal roles form a chain from the hip
(hip pitch -> knee -> ankle pitch, skipping a missing one); the leg's hub is its first sagittal
role (the hip pitch on the HOAP-2); the hip roll hangs on the hub and the ankle roll on the
hip roll (on the hub without a hip roll); the hubs of the two legs are coupled. Every edge is
bidirectional with ψ from the gait, β = 1, γ_r = γ_c = 15 (§4.3), so the network is one tree
per leg plus the edge between the legs, as on the HOAP-2. The §4.4.1 groups (lateral, hip
pitch, ankle pitch, knee) hold the roles the robot has.
"""

from __future__ import annotations

from itertools import pairwise

from locoframe.toml_text import toml_comment, toml_pair

SAGITTAL = ("hip_pitch", "knee", "ankle_pitch")
GROUPS = {"lateral": ("hip_roll", "ankle_roll"), "hip_pitch": ("hip_pitch",),
          "ankle_pitch": ("ankle_pitch",), "knee": ("knee",)}


def network_edges(roles: set[str]) -> tuple[list[str], list[tuple[str, str]]] | None:
    """(nodes, edges src -> dst) for the roles, or None if a leg has no sagittal role."""
    nodes: list[str] = []
    edges: list[tuple[str, str]] = []
    hubs = []
    for side in "lr":
        have = [f"{side}_{r}" for r in SAGITTAL if f"{side}_{r}" in roles]
        if not have:
            return None
        hub = have[0]
        hubs.append(hub)
        edges += list(pairwise(have))
        roll = [f"{side}_{r}" for r in ("hip_roll", "ankle_roll") if f"{side}_{r}" in roles]
        if roll:
            edges.append((hub, roll[0]))
            edges += list(pairwise(roll))
        nodes += [f"{side}_{r}" for r in ("hip_roll", *SAGITTAL, "ankle_roll")
                  if f"{side}_{r}" in roles]
    edges.append((hubs[0], hubs[1]))
    return nodes, edges


def cpg_network_text(roles: set[str], robot: str) -> str | None:
    """The network file for ``roles``, or None if they give none (module docstring)."""
    net = network_edges(roles)
    if net is None:
        return None
    nodes, edges = net
    lines = [toml_comment(f"CPG network of {robot}, drafted by `locoframe robot init`: the "
                          "thesis' Fig. 4.1 structure over its roles (docs/robots.md §2)."),
             "", toml_pair("gamma_r", 15.0), toml_pair("gamma_c", 15.0),
             toml_pair("nodes", nodes), ""]
    for name, kinds in GROUPS.items():
        members = [n for n in nodes if n[2:] in kinds]
        if members:
            lines += [f"[groups.{name}]", toml_pair("nodes", members), ""]
    for src, dst in edges:
        lines += ["[[edges]]", toml_pair("src", src), toml_pair("dst", dst),
                  toml_pair("psi_source", "gait"), toml_pair("beta", 1.0),
                  toml_pair("bidirectional", True), ""]
    return "\n".join(lines)
