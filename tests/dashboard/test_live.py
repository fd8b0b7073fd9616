"""The dashboard against real processes: a Zenoh router, pendulum workers, a stepping client, and real trainers
publishing their progress; checked over the dashboard's own HTTP API and event stream."""

from __future__ import annotations

import json
import threading
import time
from pathlib import Path

import httpx
from linguafluid.bus.session import open_session
from linguafluid.local import free_port
from linguafluid.proto import keys
from linguafluid.proto import linguafluid_pb2 as pb
from linguafluid.trainer.train import TrainOptions, train

from tests.conftest import wait_until
from tests.dashboard.services import spawn, stepping, stop, topology
from tests.trainer.tiny import tiny_config

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


class EventReader:
    """A browser's view of /events, read in a thread: the event names and data it received."""

    def __init__(self, url: str) -> None:
        self.events: list[tuple[str, dict]] = []
        self._client = httpx.Client(timeout=httpx.Timeout(5.0, read=None))
        self._stream = self._client.stream("GET", f"{url}/events")
        self._response = self._stream.__enter__()
        self._thread = threading.Thread(target=self._read, daemon=True)
        self._thread.start()

    def _read(self) -> None:
        name = None
        try:
            for line in self._response.iter_lines():
                if line.startswith("event: "):
                    name = line[len("event: ") :]
                elif line.startswith("data: ") and name:
                    self.events.append((name, json.loads(line[len("data: ") :])))
        except httpx.HTTPError:
            pass

    def names(self) -> list[str]:
        return [name for name, _ in self.events]

    def close(self) -> None:
        self._client.close()


def test_a_gymnasium_id_is_watched_as_our_tasks_are() -> None:
    """A worker of a task the project does not ship (CartPole-v1, a derived task) shows up with its steps, and its
    frame is the env's own render() as a PNG."""
    with topology() as stack:
        stack.start_worker("cart", "CartPole-v1", 2, "--env-id", "CartPole-v1")
        wait_until(lambda: stack.worker("cart") is not None, 60, "the CartPole worker on the dashboard")
        with stepping(stack.router, task="CartPole-v1"):
            wait_until(lambda: stack.worker("cart")["steps"] > 0, 30, "its steps to be counted")
            assert stack.worker("cart")["task"] == "CartPole-v1"
            reader = EventReader(stack.url)
            try:
                wait_until(lambda: "frame" in reader.names(), 30, "a frame event once a browser watches")
                response = httpx.get(f"{stack.url}/frames/cart", timeout=5)
                assert response.status_code == 200 and response.content.startswith(b"\x89PNG")
            finally:
                reader.close()


def test_workers_and_frames_live(tmp_path: Path) -> None:
    with topology() as stack:
        stack.start_worker("w-a")
        wait_until(lambda: stack.worker("w-a") is not None, 60, "w-a on the dashboard (liveliness)")
        with stepping(stack.router):
            wait_until(lambda: stack.worker("w-a")["steps"] > 0, 30, "w-a's steps to be counted")
            first = stack.worker("w-a")["steps"]
            wait_until(lambda: stack.worker("w-a")["steps"] > first, 30, "w-a's steps to rise")
            assert stack.worker("w-a")["steps_per_second"] > 0
            # nobody watches yet: the dashboard holds no frame subscription, so the worker renders none
            assert httpx.get(f"{stack.url}/frames/w-a", timeout=5).status_code == 404
            reader = EventReader(stack.url)
            try:
                wait_until(lambda: "frame" in reader.names(), 30, "a frame event once a browser watches")
                assert reader.names()[0] == "snapshot"
                wait_until(lambda: "workers" in reader.names(), 10, "a batch of worker updates")
                response = httpx.get(f"{stack.url}/frames/w-a", timeout=5)
                assert response.status_code == 200 and response.headers["content-type"] == "image/png"
                assert response.headers["x-content-type-options"] == "nosniff"
                assert "frame-ancestors 'none'" in response.headers["content-security-policy"]  # never framed
                assert response.content.startswith(b"\x89PNG")
                assert httpx.get(f"{stack.url}/health", timeout=5).json()["browsers"] == 1
            finally:
                reader.close()
            wait_until(
                lambda: httpx.get(f"{stack.url}/health", timeout=5).json()["browsers"] == 0,
                30,
                "the closed browser to be forgotten",
            )
        # workers come and go
        stack.start_worker("w-b")
        wait_until(lambda: stack.worker("w-b") is not None, 60, "w-b to appear")
        stack.stop_worker("w-a")
        wait_until(lambda: stack.worker("w-a") is None, 30, "w-a to disappear when it stops")
        assert stack.worker("w-b") is not None


