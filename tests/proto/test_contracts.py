"""The contracts themselves: generated code is current, keys are well formed, tensors round-trip."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from linguafluid.proto import keys
from linguafluid.proto import linguafluid_pb2 as pb
from linguafluid.proto.messages import add_infos, info_from_proto
from linguafluid.proto.tensors import from_tensor, to_tensor

PROTO_DIR = Path(__file__).resolve().parents[2] / "proto"


def test_generated_python_is_current(tmp_path: Path) -> None:
    shutil.copy(PROTO_DIR / "linguafluid.proto", tmp_path)
    command = [
        sys.executable,
        "-m",
        "grpc_tools.protoc",
        f"-I{tmp_path}",
        f"--python_out={tmp_path}",
        f"--pyi_out={tmp_path}",
        str(tmp_path / "linguafluid.proto"),
    ]
    subprocess.run(command, check=True)
    for name in ("linguafluid_pb2.py", "linguafluid_pb2.pyi"):
        assert (tmp_path / name).read_text() == (PROTO_DIR / name).read_text(), f"regenerate proto/{name}"


def test_key_expressions() -> None:
    assert keys.worker_key("pendulum", "w-1") == "lf/sim/pendulum/w-1"
    assert keys.operation_key("burgers", "w", "step") == "lf/sim/burgers/w/step"
    assert keys.state_key("cylinder", "a.b") == "lf/sim/cylinder/a.b/state"
    assert keys.workers_pattern("pendulum") == "lf/sim/pendulum/*"
    assert keys.states_pattern() == "lf/sim/*/*/state"
    assert keys.parse_worker_key("lf/sim/pendulum/w7/state") == ("pendulum", "w7")
    assert keys.frames_pattern("cylinder") == "lf/sim/cylinder/*/frame"
    assert keys.progress_key("pendulum__semantic__0__20261213-120000") == (
        "lf/train/pendulum__semantic__0__20261213-120000/progress"
    )
    assert keys.progress_pattern() == "lf/train/*/progress"
    for bad in ("a/b", "x*", "", "has space", "$dollar"):
        with pytest.raises(ValueError):
            keys.worker_key("pendulum", bad)


@pytest.mark.parametrize("dtype", ["float32", "float64", "int64", "bool", "uint8"])
def test_tensor_round_trip(dtype: str) -> None:
    array = (np.arange(24).reshape(2, 3, 4) % 3).astype(dtype)
    wire = pb.Tensor()
    wire.ParseFromString(to_tensor(array).SerializeToString())
    decoded = from_tensor(wire)
    assert decoded.dtype == array.dtype and decoded.flags.writeable
    np.testing.assert_array_equal(decoded, array)


def test_malformed_tensors_are_rejected() -> None:
    with pytest.raises(ValueError, match="needs 8 bytes"):
        from_tensor(pb.Tensor(data=b"\x00" * 7, shape=[2], dtype="float32"))
    with pytest.raises(ValueError, match="unsupported"):
        from_tensor(pb.Tensor(data=b"", shape=[0], dtype="object"))
    with pytest.raises(TypeError):
        to_tensor(np.array(["text"]))


def test_step_infos_round_trip_with_empty_ones_in_between() -> None:
    infos = [{}, {"drag": 1.5, "shedding": True, "forces": np.arange(3.0), "label": "stays on the worker"}, {}]
    reply = pb.StepReply()
    add_infos(reply.infos, infos)
    wire = pb.StepReply()
    wire.ParseFromString(reply.SerializeToString())
    decoded = [info_from_proto(info) for info in wire.infos]
    assert len(decoded) == 3 and decoded[0] == {} and decoded[2] == {}
    assert decoded[1].keys() == {"drag", "shedding", "forces"}
    assert decoded[1]["drag"] == 1.5 and decoded[1]["shedding"] == 1.0
    np.testing.assert_array_equal(decoded[1]["forces"], np.arange(3.0))
