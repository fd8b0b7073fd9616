"""Two embedder replicas sharing one spec folder, as `up --scale embedder=2` runs them: a spec registered on one is
scored by the other without registering it again, a client's quota is one count across both, and the first owner
keeps a spec the other is asked to register. Real processes (MiniLM)."""

from __future__ import annotations

from contextlib import ExitStack
from pathlib import Path

import httpx
from linguafluid.local import local_embedder


def spec(goal: str) -> dict:
    return {"goal": goal, "template": {"format": "The angle is {a:.1f}", "quantities": {"a": "obs[0]"}}}


def test_replicas_sharing_a_spec_folder_share_specs_and_quotas(tmp_path: Path) -> None:
    settings = {"spec_dir": str(tmp_path / "specs"), "api_key": "k", "max_specs_per_client": "2", "compile": "false"}
    with ExitStack() as stack:
        first, second = (stack.enter_context(local_embedder("all-MiniLM-L6-v2", **settings)) for _ in range(2))
        headers = {"Authorization": "Bearer k"}
        with httpx.Client(headers=headers, timeout=60) as http:
            registered = http.post(f"{first}/v1/specs", json=spec("The pendulum is upright"))
            assert registered.status_code == 201, registered.text
            spec_id = registered.json()["id"]
            scored = http.post(f"{second}/v1/specs/{spec_id}/rewards", json={"observations": [[0.0], [1.0]]})
            assert scored.status_code == 200, scored.text
            assert scored.json()["sentences"] == ["The angle is 0.0", "The angle is 1.0"]
            again = http.post(f"{second}/v1/specs", json=spec("The pendulum is upright"))
            assert again.status_code == 200 and again.json()["id"] == spec_id  # known: it costs no quota
            assert http.post(f"{second}/v1/specs", json=spec("The pendulum hangs")).status_code == 201
            third = http.post(f"{first}/v1/specs", json=spec("The pendulum spins"))
            assert third.status_code == 507 and "quota" in third.text  # 1 on each replica, 2 in all
