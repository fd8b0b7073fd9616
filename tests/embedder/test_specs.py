"""Reward specs over real HTTP: registered once (idempotent ids, kept across a restart), raw observations in,
the rewards the trainer trains on out, hostile specs refused quickly, and judging a reward before training."""

from __future__ import annotations

import json
import math
import subprocess
import time
from pathlib import Path

import gymnasium as gym
import httpx
import numpy as np
import pytest
from linguafluid.client import RewardClient, RewardRequestError
from linguafluid.local import EmbedderProcess
from linguafluid.sim.tasks import get_task
from linguafluid.spec import RewardSpec
from linguafluid.spec.scorer import SpecScorer
from linguafluid.trainer.config import load_config
from linguafluid.trainer.prompts import box_samples
from linguafluid.trainer.reward import SemanticRewardVecEnv
from stable_baselines3.common.vec_env import DummyVecEnv

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = {task: ROOT / "configs" / f"{task}.yaml" for task in ("pendulum", "burgers", "cylinder")}


class ReplayEnv(gym.Env):
    """Steps through given (observation, info) states: the trainer's reward path over chosen states."""

    def __init__(self, states: list[tuple[np.ndarray, dict]]) -> None:
        self.states = states
        obs = states[0][0]
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, obs.shape, np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
        self.index = 0

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        self.index = 0
        return self.states[0][0], {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        self.index += 1
        obs, info = self.states[self.index % len(self.states)]
        return obs, -1.0, False, False, dict(info)


def trainer_rewards(task: str, states: list[tuple[np.ndarray, dict]], url: str) -> tuple[np.ndarray, list[str]]:
    """What SemanticRewardVecEnv (synchronous) gives for each state, stepping a replay of them."""
    config = load_config(CONFIGS[task])
    venv = DummyVecEnv([lambda: ReplayEnv([states[-1], *states])])
    wrapper = SemanticRewardVecEnv(venv, SpecScorer(config.reward_spec(), RewardClient(url)), deferred=False)
    wrapper.reset()
    rewards, sentences = [], []
    for _ in states:
        _, reward, _, infos = wrapper.step(np.zeros((1, 1), np.float32))
        rewards.append(float(reward[0]))
        sentences.append(infos[0]["description"])
    wrapper.close()
    return np.array(rewards), sentences


def task_states(task: str) -> list[tuple[np.ndarray, dict]]:
    """Each task's state box on a grid, the rest and the goal state included."""
    return [(s.obs, s.info) for s in box_samples(get_task(task).state_box, 25)]


@pytest.mark.parametrize("task", sorted(CONFIGS))
def test_spec_rewards_equal_the_trainers(task: str, embedder_url: str) -> None:
    states = task_states(task)
    expected, sentences = trainer_rewards(task, states, embedder_url)
    with RewardClient(embedder_url) as client:
        spec_id = client.register(load_config(CONFIGS[task]).reward_spec())
        scored = client.score(spec_id, [obs for obs, _ in states], [info for _, info in states])
    assert scored.sentences == sentences
    np.testing.assert_allclose(scored.rewards, expected, rtol=0, atol=1e-7)  # float32 cosines, float64 arithmetic
    assert scored.model == "all-MiniLM-L6-v2" and scored.precision in ("fp32", "bf16")
    assert len(set(sentences)) > 3 and np.ptp(scored.rewards) > 0.05  # states that differ, rewards that differ


def test_ids_are_content_hashes_and_specs_survive_a_restart(tmp_path: Path) -> None:
    spec = RewardSpec.from_file(CONFIGS["pendulum"]).model_dump(exclude_none=True)
    service = EmbedderProcess("all-MiniLM-L6-v2", spec_dir=str(tmp_path / "specs"))
    url = service.start(180)
    try:
        first = httpx.post(f"{url}/v1/specs", json=spec)
        again = httpx.post(f"{url}/v1/specs", json=spec)
        reordered = httpx.post(f"{url}/v1/specs", json=dict(reversed(list(spec.items()))))
        named = httpx.post(f"{url}/v1/specs", json={**spec, "model": "all-MiniLM-L6-v2"})  # the default, spelled out
        other = httpx.post(f"{url}/v1/specs", json={**spec, "goal": "The pendulum is upright"})
    finally:
        service.stop()
    assert (first.status_code, again.status_code, reordered.status_code, named.status_code) == (201, 200, 200, 200)
    spec_id = first.json()["id"]
    assert {again.json()["id"], reordered.json()["id"], named.json()["id"]} == {spec_id}
    assert other.status_code == 201 and other.json()["id"] != spec_id
    assert first.json()["spec"]["model"] == "all-MiniLM-L6-v2"  # the id pins the model that scores it
    assert (tmp_path / "specs" / f"{spec_id}.json").exists()
    url = service.start(180)
    try:
        kept = httpx.get(f"{url}/v1/specs/{spec_id}")
        listed = httpx.get(f"{url}/v1/specs").json()["specs"]
        scored = httpx.post(f"{url}/v1/specs/{spec_id}/rewards", json={"observations": [[1.0, 0.0, 0.0]]})
    finally:
        service.stop()
    assert kept.status_code == 200 and kept.json() == first.json()
    assert {record["id"] for record in listed} == {spec_id, other.json()["id"]}
    assert scored.status_code == 200 and scored.json()["sentences"] == ["The pendulum is upright and still"]


PENDULUM = RewardSpec.from_file(CONFIGS["pendulum"]).model_dump(exclude_none=True)


def with_template(**template: object) -> dict:
    return {**PENDULUM, "template": {**PENDULUM["template"], **template}}


# Hand-written hostile or broken specs: (body, what the error names). Each gets a 4xx, fast.
HOSTILE = [
    (with_template(quantities={"deviation": "(" * 1000 + "obs[0]" + ")" * 1000, "speed": "obs[2]"}), "characters"),
    (with_template(quantities={"deviation": "abs(" * 60 + "obs[0]" + ")" * 60, "speed": "obs[2]"}), "nodes"),
    (with_template(quantities={"deviation": "-" * 390 + "obs[0]", "speed": "obs[2]"}), "syntax nodes"),
    (with_template(quantities={"deviation": "9**9**9", "speed": "obs[2]"}), "fails for every state"),
    (with_template(quantities={"deviation": "obs[0] * 10**10**10", "speed": "obs[2]"}), "fails for every state"),
    (with_template(quantities={"deviation": "__import__('os').system('true')", "speed": "obs[2]"}), "only"),
    (with_template(quantities={"deviation": "obs.__class__", "speed": "obs[2]"}), "Attribute"),
    (with_template(quantities={"deviation": "'a' * 999999999", "speed": "obs[2]"}), "constant"),
    (with_template(quantities={"deviation": "obs[0] + " * 60 + "1", "speed": "obs[2]"}), "characters"),
    (with_template(quantities={f"q{i}": "obs[0]" for i in range(10_000)}), "quantities"),
    (with_template(labels={f"l{i}": {"of": "speed", "edges": [], "names": ["x"]} for i in range(10_000)}), "labels"),
    (with_template(labels={"motion": {"of": "speed", "edges": list(range(9999)), "names": ["x"] * 10_000}}), "names"),
    (with_template(labels={"position": {"of": "deviation", "edges": [5, 1], "names": ["a", "b", "c"]}}), "increase"),
    (with_template(format="{position} " * 100_000), "format"),
    (with_template(quantities={"d" * 65: "obs[0]", "speed": "obs[2]"}), "quantity name of 65 characters"),
    (with_template(labels={"p" * 3_600_000: {"of": "speed", "edges": [], "names": ["x"]}}), "label name of"),
    (with_template(format="{position:99999999}"), "widths"),
    (with_template(format="{position.__class__}"), "unknown fields"),
    (with_template(format="{position:{motion}}"), "nested"),
    ({**PENDULUM, "model": "no-such-model"}, "model"),
    ({**PENDULUM, "transform": {"kind": "contrast"}}, "baseline"),
    ({**PENDULUM, "transform": {"kind": "contrast", "baseline": "x", "extra": 1}}, "extra"),
    ({**PENDULUM, "goal": "x" * 5000}, "goal"),
]


def test_hostile_specs_get_a_4xx_fast(embedder_url: str) -> None:
    answers = []
    with httpx.Client(base_url=embedder_url, timeout=30) as http:
        for body, named in HOSTILE:
            start = time.perf_counter()
            response = http.post("/v1/specs", json=body)
            answers.append((named, response.status_code, time.perf_counter() - start, response.text))
        assert http.get("/ready").status_code == 200  # and the service is still serving
    for named, status, seconds, text in answers:
        assert status in (413, 422), (named, status, text[:300])
        assert named in text, (named, text[:300])
        assert seconds < 2.0, (named, seconds)
    assert {status for _, status, _, _ in answers} <= {413, 422}


def test_the_spec_list_comes_in_pages(embedder_url: str) -> None:
    """Three more specs registered; pages of two follow `next` to the end, and the client reads them all."""
    with httpx.Client(base_url=embedder_url, timeout=30) as http:
        for i in range(3):
            assert http.post("/v1/specs", json={**PENDULUM, "goal": f"The pendulum is upright, page {i}"}).is_success
        ids, after = [], None
        while True:
            page = http.get("/v1/specs", params={"limit": 2, **({"after": after} if after else {})}).json()
            assert len(page["specs"]) <= 2
            ids += [record["id"] for record in page["specs"]]
            after = page["next"]
            if after is None:
                break
        assert len(ids) >= 3 and ids == sorted(set(ids))
        assert http.get("/v1/specs", params={"limit": 101}).status_code == 422
    assert set(RewardClient(embedder_url).specs()) == set(ids)


def test_observations_that_cannot_be_scored_name_their_row(embedder_url: str) -> None:
    with RewardClient(embedder_url) as client:
        spec_id = client.register(CONFIGS["burgers"])
        good, l2 = np.zeros(10), {"observation_l2": 0.1}
        cases = [
            ({"observations": [good.tolist(), [math.nan] * 10], "infos": [l2] * 2}, "observations[1]: not finite"),
            (
                {"observations": [good.tolist()], "infos": [{"observation_l2": math.inf}]},
                "infos[0]: observation_l2 is not finite",
            ),
            ({"observations": [good.tolist(), good.tolist()], "infos": [l2, {}]}, "observations[1]"),
            ({"observations": [good.tolist()], "infos": [{"observation_l2": "0.1"}]}, "observation_l2"),
            ({"observations": [good.tolist()], "infos": []}, "0 infos for 1 observations"),
            ({"observations": [good.tolist(), [0.0]], "infos": [l2] * 2}, "same length"),
            ({"observations": [good.tolist()] * 1025}, "limit"),
        ]
        with httpx.Client(base_url=embedder_url) as http:
            for body, named in cases:
                response = http.post(  # json.dumps writes NaN and Infinity, as many clients do
                    f"/v1/specs/{spec_id}/rewards",
                    content=json.dumps(body),
                    headers={"content-type": "application/json"},
                )
                assert response.status_code in (413, 422) and named in response.text, (named, response.text[:300])
            missing = http.post("/v1/specs/rs-000000000000000000000000/rewards", json={"observations": [[0.0]]})
            assert missing.status_code == 404 and "spec_not_found" in missing.text
            flags = {"observations": [good.tolist()] * 2, "infos": [l2] * 2, "physical_rewards": [0.0, 1.0]}
            short = http.post(f"/v1/specs/{spec_id}/check", json={**flags, "terminal": [True]})
            assert short.status_code == 422 and "terminal: 1 flags for 2 observations" in short.text, short.text
        with pytest.raises(RewardRequestError, match="not finite"):
            client.score(spec_id, [good], [{"observation_l2": math.nan}])


def test_reward_takes_a_transform_in_one_request(embedder_url: str) -> None:
    goal, anti = "The pendulum is upright and still", "The pendulum is hanging straight down and still"
    texts = ["The pendulum is nearly upright and moving slowly", "The pendulum is hanging low and swinging"]
    with httpx.Client(base_url=embedder_url) as http:
        towards = http.post("/reward", json={"goal": goal, "descriptions": texts}).json()
        away = http.post("/reward", json={"goal": anti, "descriptions": texts}).json()
        contrast = http.post(
            "/reward", json={"goal": goal, "descriptions": texts, "transform": {"kind": "contrast", "baseline": anti}}
        ).json()
    assert contrast["precision"] == towards["precision"] and contrast["model"] == "all-MiniLM-L6-v2"
    expected = np.asarray(towards["rewards"]) - np.asarray(away["rewards"])
    np.testing.assert_array_equal(contrast["rewards"], expected)


TRANSFORMS = [
    {"kind": "raw"},
    {"kind": "minmax", "best": "The pendulum is upright and still", "worst": "The pendulum is hanging straight down"},
    {"kind": "contrast", "baseline": "The pendulum is hanging straight down and still"},
    {"kind": "projection", "baseline": "The pendulum is hanging straight down and still", "alpha": 0.75},
    {"kind": "projection", "baseline": "The pendulum is hanging straight down and still", "shift": -1.0},
]


@pytest.mark.parametrize("transform", TRANSFORMS, ids=lambda t: t["kind"] + ("+shift" if "shift" in t else ""))
def test_a_sentence_gets_the_same_reward_bit_for_bit_wherever_it_stands(embedder_url: str, transform: dict) -> None:
    """The same sentence alone, and at rows 0, 1, 37 and 200 of batches of 2 to 257: one reward to the bit (a reward
    that depended on its neighbours, say through a matrix product's blocking, which changes with a batch's size,
    would differ in the last bits), for every transform kind."""
    goal, sentence = "The pendulum is upright and still", "The pendulum is slightly tilted and swinging"
    others = [f"The pendulum is tilted and swinging, case {i}" for i in range(256)]
    placed = [(0, 64), (37, 64), (1, 2), (2, 3), (200, 257), (0, 1)]  # (row, batch size)
    batches = [[*others[:row], sentence, *others[row : size - 1]] for row, size in placed]
    rows = [row for row, _ in placed]
    with httpx.Client(base_url=embedder_url, timeout=60) as http:
        rewards = [
            http.post("/reward", json={"goal": goal, "descriptions": texts, "transform": transform}).json()["rewards"]
            for texts in batches
        ]
    picked = [answer[row] for answer, row in zip(rewards, rows, strict=True)]
    assert len(set(picked)) == 1, picked


def judged(url: str, config: Path) -> dict:
    """/check over the pendulum's state box (a 21 x 21 grid, then the rest state, then the goal)."""
    samples = box_samples(get_task("pendulum").state_box, 21)
    # the paper's numeric template writes 443 distinct sentences: over a minute of mpnet at fp32 on a busy 2-core CPU
    # without bf16, where the client's default 30 s per try would give up
    with RewardClient(url, timeout_s=180.0) as client:
        spec_id = client.register(config)
        return client.check(
            spec_id,
            [s.obs for s in samples],
            [s.physical for s in samples],
            rest_index=len(samples) - 2,
            goal_index=len(samples) - 1,
        ).model_dump()


def test_check_judges_pendulum_rewards_as_the_lab_does(mpnet_embedder_url: str) -> None:
    """With the paper's model: its numeric template is trapped, the contrast of words (the default until
    2026-12-21) scores states beside the goal above it (misaimed), the projection of the same words (the default)
    passes."""
    paper = judged(mpnet_embedder_url, ROOT / "configs" / "paper" / "pendulum.yaml")
    contrast = judged(mpnet_embedder_url, ROOT / "configs" / "candidates" / "pendulum-contrast.yaml")
    projection = judged(mpnet_embedder_url, CONFIGS["pendulum"])  # the default
    assert "trapped" in paper["verdict"], paper["reasons"]
    assert contrast["verdict"] == "misaimed" and contrast["goal_excess"] > 0.05, contrast["reasons"]
    assert projection["verdict"] == "ok" and projection["goal_excess"] == 0.0, projection["reasons"]
    assert projection["kendall_tau"] > 0.3 and projection["spearman_rho"] > projection["kendall_tau"]
    assert projection["rest_share"] == 0.0  # the rest state scores lowest of all
    assert projection["model"] == "all-mpnet-base-v2" and len(projection["rewards"]) == 21 * 21 + 2


def test_the_curl_walkthrough_runs(embedder_url: str) -> None:
    script = ROOT / "examples" / "curl" / "walkthrough.sh"
    done = subprocess.run(["bash", str(script), embedder_url], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert '"id":"rs-' in done.stdout and done.stdout.count('"sentences"') == 3
    # the weighted spec's sentence: its parts', in their canonical order (by their ids)
    assert "The pendulum turns at 0.0 radians a second | The pendulum is upright and still" in done.stdout
    assert "The pendulum is upright and still" in done.stdout  # the first of the five observations
    assert "the motor rests" in done.stdout and "the motor strains" in done.stdout  # read from the actions


def test_the_walkthroughs_spec_is_the_default_pendulum_reward() -> None:
    shipped = RewardSpec.from_file(ROOT / "examples" / "curl" / "pendulum-spec.json")
    assert shipped.id == RewardSpec.from_file(CONFIGS["pendulum"]).id