def test_a_worker_up_before_the_dashboard_shows_without_stepping() -> None:
    """The liveliness history a new dashboard receives at once is not lost (the hub runs before the bridge)."""
    router = f"tcp/127.0.0.1:{free_port()}"
    port = free_port()
    processes = [spawn("linguafluid.bus.router", "--listen", router)]
    try:
        processes.append(
            spawn("linguafluid.sim", "--task", "pendulum", "--envs", "1", "--id", "early", "--connect", router)
        )
        time.sleep(3)  # the worker announces itself before any dashboard exists
        processes.append(spawn("linguafluid.dashboard", "--connect", router, "--port", str(port)))
        url = f"http://127.0.0.1:{port}"

        def early_shown() -> bool:
            try:
                workers = httpx.get(f"{url}/api/state", timeout=2).json()["workers"]
            except httpx.HTTPError:
                return False
            return any(w["worker"] == "early" and w["steps"] == 0 for w in workers)

        wait_until(early_shown, 60, "the early worker on the dashboard with no step taken")
    finally:
        for process in reversed(processes):
            stop(process)


def test_a_stranger_on_the_bus_can_neither_speak_for_a_worker_nor_serve_script() -> None:
    """A peer publishes an SVG and an HTML "frame", bytes that are no PNG, and a state claiming worker w-a's name
    on another key: names come from the key, and only PNG frames are kept."""
    svg = b'<svg xmlns="http://www.w3.org/2000/svg" onload="alert(document.domain)"/>'
    forged = {
        keys.frame_key("pendulum", "svg"): pb.Frame(
            task="pendulum", worker="w-a", media_type="image/svg+xml", image=svg
        ),
        keys.frame_key("pendulum", "html"): pb.Frame(
            media_type="text/html", image=b"<script>fetch('/api/state')</script>"
        ),
        keys.frame_key("pendulum", "fake"): pb.Frame(media_type="image/png", image=b"GIF89a, not a PNG"),
        keys.state_key("evil", "x"): pb.StateUpdate(task="pendulum", worker="w-a", total_steps=10**18),
    }
    with topology() as stack:
        stack.start_worker("w-a")
        wait_until(lambda: stack.worker("w-a") is not None, 60, "w-a on the dashboard (liveliness)")
        reader = EventReader(stack.url)  # a browser watches, so the dashboard subscribes to frames
        session = open_session(connect=[stack.router])
        try:
            publishers = [
                (session.declare_publisher(key), message.SerializeToString()) for key, message in forged.items()
            ]

            def published() -> bool:  # publications before the subscriptions reach the router are lost: repeat
                for publisher, payload in publishers:
                    publisher.put(payload)
                return stack.worker("x") is not None

            wait_until(published, 30, "the forged state to reach the dashboard")
            for publisher, payload in publishers * 5:  # and the frames some more, now that the state arrived
                publisher.put(payload)
            forged_worker = stack.worker("x")
            assert forged_worker["task"] == "evil" and forged_worker["steps"] == 10**18  # under its key's names
            assert stack.worker("w-a")["steps"] == 0 and stack.worker("w-a")["task"] == "pendulum"
            for name in ("svg", "html", "fake", "x"):
                assert httpx.get(f"{stack.url}/frames/{name}", timeout=5).status_code == 404, name
            own = httpx.get(f"{stack.url}/frames/w-a", timeout=5)  # w-a's own picture, where it has sent one
            assert own.status_code == 404 or own.content.startswith(b"\x89PNG\r\n\x1a\n")
            assert {data["worker"] for name, data in reader.events if name == "frame"} <= {"w-a"}
        finally:
            session.close()
            reader.close()


def tiny_semantic_run(stack, tmp_path: Path, embedder_url: str, **overrides: object) -> TrainOptions:
    """A real semantic pendulum run on local envs whose progress goes to the topology's router."""
    options = {
        "config_path": tiny_config(CONFIGS / "pendulum.yaml", tmp_path, n_steps=64),
        "reward": "semantic",
        "timesteps": 256,
        "local": True,
        "connect": [stack.router],
        "runs_dir": tmp_path,
        "progress_bar": False,
        "embedder_url": embedder_url,
        **overrides,
    }
    return TrainOptions(**options)


def test_trainer_progress_and_sentences(tmp_path: Path, embedder_url: str) -> None:
    with topology() as stack:
        run_dir = train(tiny_semantic_run(stack, tmp_path, embedder_url))
        wait_until(lambda: [len(r["points"]) for r in stack.state()["runs"]] == [4], 30, "the run's 4 rollouts")
        run = stack.state()["runs"][0]
        assert run["run"] == run_dir.name and run["task"] == "pendulum" and run["reward"] == "semantic"
        steps = [point["steps"] for point in run["points"]]
        assert steps == sorted(steps) and steps[-1] == 256 and len(steps) == 4
        assert all(-1.0 <= point["semantic_reward"] <= 1.0 for point in run["points"])
        assert run["points"][-1]["physical_return"] is not None  # a 200-step episode ended by step 256
        assert run["samples"] and all(sample["sentence"].startswith("The ") for sample in run["samples"])
        assert all(-1.0 <= sample["semantic_reward"] <= 1.0 for sample in run["samples"])
        # a trainer restarted with --resume publishes under the same run name: its curve goes on
        train(tiny_semantic_run(stack, tmp_path, embedder_url, timesteps=384, resume=run_dir))
        wait_until(lambda: stack.state()["runs"][0]["points"][-1]["steps"] == 384, 30, "the resumed run's points")
        assert [p["steps"] for p in stack.state()["runs"][0]["points"]] == [64, 128, 192, 256, 320, 384]
