"""CPG network files: the HOAP-2 structure of thesis Fig. 4.1 and errors that name the field."""

from __future__ import annotations

from collections import deque
from pathlib import Path

import numpy as np
import pytest

from locoframe.controllers.cpg_network import CpgNetwork
from locoframe.controllers.hopf import CartesianHopfNetwork, wrap_angle
from locoframe.errors import ConfigError

HOAP2 = Path(__file__).resolve().parents[2] / "robots" / "hoap2" / "cpg_network.toml"
LEG = ["hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"]
ROLES = [f"{side}_{joint}" for side in "lr" for joint in LEG]
PAIRS = {
    frozenset(p)
    for side in "lr"
    for p in [(f"{side}_hip_pitch", f"{side}_knee"), (f"{side}_knee", f"{side}_ankle_pitch"),
              (f"{side}_hip_pitch", f"{side}_hip_roll"), (f"{side}_hip_roll", f"{side}_ankle_roll")]
} | {frozenset(("l_hip_pitch", "r_hip_pitch"))}


@pytest.fixture(scope="module")
def hoap2() -> CpgNetwork:
    return CpgNetwork.from_toml(HOAP2)


def sine_gait(seed: int = 4) -> dict[str, dict[str, float]]:
    rng = np.random.default_rng(seed)
    return {
        "amplitude": dict(zip(ROLES, rng.uniform(0.05, 0.5, 10), strict=True)),
        "phase": dict(zip(ROLES, rng.uniform(-np.pi, np.pi, 10), strict=True)),
        "offset": dict(zip(ROLES, rng.uniform(-0.3, 0.3, 10), strict=True)),
    }


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "net.toml"
    path.write_text(text, encoding="utf-8")
    return path


# --- the HOAP-2 file -----------------------------------------------------------------------------


def test_hoap2_nodes_and_gains(hoap2: CpgNetwork) -> None:
    assert sorted(hoap2.nodes) == sorted(ROLES)
    gamma_r, gamma_c = hoap2.gains()
    np.testing.assert_array_equal(gamma_r, 15.0)
    np.testing.assert_array_equal(gamma_c, 15.0)
    hoap2.check_roles([*ROLES, "l_hip_yaw", "r_hip_yaw", "torso_pitch"])


def test_hoap2_structure_is_fig_4_1(hoap2: CpgNetwork) -> None:
    src, dst, _, beta = hoap2.edge_arrays(np.zeros(10))
    directed = {(hoap2.nodes[s], hoap2.nodes[d]) for s, d in zip(src, dst, strict=True)}
    assert len(directed) == src.size == 18
    assert {frozenset(e) for e in directed} == PAIRS
    assert all((b, a) in directed for a, b in directed)  # bidirectional
    np.testing.assert_array_equal(beta, 1.0)


def test_hoap2_lateral_ankles_are_four_oscillators_apart(hoap2: CpgNetwork) -> None:
    """Thesis §4.2.3: the lateral ankles are coupled through 4 other oscillators."""
    neighbours: dict[str, set[str]] = {n: set() for n in hoap2.nodes}
    for a, b in (tuple(p) for p in PAIRS):
        neighbours[a].add(b)
        neighbours[b].add(a)
    hops, queue = {"l_ankle_roll": 0}, deque(["l_ankle_roll"])
    while queue:
        node = queue.popleft()
        for nxt in neighbours[node] - hops.keys():
            hops[nxt] = hops[node] + 1
            queue.append(nxt)
    assert hops["r_ankle_roll"] - 1 == 4
    assert len(hops) == 10  # connected


def test_gait_psi_is_phase_difference_and_antisymmetric(hoap2: CpgNetwork) -> None:
    phase = sine_gait()["phase"]
    src, dst, psi, _ = hoap2.edge_arrays(phase)
    phi = np.array([phase[n] for n in hoap2.nodes])
    np.testing.assert_allclose(psi, phi[dst] - phi[src])
    by_pair = {(s, d): p for s, d, p in zip(src, dst, psi, strict=True)}
    for (s, d), p in by_pair.items():
        assert by_pair[d, s] == -p


def test_encoded_gait_runs_as_the_sine(hoap2: CpgNetwork) -> None:
    """The network from the file, started on its cycle, is the sine gait (RK4, 5 s)."""
    g = sine_gait()
    p = hoap2.hopf_params(**g, frequency=1.0)
    phi = hoap2.node_values(g["phase"], "phase")
    net = CartesianHopfNetwork(p, phi, integrator="rk4")
    t = 1e-3 * np.arange(1, 5001)[:, None]
    A, C = (hoap2.node_values(g[k], k) for k in ("amplitude", "offset"))
    assert np.abs(net.run(1e-3, 5000) - (A * np.sin(2 * np.pi * t + phi) + C)).max() < 1e-6
    assert np.abs(wrap_angle(net.phases() - phi - 2 * np.pi * 5.0)).max() < 1e-6


def test_gait_may_carry_more_roles_than_the_network(hoap2: CpgNetwork) -> None:
    g = sine_gait()
    for values in g.values():
        values["l_shoulder_pitch"] = 0.3
    assert hoap2.hopf_params(**g, frequency=0.75).n == 10


# --- other valid files ---------------------------------------------------------------------------


def test_numeric_psi_groups_and_node_overrides(tmp_path: Path) -> None:
    path = write(tmp_path, """
gamma_r = 10.0
gamma_c = 12.0
nodes = ["a", "b", "c"]
[groups.g]
nodes = ["a", "b"]
gamma_r = 30.0
[node_gains.b]
gamma_r = 40.0
gamma_c = 5.0
[[edges]]
src = "a"
dst = "b"
psi_source = 0.5
beta = 2.0
bidirectional = true
[[edges]]
src = "b"
dst = "c"
""")
    net = CpgNetwork.from_toml(path)
    gamma_r, gamma_c = net.gains()
    np.testing.assert_array_equal(gamma_r, [30.0, 40.0, 10.0])
    np.testing.assert_array_equal(gamma_c, [12.0, 5.0, 12.0])
    src, dst, psi, beta = net.edge_arrays([0.0, 1.0, 3.0])
    np.testing.assert_array_equal(src, [0, 1, 1])
    np.testing.assert_array_equal(dst, [1, 0, 2])
    np.testing.assert_allclose(psi, [0.5, -0.5, 2.0])  # numbers as given, "gait" by default
    np.testing.assert_array_equal(beta, [2.0, 2.0, 1.0])


def test_gait_psi_needs_phases(hoap2: CpgNetwork) -> None:
    with pytest.raises(ConfigError, match="gait phases"):
        hoap2.edge_arrays()


def test_missing_gait_role_is_named(hoap2: CpgNetwork) -> None:
    g = sine_gait()
    del g["offset"]["r_knee"]
    with pytest.raises(ConfigError, match="r_knee") as info:
        hoap2.hopf_params(**g, frequency=1.0)
    assert info.value.field == "offset"


# --- bad files -----------------------------------------------------------------------------------

BASE = 'nodes = ["l_knee", "r_knee"]\n'
EDGE = '[[edges]]\nsrc = "l_knee"\ndst = "r_knee"\n'


@pytest.mark.parametrize(
    ("text", "field", "words"),
    [
        (BASE + EDGE.replace('dst = "r_knee"', 'dst = "r_kne"'), "edges[0].dst",
         ["'r_kne'", "l_knee, r_knee", "Did you mean 'r_knee'"]),
        (BASE + EDGE + "beta = -1.0\n", "edges[0].beta", ["greater than or equal to 0", "-1.0"]),
        ('nodes = ["l_knee", "r_knee", "l_knee"]\n', "nodes[2]", ["duplicate", "'l_knee'"]),
        (BASE + EDGE + 'psi_source = "gate"\n', "edges[0].psi_source", ['"gait"', "'gate'"]),
        (BASE + EDGE + "psy = 0.1\n", "edges[0].psy", ["unknown key", "psi_source"]),
        (BASE + "gama_r = 3.0\n", "gama_r", ["unknown key", "gamma_r"]),
        (BASE + "gamma_c = -2.0\n", "gamma_c", ["greater than or equal to 0"]),
        (BASE + EDGE.replace('dst = "r_knee"', 'dst = "l_knee"'), "edges[0].dst", ["self"]),
        (BASE + EDGE + "bidirectional = true\n" + EDGE.replace("l_knee", "X").replace(
            "r_knee", "l_knee").replace("X", "r_knee"), "edges[1]", ["also given by edges[0]"]),
        (BASE + '[groups.g]\nnodes = ["knee"]\n', "groups.g.nodes[0]", ["unknown node 'knee'"]),
        (BASE + '[groups.g]\nnodes = ["l_knee"]\n[groups.h]\nnodes = ["l_knee"]\n',
         "groups.h.nodes[0]", ["also in group 'g'"]),
        (BASE + "[node_gains.l_hip]\ngamma_r = 1.0\n", "node_gains.l_hip", ["unknown node"]),
        ("nodes = []\n", "nodes", ["at least 1"]),
        ('edges = []\n', "nodes", ["required"]),
    ],
)
def test_bad_file_names_file_field_value(
    tmp_path: Path, text: str, field: str, words: list[str]
) -> None:
    path = write(tmp_path, text)
    with pytest.raises(ConfigError) as info:
        CpgNetwork.from_toml(path)
    err = info.value
    assert err.field == field
    assert err.file == str(path)
    message = str(err)
    assert str(path) in message
    for word in words:
        assert word in message


def test_bad_toml_and_missing_file(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="not valid TOML") as info:
        CpgNetwork.from_toml(write(tmp_path, "nodes = [\n"))
    assert info.value.file is not None
    with pytest.raises(ConfigError, match="no such file"):
        CpgNetwork.from_toml(tmp_path / "absent.toml")


def test_check_roles_names_the_unavailable_role(hoap2: CpgNetwork) -> None:
    available = [r for r in ROLES if r != "r_ankle_roll"] + ["r_ankle_rol"]
    with pytest.raises(ConfigError, match="Did you mean 'r_ankle_rol'") as info:
        hoap2.check_roles(available, file="robot.toml")
    assert info.value.field == f"nodes[{hoap2.index('r_ankle_roll')}]"
    assert info.value.file == "robot.toml"
